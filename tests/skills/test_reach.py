"""Reach skill and its joint-trajectory planner: arrival, limits, failures, reproducibility."""

from __future__ import annotations

import numpy as np
import pytest

from hri_pipeline.sim.arm import PowerCubeArmWorld
from hri_pipeline.skills.base import FAILURE_TIMEOUT, FAILURE_UNREACHABLE, Skill
from hri_pipeline.skills.joint_trajectory import _is_feasible, min_sync_time_s, plan_synchronised
from hri_pipeline.skills.reach import TRAJECTORY_COLUMNS, Reach

V_MAX = np.array([0.9, 1.2])
A_MAX = np.array([1.5, 2.5])


def params(q, qd, q_g, qd_g) -> dict[str, float]:
    return dict(
        q1=q[0], q2=q[1], qd1=qd[0], qd2=qd[1],
        q1_g=q_g[0], q2_g=q_g[1], qd1_g=qd_g[0], qd2_g=qd_g[1],
    )


def random_params(rng: np.random.Generator, world: PowerCubeArmWorld) -> dict[str, float]:
    vm = world.qdot_max_radps
    return params(
        rng.uniform(world.q_min_rad, world.q_max_rad), rng.uniform(-0.5, 0.5, 2) * vm,
        rng.uniform(world.q_min_rad, world.q_max_rad), rng.uniform(-0.5, 0.5, 2) * vm,
    )


def run(skill: Reach, world: PowerCubeArmWorld, p: dict[str, float], seed: int = 0, **kw):
    skill.reset_to(world, p)
    return skill.execute(world, p, np.random.default_rng(seed), **kw)


@pytest.fixture(scope="module")
def world():
    w = PowerCubeArmWorld()
    yield w
    w.close()


@pytest.fixture(scope="module")
def reach() -> Reach:
    return Reach()


# -- planner ---------------------------------------------------------------------------------
@pytest.mark.parametrize("d, expected_s", [(0.1, 2 * np.sqrt(0.1 / 1.5)), (2.0, 2.0 / 0.9 + 0.9 / 1.5)])
def test_rest_to_rest_time_is_the_bang_bang_or_trapezoid_time(d, expected_s):
    t = min_sync_time_s(np.zeros(1), np.zeros(1), np.array([d]), np.zeros(1), 0.9, 1.5)
    assert t == pytest.approx(expected_s)


def test_planned_profiles_end_at_goal_within_limits_and_are_minimal():
    rng = np.random.default_rng(0)
    for _ in range(200):
        q0, qg = rng.uniform(-2.5, 2.5, 2), rng.uniform(-2.5, 2.5, 2)
        v0, vg = rng.uniform(-1, 1, 2) * V_MAX, rng.uniform(-1, 1, 2) * V_MAX
        plan = plan_synchronised(q0, v0, qg, vg, V_MAX, A_MAX)
        q, qd, _ = plan.sample(plan.duration_s)
        np.testing.assert_allclose(q, qg, atol=1e-9)
        np.testing.assert_allclose(qd, vg, atol=1e-9)
        _, qd_t, qdd_t = plan.sample(np.linspace(0.0, plan.duration_s, 300))
        assert np.all(np.abs(qd_t) <= V_MAX + 1e-9)
        assert np.all(np.abs(qdd_t) <= A_MAX + 1e-9)
        earlier = plan.duration_s * 0.999
        d = qg - q0
        assert not all(_is_feasible(d[i], v0[i], vg[i], A_MAX[i], V_MAX[i], earlier) for i in range(2))


def test_synchronisation_skips_a_joints_infeasible_time_gap():
    """Joint 1 already moves at goal speed over a short distance; joint 2 needs longer. Joint 1
    cannot simply take 'a bit longer' (it would have to slow down and speed up again within
    the distance), so the common time lies beyond the gap where joint 1 turns back."""
    q0, v0 = np.array([0.0, 0.0]), np.array([0.9, 0.0])
    qg, vg = np.array([0.1, 1.5]), np.array([0.9, 0.0])
    alone = min_sync_time_s(q0[:1], v0[:1], qg[:1], vg[:1], 0.9, 1.5)
    plan = plan_synchronised(q0, v0, qg, vg, 0.9, 1.5)
    assert alone == pytest.approx(0.1 / 0.9)
    assert plan.duration_s > 2.0
    lo, hi = plan.profiles[0].extreme_positions()
    assert lo < 0.0  # it backs up


# -- skill -----------------------------------------------------------------------------------
def test_reach_satisfies_the_skill_protocol(reach):
    assert isinstance(reach, Skill)
    assert reach.name == "reach"
    assert reach.parameter_names == ("q1", "q2", "qd1", "qd2", "q1_g", "q2_g", "qd1_g", "qd2_g")


def test_start_state_reads_the_arm(world, reach):
    reach.reset_to(world, params((0.3, -0.2), (0.1, 0.4), (0.0, 0.0), (0.0, 0.0)))
    state = reach.start_state(world)
    assert state == pytest.approx(dict(q1=0.3, q2=-0.2, qd1=0.1, qd2=0.4))


def _assert_arrived(reach: Reach, outcome, p: dict[str, float]) -> None:
    assert outcome.success, outcome
    f = outcome.final_state
    for i in (1, 2):
        assert abs(f[f"q{i}"] - p[f"q{i}_g"]) <= reach.position_tolerance_rad
        assert abs(f[f"qd{i}"] - p[f"qd{i}_g"]) <= reach.velocity_tolerance_radps


@pytest.mark.parametrize(
    "q, qd, q_g, qd_g",
    [
        ((0.0, 0.0), (0.0, 0.0), (1.5, -1.0), (0.0, 0.0)),  # rest to rest
        ((-2.0, 1.0), (0.0, 0.0), (1.0, -0.5), (0.5, -0.6)),  # pass through with velocity
        ((1.0, 1.0), (0.6, -0.8), (-1.0, 1.5), (0.0, 0.0)),  # moving start, moving away
        ((0.5, -0.5), (-0.4, 0.5), (0.6, -0.4), (0.4, 0.5)),  # short hop, must turn around
    ],
)
def test_reach_arrives_within_tolerance(world, reach, q, qd, q_g, qd_g):
    p = params(q, qd, q_g, qd_g)
    outcome = run(reach, world, p)
    _assert_arrived(reach, outcome, p)
    plan_s = min_sync_time_s(np.array(q), np.array(qd), np.array(q_g), np.array(qd_g),
                             world.qdot_max_radps, world.qddot_max_radps2)
    assert outcome.duration_s == pytest.approx(plan_s, abs=0.1)


def test_random_reaches_arrive_and_respect_joint_limits(world, reach):
    rng = np.random.default_rng(42)
    for k in range(15):
        p = random_params(rng, world)
        outcome = run(reach, world, p, seed=k, record_trajectory=True)
        _assert_arrived(reach, outcome, p)
        q = outcome.trajectory[:, 1:3]
        assert np.all(q >= world.hard_min_rad) and np.all(q <= world.hard_max_rad)
        qd = outcome.trajectory[:, 3:5]
        assert np.all(np.abs(qd) <= world.qdot_max_radps + 0.05)


def test_reach_near_the_limit_turns_back_inside_the_hard_stop(world, reach):
    p = params((2.4, -2.1), (0.9, -1.2), (2.5, -2.2), (-0.9, 1.2))
    outcome = run(reach, world, p, record_trajectory=True)
    _assert_arrived(reach, outcome, p)
    q = outcome.trajectory[:, 1:3]
    assert q[:, 0].max() > 2.5 and q[:, 0].max() < world.hard_max_rad[0]
    assert q[:, 1].min() < -2.2 and q[:, 1].min() > world.hard_min_rad[1]


@pytest.mark.parametrize(
    "q_g, qd_g", [((2.7, 0.0), (0.0, 0.0)), ((0.0, 0.0), (0.0, 1.5))]
)
def test_goal_outside_range_or_speed_limit_is_unreachable(world, reach, q_g, qd_g):
    outcome = run(reach, world, params((0.0, 0.0), (0.0, 0.0), q_g, qd_g))
    assert not outcome.success and outcome.failure == FAILURE_UNREACHABLE
    assert outcome.duration_s == 0.0


def test_timeout_is_a_failure_outcome(world):
    short = Reach(timeout_s=0.5)
    outcome = run(short, world, params((-2.0, 0.0), (0.0, 0.0), (2.0, 0.0), (0.0, 0.0)))
    assert not outcome.success and outcome.failure == FAILURE_TIMEOUT
    assert outcome.duration_s == pytest.approx(0.5, abs=world.dt_control_s)


def test_reference_sampled_in_blocks_is_the_reference_sampled_at_once(world):
    """Tracking samples the reference a block at a time; the samples do not depend on it."""
    plan = plan_synchronised(np.array([-2.0, 0.5]), np.zeros(2), np.array([2.0, -0.5]), np.array([0.3, 0.0]), V_MAX, A_MAX)
    t_s = np.arange(2400) * world.dt_control_s
    blocks = Reach._reference(world, plan, t_s[:700]) + Reach._reference(world, plan, t_s[700:])
    assert blocks == Reach._reference(world, plan, t_s)


def test_same_seed_same_outcome_other_seed_slightly_different(world, reach):
    p = params((0.2, -0.4), (0.3, 0.0), (-1.3, 1.1), (0.0, 0.4))
    a = run(reach, world, p, seed=7, record_trajectory=True)
    b = run(reach, world, p, seed=7, record_trajectory=True)
    assert a.duration_s == b.duration_s
    np.testing.assert_array_equal(a.trajectory, b.trajectory)
    others = [run(reach, world, p, seed=s, record_trajectory=True) for s in range(8, 12)]
    assert any(not np.array_equal(o.trajectory, a.trajectory) for o in others)
    assert all(abs(o.duration_s - a.duration_s) < 0.1 for o in others)


def test_history_independence(reach):
    p_first = params((-1.0, 2.0), (0.4, -0.5), (2.4, -2.1), (0.8, -1.0))
    p = params((0.5, 0.5), (0.0, 0.3), (-0.5, -1.5), (-0.2, 0.0))
    with PowerCubeArmWorld() as fresh:
        alone = run(reach, fresh, p, seed=3, record_trajectory=True)
    with PowerCubeArmWorld() as used:
        run(reach, used, p_first, seed=99)
        after = run(reach, used, p, seed=3, record_trajectory=True)
    assert after.duration_s == alone.duration_s
    np.testing.assert_array_equal(after.trajectory, alone.trajectory)


def test_noise_off_is_deterministic_whatever_the_rng():
    p = params((0.2, -0.4), (0.3, 0.0), (-1.3, 1.1), (0.0, 0.4))
    reach = Reach()
    with PowerCubeArmWorld(noise=False) as ideal:
        a = run(reach, ideal, p, seed=1, record_trajectory=True)
        b = run(reach, ideal, p, seed=2, record_trajectory=True)
    assert a.success and a.duration_s == b.duration_s
    np.testing.assert_array_equal(a.trajectory, b.trajectory)


def test_chained_reach_starts_from_the_state_the_previous_one_left(world, reach):
    rng = np.random.default_rng(0)
    first = params((0.0, 0.0), (0.0, 0.0), (1.0, 1.0), (0.5, 0.5))
    reach.reset_to(world, first)
    out1 = reach.execute(world, first, rng)
    f = out1.final_state
    second = params((f["q1"], f["q2"]), (f["qd1"], f["qd2"]), (1.5, 0.5), (0.0, 0.0))
    out2 = reach.execute(world, second, rng)  # no reset: a moving start
    _assert_arrived(reach, out2, second)


def test_trajectory_recording(world, reach):
    p = params((0.0, 0.0), (0.0, 0.0), (0.5, 0.5), (0.0, 0.0))
    outcome = run(reach, world, p, record_trajectory=True)
    assert outcome.trajectory_columns == TRAJECTORY_COLUMNS == ("t", "q1", "q2", "qd1", "qd2")
    t = outcome.trajectory[:, 0]
    assert t[0] == 0.0 and t[-1] == pytest.approx(outcome.duration_s)
    assert np.all(np.diff(t) > 0)
    assert run(reach, world, p).trajectory is None


def test_missing_parameter_is_reported(world, reach):
    p = params((0.0, 0.0), (0.0, 0.0), (0.5, 0.5), (0.0, 0.0))
    del p["qd2_g"]
    with pytest.raises(KeyError, match="qd2_g"):
        reach.execute(world, p, np.random.default_rng(0))
