"""approach_ball: goal behind the ball, collision detection."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_pipeline.sim.soccer import SoccerWorld
from hri_pipeline.skills.approach_ball import ApproachBall
from hri_pipeline.skills.base import FAILURE_COLLISION


@pytest.fixture(scope="module")
def world():
    with SoccerWorld() as w:
        yield w


def params(x, y, phi, v, ball_x, ball_y, phi_g, v_g):
    return dict(x=x, y=y, phi=phi, v=v, x_g=ball_x, y_g=ball_y, phi_g=phi_g, v_g=v_g)


def test_robot_goal_is_behind_the_ball(world):
    skill = ApproachBall(ball_gap_m=0.05)
    gx, gy, gphi, gv = skill.robot_goal(world, params(0, 0, 0, 0, 2.0, 1.0, math.pi / 2, 0.2))
    assert (gx, gy, gphi, gv) == pytest.approx((2.0, 1.0 - world.pocket_distance_m - 0.05, math.pi / 2, 0.2))


def test_straight_behind_succeeds_with_ball_at_the_bar(world):
    skill = ApproachBall()
    p = params(-3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    skill.reset_to(world, p)
    out = skill.execute(world, p, np.random.default_rng(0))
    assert out.success, out
    bx, _ = world.ball_position()
    assert bx == pytest.approx(0.0, abs=0.01)  # ball not pushed
    assert bx - out.final_state["x"] < world.pocket_distance_m + skill.ball_gap_m + 0.15


def test_in_front_facing_the_ball_with_opposite_heading_collides(world):
    skill = ApproachBall()
    p = params(2.0, 0.0, math.pi, 0.0, 0.0, 0.0, 0.0, 0.0)
    skill.reset_to(world, p)
    out = skill.execute(world, p, np.random.default_rng(0))
    assert not out.success and out.failure == FAILURE_COLLISION
    assert out.duration_s > 0.0


def test_history_independent(world):
    skill = ApproachBall()
    a = params(2.0, 0.0, math.pi, 0.0, 0.0, 0.0, 0.0, 0.0)
    b = params(-2.0, 1.0, 0.3, 0.5, 1.0, -1.0, -0.5, 0.1)
    with SoccerWorld() as fresh:
        skill.reset_to(fresh, b)
        alone = skill.execute(fresh, b, np.random.default_rng(5))
    skill.reset_to(world, a)
    skill.execute(world, a, np.random.default_rng(1))  # leaves a pushed ball and contacts
    skill.reset_to(world, b)
    after = skill.execute(world, b, np.random.default_rng(5))
    assert (after.duration_s, after.failure, after.final_state) == (
        alone.duration_s, alone.failure, alone.final_state,
    )


def test_ball_not_at_the_goal_is_missed(world):
    from hri_pipeline.skills.approach_ball import FAILURE_BALL_MISSED

    skill = ApproachBall()
    p = params(-3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    skill.reset_to(world, p)
    world.set_ball(0.0, 1.0)  # pushed away before the approach (e.g. by a goto_pose)
    out = skill.execute(world, p, np.random.default_rng(0))
    assert not out.success and out.failure == FAILURE_BALL_MISSED
    assert out.duration_s > 2.0  # it drove to the goal pose, then found no ball in the bar


def test_arrival_leaves_ball_in_the_pocket(world):
    skill = ApproachBall()
    p = params(-2.0, 0.3, 0.0, 0.2, 0.0, 0.0, 0.0, 0.2)
    skill.reset_to(world, p)
    out = skill.execute(world, p, np.random.default_rng(3))
    assert out.success, out
    assert world.ball_drift_m() <= skill.capture_m


@pytest.mark.parametrize(
    "start, expect_success",
    [
        ((-2.5, 1.5, 1.5), True),  # behind the ball, off to the side: lined-up approach
        ((-1.5, -2.0, 0.0), True),
        ((2.0, 1.5, -2.0), False),  # in front of it: the direct swing-in bumps into the ball
        ((2.5, -1.0, 2.5), False),
    ],
)
def test_outcome_is_set_by_the_start_pose_not_the_noise(world, start, expect_success):
    skill = ApproachBall()
    p = params(*start, 0.0, 0.0, 0.0, 0.0, 0.0)
    outcomes = []
    for seed in range(3):
        skill.reset_to(world, p)
        outcomes.append(skill.execute(world, p, np.random.default_rng(seed)))
    assert [o.success for o in outcomes] == [expect_success] * 3, outcomes
    if not expect_success:
        assert {o.failure for o in outcomes} == {FAILURE_COLLISION}


def test_goto_pose_near_ball_fails_when_it_drives_through_the_ball(world):
    from hri_pipeline.skills.approach_ball import GotoPoseNearBall

    skill = GotoPoseNearBall()
    through = dict(x=-2.0, y=0.0, phi=0.0, v=0.0, x_g=2.0, y_g=0.0, phi_g=0.0, v_g=0.0, ball_x=0.0, ball_y=0.0)
    skill.reset_to(world, through)
    assert skill.execute(world, through, np.random.default_rng(0)).failure == FAILURE_COLLISION
    past = {**through, "ball_y": 1.5}
    skill.reset_to(world, past)
    out = skill.execute(world, past, np.random.default_rng(0))
    assert out.success, out
    assert world.ball_position() == pytest.approx((0.0, 1.5), abs=1e-3)  # untouched


def test_a_start_with_the_ball_inside_the_robot_is_no_valid_start(world):
    skill = ApproachBall()
    skill.reset_to(world, params(0.0, 0.0, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0))  # ball between the bar plates' roots
    assert not skill.start_is_valid(world)
    skill.reset_to(world, params(0.0, 0.0, 0.0, 0.0, -0.4, 0.0, 0.0, 0.0))  # 4 cm behind the chassis
    assert skill.start_is_valid(world)


def test_random_starts_redraw_impossible_ones_from_the_same_seed(world):
    from hri_pipeline.pipeline.episodes import draw_episode
    from hri_pipeline.pipeline.sampling import parse_sampler

    sampler = {"x": {"low": -0.6, "high": 0.6}, "y": {"low": -0.6, "high": 0.6}, "phi": {"low": -3.0, "high": 3.0},
               "v": {"value": 0.0}, "x_g": {"value": 0.0}, "y_g": {"value": 0.0}, "phi_g": {"value": 0.0}, "v_g": {"value": 0.0}}
    skill = ApproachBall()
    distributions = parse_sampler(sampler, skill.parameter_names)
    drawn = [draw_episode(skill, world, distributions, np.random.default_rng(seed)) for seed in range(20)]
    for p in drawn:
        skill.reset_to(world, p)
        assert skill.start_is_valid(world)
    assert drawn == [draw_episode(skill, world, distributions, np.random.default_rng(seed)) for seed in range(20)]
    inside = parse_sampler({**sampler, "x": {"value": 0.0}, "y": {"value": 0.0}}, skill.parameter_names)
    with pytest.raises(RuntimeError, match="approach_ball.*no valid start"):
        draw_episode(skill, world, inside, np.random.default_rng(0))
