"""dribble_ball: keeps the ball on gentle paths, ball coordinates, ball loss."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_pipeline.sim.soccer import SoccerWorld
from hri_pipeline.skills.approach_ball import ApproachBall
from hri_pipeline.skills.base import FAILURE_BALL_LOST
from hri_pipeline.skills.dribble_ball import DribbleBall


@pytest.fixture(scope="module")
def world():
    with SoccerWorld() as w:
        yield w


def params(x, y, phi, v, x_g, y_g, phi_g, v_g):
    return dict(x=x, y=y, phi=phi, v=v, x_g=x_g, y_g=y_g, phi_g=phi_g, v_g=v_g)


@pytest.mark.parametrize(
    "p",
    [
        params(0, 0, 0, 0, 2.5, 0, 0, 0),
        params(0, 0, 0, 0.3, 2.0, 1.5, 1.2, 0),
        params(-1, 1, -0.5, 0.2, 1.0, -1.0, -1.5, 0.2),
    ],
)
def test_keeps_ball_and_arrives(world, p):
    skill = DribbleBall()
    skill.reset_to(world, p)
    assert world.ball_drift_m() < 0.01
    out = skill.execute(world, p, np.random.default_rng(0), record_trajectory=True)
    assert out.success, out
    s = out.final_state  # ball coordinates
    assert math.hypot(s["x"] - p["x_g"], s["y"] - p["y_g"]) < 0.2
    assert world.ball_attached and world.ball_drift_m() < 0.05
    ball_xy = out.trajectory[:, 5:7]
    robot_xy = out.trajectory[:, 1:3]
    gap = np.hypot(*(ball_xy - robot_xy).T)
    assert np.all(np.abs(gap - world.hold_distance_m) < 0.05)


def test_dribbling_is_slower_than_driving(world):
    from hri_pipeline.skills.goto_pose import GotoPose

    p = params(0, 0, 0, 0, 3.0, 0, math.pi / 2, 0)
    dribble = DribbleBall()
    dribble.reset_to(world, p)
    t_dribble = dribble.execute(world, p, np.random.default_rng(0)).duration_s
    goto = GotoPose()
    goto.reset_to(world, p)
    assert t_dribble > goto.execute(world, p, np.random.default_rng(0)).duration_s


def test_ball_far_from_bar_is_lost(world):
    skill = DribbleBall()
    world.reset_episode()
    world.set_robot_state(0, 0, 0, 0)
    world.set_ball(2.0, 2.0)
    out = skill.execute(world, params(0, 0, 0, 0, 1, 0, 0, 0), np.random.default_rng(0))
    assert out.failure == FAILURE_BALL_LOST


def test_weak_hold_loses_ball_on_hard_moves(world):
    skill = DribbleBall(max_force_n=0.02, v_max_mps=1.0, a_max_mps2=1.0, omega_max_radps=2.0,
                        lateral_accel_max_mps2=10.0)
    p = params(0, 0, 0, 0, -2.0, 0.5, math.pi, 0)
    skill.reset_to(world, p)
    out = skill.execute(world, p, np.random.default_rng(0))
    assert out.failure == FAILURE_BALL_LOST
    assert not world.ball_attached


def test_approach_goal_feeds_dribble_start(world):
    approach, dribble = ApproachBall(), DribbleBall()
    p = params(-3.0, 0.5, 0.0, 0.0, 0.0, 0.5, 0.0, 0.2)
    approach.reset_to(world, p)
    assert approach.execute(world, p, np.random.default_rng(0)).success
    start = dribble.start_state(world)
    assert math.hypot(start["x"] - 0.0, start["y"] - 0.5) < 0.05  # the ball, still in place
    out = dribble.execute(world, dict(start, x_g=2.0, y_g=1.5, phi_g=0.8, v_g=0.0), np.random.default_rng(1))
    assert out.success, out
