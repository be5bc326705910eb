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
@pytest.mark.parametrize("arcs", [True, False])
def test_keeps_ball_and_arrives(world, p, arcs):
    skill = DribbleBall(arcs=arcs, pivot_omega_radps=0.8 if arcs else 0.4)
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


def test_turn_drive_turn_pivots_in_place_and_costs_time_per_radian(world):
    skill = DribbleBall(arcs=False, pivot_omega_radps=0.4)
    durations = []
    for heading in (0.0, 1.0, 2.0, 3.0):  # start heading off the straight line to the goal
        p = params(-1.5, 0, heading, 0, 1.5, 0, 0, 0)
        skill.reset_to(world, p)
        out = skill.execute(world, p, np.random.default_rng(0), record_trajectory=True)
        assert out.success, out
        durations.append(out.duration_s)
        if heading == 3.0:  # the first seconds: turning on the spot with the ball
            early = out.trajectory[out.trajectory[:, 0] < 4.0]
            assert np.ptp(early[:, 1]) < 0.1 and np.ptp(early[:, 2]) < 0.1
    steps = np.diff(durations)
    assert np.all(steps > 0.6 * 1.0 / 0.4)  # each radian more is pivoted at <= 0.4 rad/s


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_near_goal_off_heading_does_not_loop(world, seed):
    """A goal 0.3 m away, 0.9 rad to the left: a forward-only arc path there is a loop; the
    pivot-straight-pivot plan (replanned from where the pivot ended) takes seconds."""
    skill = DribbleBall(turn_radius_m=0.8, omega_max_radps=0.5)
    p = params(3.42, -1.89, 1.91, 0.28, 3.11, -1.91, 2.82, 0.0)
    skill.reset_to(world, p)
    out = skill.execute(world, p, np.random.default_rng(seed))
    assert out.success and out.duration_s < 6.0, out
