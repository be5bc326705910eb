"""The path planner: collision-free, room-bound paths around tables, and clear errors for bad layouts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_pipeline.navigation import LayoutError, PathPlanner
from hri_pipeline.navigation.geometry import point_box_distance, segment_hits_box

PLANNER = PathPlanner(body_radius_m=0.09)
HALF = np.array(PLANNER.table_size_m) / 2
UP = 0.5 * math.pi


def plan(start, goal, tables, planner=PLANNER):
    return planner.plan(np.array([start], float), np.array([goal], float), np.array([tables], float))


def segment_clearance(a, b, tables, samples=200):
    """Smallest distance of the segment a-b from the table tops (sampled densely)."""
    t = np.linspace(0.0, 1.0, samples)[:, None]
    points = np.asarray(a) + t * (np.asarray(b) - np.asarray(a))
    tables = np.asarray(tables, float)
    return float(point_box_distance(points[:, None], tables - HALF, tables + HALF).min())


def test_segment_box_intersection_counts_the_interior_only():
    low, high = np.array([0.0, 0.0]), np.array([1.0, 1.0])
    assert segment_hits_box(np.array([-1.0, 0.5]), np.array([2.0, 0.5]), low, high)
    assert not segment_hits_box(np.array([-1.0, 0.0]), np.array([2.0, 0.0]), low, high)  # along a side
    assert not segment_hits_box(np.array([-1.0, 1.0]), np.array([1.0, 3.0]), low, high)  # touches a corner
    assert not segment_hits_box(np.array([2.0, 0.5]), np.array([3.0, 0.5]), low, high)


def test_clear_drive_is_straight_with_a_final_approach():
    tables = [(-2.0, 1.5), (2.0, 1.5)]
    paths = plan((-2.0, 0.7), (2.0, 0.7, UP), tables)
    path = paths.path(0)
    assert paths.found[0] and paths.approach_m[0] == pytest.approx(0.6)
    assert len(path) == 3  # start, approach point, goal
    assert path[1] == pytest.approx((2.0, 0.1))


def test_drive_between_stand_poses_goes_around_the_table_in_the_way():
    tables = [(0.0, 1.5), (0.0, -1.0)]  # table a right behind table b
    start, goal = (0.0, -1.8), (0.0, 0.6, UP)  # from a stand at b to a stand at a
    paths = plan(start, goal, tables)
    path = paths.path(0)
    assert paths.found[0]
    assert paths.lengths()[0] > math.dist(start, goal[:2]) + 1.0  # a detour around table b
    assert segment_clearance(start, goal[:2], tables) == 0.0  # the straight drive would cross it
    for k, (a, b) in enumerate(zip(path[:-1], path[1:])):
        ends_near_a_table = k == 0 or k == len(path) - 2
        minimum = 0.1 - 0.02 if ends_near_a_table else PLANNER.clearance_m - 1e-6
        assert segment_clearance(a, b, tables) >= minimum, (k, a, b)
    assert PLANNER.in_room(path[1:-1]).all()


def test_batch_rows_are_planned_independently():
    tables = np.array([[(0.0, 1.5), (0.0, -1.0)], [(-2.0, 1.5), (2.0, 1.5)]])
    starts = np.array([(0.0, -1.8), (-2.0, 0.7)])
    goals = np.array([(0.0, 0.6, UP), (2.0, 0.7, UP)])
    batch = PLANNER.plan(starts, goals, tables)
    for i in range(2):
        single = plan(starts[i], goals[i], tables[i])
        assert batch.path(i) == pytest.approx(single.path(0))
        assert batch.found[i] == single.found[0]


@pytest.mark.parametrize("goal", [(3.9, 0.7, UP), (0.0, 1.0, UP), (0.0, 1.05, UP)])
def test_goal_outside_the_room_or_at_a_table_has_no_path(goal):
    paths = plan((0.0, -2.0), goal, [(0.0, 1.5), (-2.5, -1.0)])
    assert not paths.found[0]
    assert len(paths.path(0)) == 2  # the straight segment, for the features


def test_start_diagonally_off_a_table_corner_leaves_it():
    tables = [(-2.45, 1.06), (1.52, 1.35)]  # 0.13 m right of and 0.24 m in front of table a's corner
    paths = plan((-1.57, 0.32), (0.72, 0.75, 0.66), tables)
    assert paths.found[0]
    assert segment_clearance(*paths.path(0)[:2], tables) >= 0.2


def test_start_inside_a_table_is_planned_from_its_edge():
    tables = [(0.0, 1.5), (0.0, -1.0)]
    paths = plan((0.0, -1.45), (0.0, 0.6, UP), tables)  # 5 cm inside table b's front edge
    assert paths.found[0]
    assert paths.path(0)[0] == pytest.approx((0.0, -1.5 - PLANNER.body_radius_m))


@pytest.mark.parametrize("tables,message", [
    ([(0.0, 0.0), (0.5, 0.2)], "table_a at (0.00, 0.00) and table_b at (0.50, 0.20) overlap; navigation needs at least 1 m"),
    ([(0.0, 0.0), (2.0, 0.0)], "are 0.50 m apart; navigation needs at least 1 m"),
    ([(3.5, 0.0), (-2.0, 0.0)], "table_a at (3.50, 0.00) does not fit in the 8 x 6 m room"),
    ([(math.nan, 0.0), (-2.0, 0.0)], "table_a has no finite position"),
])
def test_bad_layouts_are_named(tables, message):
    with pytest.raises(LayoutError, match=message.replace(".", r"\.").replace("(", r"\(").replace(")", r"\)")):
        PLANNER.check_layout(np.array(tables), ("table_a", "table_b"))
    assert not PLANNER.layouts_ok(np.array([tables]))[0]
    assert not plan((0.0, -2.5), (-1.0, -1.0, UP), tables).found[0]


def test_planner_settings_are_checked():
    with pytest.raises(ValueError, match="body_radius_m < clearance_m < corner_margin_m"):
        PathPlanner(clearance_m=0.5, corner_margin_m=0.4)
    with pytest.raises(ValueError, match="table_size_m"):
        PathPlanner(table_size_m=(1.5, -1.0))
