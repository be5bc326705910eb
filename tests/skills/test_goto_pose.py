"""goto_pose: reaches goals within tolerance, honours goal speed, timeouts, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_pipeline.sim.soccer import SoccerWorld
from hri_pipeline.skills.base import FAILURE_TIMEOUT, Skill
from hri_pipeline.skills.goto_pose import TRAJECTORY_COLUMNS, GotoPose


def params(x, y, phi, v, x_g, y_g, phi_g, v_g):
    return dict(x=x, y=y, phi=phi, v=v, x_g=x_g, y_g=y_g, phi_g=phi_g, v_g=v_g)


FIXED = [
    params(0, 0, 0, 0, 3, 0, 0, 0),  # straight ahead
    params(0, 0, 0, 0.5, -2, 1, math.pi, 0),  # goal behind
    params(-3, -2, 1.0, 0.2, 2, 1.5, -2.5, 0.3),  # moving goal, large angle_at
]


@pytest.fixture(scope="module")
def world():
    with SoccerWorld() as w:
        yield w


def random_params(rng, world):
    half_l, half_w = world.field_length_m / 2, world.field_width_m / 2
    return params(
        rng.uniform(-half_l, half_l), rng.uniform(-half_w, half_w), rng.uniform(-math.pi, math.pi),
        rng.uniform(0, 1), rng.uniform(-half_l, half_l), rng.uniform(-half_w, half_w),
        rng.uniform(-math.pi, math.pi), rng.uniform(0, 0.3),
    )


def assert_reached(outcome, p, skill):
    tol = skill.controller.tolerance
    s = outcome.final_state
    assert outcome.success, outcome
    # true state; the controller stops on its (noisy) observation, allow the sensing noise
    assert math.hypot(s["x"] - p["x_g"], s["y"] - p["y_g"]) <= tol.position_m + 0.04
    assert abs((s["phi"] - p["phi_g"] + math.pi) % (2 * math.pi) - math.pi) <= tol.heading_rad + 0.04
    assert abs(s["v"] - p["v_g"]) <= tol.speed_mps + 0.04


def test_is_a_skill():
    skill = GotoPose()
    assert isinstance(skill, Skill)
    assert skill.parameter_names == ("x", "y", "phi", "v", "x_g", "y_g", "phi_g", "v_g")


@pytest.mark.parametrize("p", FIXED)
def test_reaches_fixed_goals(world, p):
    skill = GotoPose()
    skill.reset_to(world, p)
    assert_reached(skill.execute(world, p, np.random.default_rng(0)), p, skill)


def test_reaches_random_goals(world):
    skill, rng = GotoPose(), np.random.default_rng(42)
    for i in range(4):
        p = random_params(rng, world)
        skill.reset_to(world, p)
        assert_reached(skill.execute(world, p, np.random.default_rng(i)), p, skill)


def test_goal_speed_honoured(world):
    skill = GotoPose()
    p = params(0, 0, 0, 0, 3, 0, 0, 0.3)
    skill.reset_to(world, p)
    out = skill.execute(world, p, np.random.default_rng(0))
    assert out.success and out.final_state["v"] == pytest.approx(0.3, abs=0.12)


def test_duration_grows_with_angle_at(world):
    skill, durations = GotoPose(), []
    for angle_at in (0.0, math.pi / 2, math.pi):
        p = params(0, 0, 0, 0, 2.5, 0, angle_at, 0)
        skill.reset_to(world, p)
        durations.append(skill.execute(world, p, np.random.default_rng(0)).duration_s)
    assert durations[0] < durations[1] < durations[2]


def test_timeout_is_a_failure_outcome(world):
    skill = GotoPose(timeout_s=1.0)
    p = FIXED[0]
    skill.reset_to(world, p)
    out = skill.execute(world, p, np.random.default_rng(0))
    assert not out.success and out.failure == FAILURE_TIMEOUT
    assert out.duration_s == pytest.approx(1.0, abs=0.06)


def test_trajectory_recorded(world):
    skill = GotoPose()
    p = FIXED[0]
    skill.reset_to(world, p)
    out = skill.execute(world, p, np.random.default_rng(0), record_trajectory=True)
    assert out.trajectory_columns == TRAJECTORY_COLUMNS
    assert out.trajectory.shape[1] == 7
    assert out.trajectory[-1, 0] == pytest.approx(out.duration_s)


def test_same_seed_same_outcome_and_history_independence(world):
    skill = GotoPose()
    a, b = FIXED[1], FIXED[2]
    with SoccerWorld() as fresh:
        skill.reset_to(fresh, b)
        alone = skill.execute(fresh, b, np.random.default_rng(7))
    skill.reset_to(world, a)
    skill.execute(world, a, np.random.default_rng(3))
    skill.reset_to(world, b)
    after = skill.execute(world, b, np.random.default_rng(7))
    assert after.duration_s == alone.duration_s
    assert after.final_state == alone.final_state


def test_noise_changes_outcomes_only_through_rng():
    skill, p = GotoPose(), FIXED[2]
    with SoccerWorld() as noisy, SoccerWorld(noise={"enabled": False}) as ideal:
        finals = []
        for seed in (1, 2):
            skill.reset_to(noisy, p)
            finals.append(skill.execute(noisy, p, np.random.default_rng(seed)).final_state)
        assert finals[0] != finals[1]
        ideal_runs = []
        for seed in (1, 2):
            skill.reset_to(ideal, p)
            ideal_runs.append(skill.execute(ideal, p, np.random.default_rng(seed)))
        assert ideal_runs[0].duration_s == ideal_runs[1].duration_s
        assert ideal_runs[0].final_state == ideal_runs[1].final_state


def test_missing_parameter_raises(world):
    with pytest.raises(KeyError):
        GotoPose().execute(world, {"x": 0.0}, np.random.default_rng(0))
