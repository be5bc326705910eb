"""Path features: the duration model sees the detour a table in the way forces."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_pipeline.features import PathFeatures
from hri_pipeline.navigation import PathPlanner

UP = 0.5 * math.pi


def columns(rows):
    names = ("x", "y", "phi", "v", "x_g", "y_g", "phi_g", "table_a_x", "table_a_y", "table_b_x", "table_b_y")
    return {name: np.array([r[i] for r in rows], dtype=float) for i, name in enumerate(names)}


@pytest.fixture(scope="module")
def features():
    return PathFeatures(PathPlanner(body_radius_m=0.09))


def test_detour_and_turns_of_a_blocked_drive(features):
    rows = [
        (-2.0, 0.7, UP, 0.0, 2.0, 0.7, UP, -2.0, 1.5, 2.0, 1.5),  # side by side: nothing in the way
        (0.0, -1.8, UP, 0.0, 0.0, 0.6, UP, 0.0, 1.5, 0.0, -1.0),  # table b between the stand poses
    ]
    X = features.transform(columns(rows))
    f = {name: X[:, j] for j, name in enumerate(features.names)}
    assert f["path_found"].tolist() == [1.0, 1.0]
    assert f["straight_m"] == pytest.approx([4.0, 2.4])
    assert f["path_length"][0] == pytest.approx(math.hypot(4.0, 0.6) + 0.6)  # via the approach point
    assert f["path_length"][1] > f["straight_m"][1] + 2.0  # around table b
    assert f["n_corners"].tolist() == [1.0, 3.0]  # the approach point; two of b's corners and it
    assert f["corner_turn"][1] > f["corner_turn"][0]
    assert f["start_turn"][1] == pytest.approx(math.pi / 2 + math.atan2(0.15, 1.2), abs=1e-6)  # left, to b's corner
    assert f["end_turn"] == pytest.approx([0.0, 0.0], abs=1e-9)  # the approach runs along the goal heading
    assert f["approach_m"] == pytest.approx([0.6, 0.6])


def test_unreachable_goal_is_flagged_with_finite_features(features):
    X = features.transform(columns([(0.0, -2.0, 0.0, 0.0, 3.9, 0.7, UP, -2.0, 1.5, 2.0, 1.5)]))
    assert X[0, features.names.index("path_found")] == 0.0
    assert np.isfinite(X).all()
    assert X[0, features.names.index("path_length")] == pytest.approx(math.hypot(3.9, 2.7))


def test_missing_parameters_are_named(features):
    cols = columns([(0.0, -2.0, 0.0, 0.0, 1.0, 0.7, UP, -2.0, 1.5, 2.0, 1.5)])
    del cols["table_b_y"]
    with pytest.raises(KeyError, match=r"feature space 'path' needs parameters \['table_b_y'\]"):
        features.transform(cols)


def test_corners_closer_than_the_lookahead_count_as_one_turn():
    """Two left turns of 45 degrees 0.14 m apart are one 90 degree turn for a follower looking
    0.5 m ahead; 1.4 m apart they are two; a left and a right turn close together cancel."""
    from hri_pipeline.features.kernels import segment_geometry

    def combined(vertices, merge_m=0.5):
        v = np.array([vertices], dtype=float)
        out = segment_geometry(v, np.array([len(vertices)]), np.zeros(1), np.zeros(1), merge_m)
        return out[4][0]

    close = [(0.0, 0.0), (2.0, 0.0), (2.1, 0.1), (2.1, 1.0)]
    apart = [(0.0, 0.0), (2.0, 0.0), (3.0, 1.0), (3.0, 2.0)]
    zigzag = [(0.0, 0.0), (2.0, 0.0), (2.1, 0.1), (3.0, 0.1)]
    assert combined(close) == pytest.approx(math.pi / 2)
    assert combined(close, merge_m=0.1) == pytest.approx(math.pi / 4)
    assert combined(apart) == pytest.approx(math.pi / 4)
    assert combined(zigzag) == pytest.approx(math.pi / 4)  # the first corner alone; the second undoes it
    assert combined([(0.0, 0.0), (2.0, 0.0)]) == 0.0  # a straight path has no turn


def test_the_b21_feature_space_merges_corners_within_the_pursuit_lookahead():
    from hydra.utils import instantiate

    from tests.conftest import compose_config

    robot = compose_config(["robot=b21"]).robot
    features = instantiate(robot.actions.navigate.features, _convert_="all")
    assert features.merge_within_m == robot.actions.navigate.skill.pursuit.lookahead_m
    with pytest.raises(ValueError, match="merge_within_m"):
        PathFeatures(PathPlanner(), merge_within_m=-1.0)


def test_nominal_time_is_the_path_at_top_speed_plus_the_turns_made_in_place():
    """2 m straight ahead at 0.5 m/s: 4 s. A start turn below the in-place threshold costs
    nothing (the follower turns while driving), one above it is turned in place at the turn
    rate, and so is the end turn of a path that arrives facing away from the goal heading."""
    features = PathFeatures(PathPlanner(), top_speed_mps=0.5, turn_rate_radps=0.5, turn_in_place_rad=0.8)
    f = lambda X, name: X[:, features.names.index(name)]  # noqa: E731
    # no tables near the drives: (x, y, phi, v, x_g, y_g, phi_g, tables)
    far = (-2.5, 2.0, 2.5, 2.0)
    X = features.transform(columns([
        (0.0, -2.0, 0.0, 0.0, 2.0, -2.0, 0.0, *far),        # straight ahead, arriving along the goal heading
        (0.0, -2.0, 0.5, 0.0, 2.0, -2.0, 0.0, *far),        # starts turned by 0.5 rad: below the threshold
        (0.0, -2.0, UP, 0.0, 2.0, -2.0, 0.0, *far),         # starts facing away by pi/2: turned in place
    ]))
    assert f(X, "start_turn") == pytest.approx([0.0, 0.5, UP], abs=1e-6)
    expected = f(X, "path_length") / 0.5 + np.array([0.0, 0.0, UP]) / 0.5 + f(X, "end_turn") / 0.5
    assert f(X, "nominal_s") == pytest.approx(expected)
    assert f(X, "nominal_s")[0] == pytest.approx(4.0, abs=1e-6)
    assert f(X, "nominal_s")[1] == pytest.approx(f(X, "nominal_s")[0], abs=1e-3)
    assert f(X, "nominal_s")[2] > f(X, "nominal_s")[0] + UP / 0.5 - 1e-6
    for bad in ({"top_speed_mps": 0.0}, {"turn_rate_radps": -1.0}, {"turn_in_place_rad": -0.1}):
        with pytest.raises(ValueError, match="top_speed_mps and turn_rate_radps"):
            PathFeatures(PathPlanner(), **bad)


def test_the_b21_nominal_time_uses_the_drive_s_own_limits():
    from hydra.utils import instantiate

    from tests.conftest import compose_config

    robot = compose_config(["robot=b21"]).robot
    features = instantiate(robot.actions.navigate.features, _convert_="all")
    assert features.top_speed_mps == robot.actions.navigate.skill.goto_pose.v_max_mps
    assert features.turn_rate_radps == robot.actions.navigate.skill.goto_pose.omega_max_radps
    assert features.turn_in_place_rad == robot.actions.navigate.skill.pursuit.turn_in_place_rad
