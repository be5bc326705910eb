"""navigate: drives between stand poses around a table in the way, stays clear of it, and
fails fast and clearly where it cannot."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hydra.utils import instantiate

from hri_pipeline.navigation import LayoutError
from hri_pipeline.navigation.geometry import point_box_distance
from hri_pipeline.skills.base import FAILURE_UNREACHABLE, Skill
from hri_pipeline.skills.goto_pose import GotoPose
from tests.conftest import compose_config

UP = 0.5 * math.pi
BEHIND = {"table_a_x": 0.0, "table_a_y": 1.5, "table_b_x": 0.0, "table_b_y": -1.0}  # a right behind b
B_TO_A = {"x": 0.0, "y": -1.8, "phi": UP, "v": 0.0, "x_g": 0.0, "y_g": 0.6, "phi_g": UP, **BEHIND}


@pytest.fixture(scope="module")
def b21():
    robot = compose_config(["robot=b21"]).robot
    world = instantiate(robot.world, _convert_="all")
    skill = instantiate(robot.actions.navigate.skill, _convert_="all")
    yield world, skill
    world.close()


def clearance(outcome, params, size):
    """Smallest distance of the base centre from a table top along the recorded drive."""
    xy = outcome.trajectory[:, 1:3]
    half = np.asarray(size) / 2.0
    tables = np.array([(params["table_a_x"], params["table_a_y"]), (params["table_b_x"], params["table_b_y"])])
    return float(point_box_distance(xy[:, None], tables - half, tables + half).min())


def test_is_a_skill(b21):
    _, skill = b21
    assert isinstance(skill, Skill)
    assert skill.parameter_names[-4:] == ("table_a_x", "table_a_y", "table_b_x", "table_b_y")


def test_drive_around_the_table_in_the_way_succeeds_and_keeps_clear(b21):
    world, skill = b21
    skill.reset_to(world, B_TO_A)
    outcome = skill.execute(world, B_TO_A, np.random.default_rng(1), record_trajectory=True)
    assert outcome.success, outcome.failure
    end = outcome.final_state
    tolerance = skill.follower.docking.tolerance
    assert math.hypot(end["x"] - B_TO_A["x_g"], end["y"] - B_TO_A["y_g"]) <= tolerance.position_m + 0.03
    assert abs((end["phi"] - UP + math.pi) % (2 * math.pi) - math.pi) <= tolerance.heading_rad + 0.03
    assert clearance(outcome, B_TO_A, world.table_size_m) >= skill.planner.body_radius_m
    assert np.abs(outcome.trajectory[:, 1]).max() > 1.0  # it went around one of table b's sides
    # the same drive with plain goto_pose runs into table b (what navigate is for)
    skill.reset_to(world, B_TO_A)
    straight = GotoPose(v_max_mps=0.7, a_max_mps2=0.5, omega_max_radps=1.0).execute(
        world, {**B_TO_A, "v_g": 0.0}, np.random.default_rng(1), record_trajectory=True)
    assert clearance(straight, B_TO_A, world.table_size_m) < 0.07


def test_short_final_approach_next_to_a_table_corner_keeps_clear(b21):
    """The goal 0.11 m from table a's front edge near its corner, the wall too close for the
    long straight approach: the base drives to the goal position and turns there (goto_pose's
    pursuit, an arc, used to clip the table's corner)."""
    world, skill = b21
    params = {"x": 0.968, "y": 1.708, "phi": 2.192, "v": 0.0, "x_g": -3.371, "y_g": -1.477, "phi_g": 0.684,
              "table_a_x": -2.745, "table_a_y": -0.873, "table_b_x": 0.71, "table_b_y": 2.34}
    path = skill.planner.plan(np.array([[params["x"], params["y"]]]), np.array([[params["x_g"], params["y_g"], params["phi_g"]]]),
                              skill.tables(params)[None])
    assert path.approach_m[0] == pytest.approx(0.3)
    skill.reset_to(world, params)
    outcome = skill.execute(world, params, np.random.default_rng(11), record_trajectory=True)
    assert outcome.success, outcome.failure
    assert clearance(outcome, params, world.table_size_m) >= 0.08


NEAR_WALL = {"table_a_x": 0.96, "table_a_y": -1.54, "table_b_x": -3.04, "table_b_y": -0.11}  # a's front 0.96 m from the wall


@pytest.mark.parametrize("goal", [(0.368, -2.275, 1.285), (0.559, -2.145, 1.364)])
def test_short_approach_between_a_table_and_the_wall_stops_at_the_goal_not_past_it(b21, goal):
    """Round table a from behind to a stand pose below its front edge, the wall too close for
    the long approach: the base cuts the corner onto the short approach and must brake for the
    goal itself (it used to arrive at 0.3-0.4 m/s and coast up to 0.16 m on, into the table)."""
    world, skill = b21
    params = {"x": -0.197, "y": 0.194, "phi": 1.46, "v": 0.0, "x_g": goal[0], "y_g": goal[1], "phi_g": goal[2], **NEAR_WALL}
    tolerance = skill.follower.docking.tolerance.position_m
    for seed in range(4):
        skill.reset_to(world, params)
        outcome = skill.execute(world, params, np.random.default_rng(seed), record_trajectory=True)
        assert outcome.success, (seed, outcome.failure)
        assert clearance(outcome, params, world.table_size_m) >= skill.planner.body_radius_m
        end = outcome.final_state
        assert math.hypot(end["x"] - goal[0], end["y"] - goal[1]) <= tolerance + 0.02


def test_same_seed_same_drive_whatever_ran_before(b21):
    world, skill = b21

    def run():
        skill.reset_to(world, B_TO_A)
        return skill.execute(world, B_TO_A, np.random.default_rng(5))

    first = run()
    other = {**B_TO_A, "x_g": 1.5, "y_g": -2.5, "phi_g": 0.0}
    skill.reset_to(world, other)
    skill.execute(world, other, np.random.default_rng(9))
    second = run()
    assert (first.duration_s, first.final_state) == (second.duration_s, second.final_state)


def test_unreachable_goal_fails_at_once(b21):
    world, skill = b21
    params = {**B_TO_A, "x_g": 3.9}  # closer to the wall than the base's radius
    skill.reset_to(world, params)
    outcome = skill.execute(world, params, np.random.default_rng(0))
    assert (outcome.success, outcome.failure, outcome.duration_s) == (False, FAILURE_UNREACHABLE, 0.0)
    assert outcome.final_state["y"] == pytest.approx(B_TO_A["y"])


def test_tables_the_world_does_not_have_are_an_error(b21):
    world, skill = b21
    skill.reset_to(world, B_TO_A)
    with pytest.raises(ValueError, match=r"table_b stands at \(0\.000, -1\.000\) but the parameters table_b_x, table_b_y say \(0\.000, -0\.500\)"):
        skill.execute(world, {**B_TO_A, "table_b_y": -0.5}, np.random.default_rng(0))


def test_bad_layout_is_a_clear_error(b21):
    world, skill = b21
    params = {**B_TO_A, "table_b_y": 0.8}  # table b overlaps table a
    skill.reset_to(world, params)
    assert not skill.start_is_valid(world)
    with pytest.raises(LayoutError, match="table_a at .* and table_b at .* overlap"):
        skill.execute(world, params, np.random.default_rng(0))
