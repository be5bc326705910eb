"""PowerCubeArmWorld: configuration, state get/set, noise, dynamics model, hard limits."""

from __future__ import annotations

import numpy as np
import pytest

from hri_pipeline.sim.arm import PowerCubeArmWorld
from hri_pipeline.sim.normals import NormalStream


@pytest.fixture(scope="module")
def world():
    w = PowerCubeArmWorld()
    yield w
    w.close()


@pytest.fixture(scope="module")
def ideal_world():
    w = PowerCubeArmWorld(noise=False, joint_damping_nms=0.0)
    yield w
    w.close()


def test_limits_accept_scalars_and_per_joint_dicts():
    with PowerCubeArmWorld(
        qdot_max_radps=0.8, qddot_max_radps2={"q1": 1.0, "q2": 2.0}, joint_range_rad=(-2.0, 2.0)
    ) as w:
        np.testing.assert_allclose(w.qdot_max_radps, [0.8, 0.8])
        np.testing.assert_allclose(w.qddot_max_radps2, [1.0, 2.0])
        np.testing.assert_allclose(w.q_min_rad, [-2.0, -2.0])
        np.testing.assert_allclose(w.q_max_rad, [2.0, 2.0])


def test_rejects_bad_configuration():
    with pytest.raises(ValueError, match="hard limits"):
        PowerCubeArmWorld(joint_range_rad={"q1": (-2.85, 2.85), "q2": (-2.0, 2.0)})
    with pytest.raises(ValueError, match="keys"):
        PowerCubeArmWorld(qdot_max_radps={"q1": 1.0})
    with pytest.raises(ValueError, match="positive"):
        PowerCubeArmWorld(qddot_max_radps2=0.0)


def test_set_and_get_joint_state_including_velocity(world):
    world.set_joint_state([0.3, -1.2], [0.4, -0.5])
    q, qd = world.joint_state()
    np.testing.assert_allclose(q, [0.3, -1.2])
    np.testing.assert_allclose(qd, [0.4, -0.5])
    assert world.time_s == 0.0


def test_pen_position_matches_forward_kinematics(world):
    world.set_joint_state([0.5, 0.7], [0.0, 0.0])
    expected = [
        0.35 * np.cos(0.5) + 0.30 * np.cos(1.2),
        0.35 * np.sin(0.5) + 0.30 * np.sin(1.2),
    ]
    np.testing.assert_allclose(world.pen_xy_m(), expected, atol=1e-6)


def test_measurement_noise_is_small_seeded_and_switchable(world, ideal_world):
    world.set_joint_state([0.1, 0.2], [0.3, 0.4])
    a = world.measure_joints(np.random.default_rng(5))
    b = world.measure_joints(np.random.default_rng(5))
    assert a == b
    q, qd = a
    assert 0 < np.abs(np.subtract(q, [0.1, 0.2])).max() < 5e-3
    assert 0 < np.abs(np.subtract(qd, [0.3, 0.4])).max() < 0.1
    ideal_world.set_joint_state([0.1, 0.2], [0.3, 0.4])
    q, qd = ideal_world.measure_joints(np.random.default_rng(5))
    np.testing.assert_allclose(q, [0.1, 0.2])
    np.testing.assert_allclose(qd, [0.3, 0.4])


def test_inverse_dynamics_torque_produces_the_commanded_acceleration(ideal_world):
    rng = np.random.default_rng(0)
    q, qd, qdd = [0.4, -0.9], [0.5, -0.3], [1.2, -2.0]
    ideal_world.set_joint_state(q, qd)
    ideal_world.step_torque(ideal_world.inverse_dynamics(q, qd, qdd), rng)
    _, qd_after = ideal_world.joint_state()
    np.testing.assert_allclose((qd_after - qd) / ideal_world.dt_control_s, qdd, atol=0.2)


def test_state_reset_forgets_history(world):
    def probe() -> np.ndarray:
        rng = np.random.default_rng(1)
        world.set_joint_state([0.6, -0.1], [-0.4, 0.4])
        world.begin_episode(rng)
        for _ in range(30):
            world.step_torque([0.5, -0.05], rng)
        return np.concatenate(world.joint_state())

    before = probe()
    world.set_joint_state([2.4, 2.1], [0.9, 1.2])  # run into the hard limits in between
    rng = np.random.default_rng(2)
    for _ in range(100):
        world.step_torque([40.0, 20.0], rng)
    np.testing.assert_array_equal(probe(), before)


def test_end_stops_hold_a_joint_driven_into_them(world):
    """pybullet's limits are soft end stops: a few centimradians under a steady push."""
    world.set_joint_state([2.5, 2.2], [0.9, 1.2])
    rng = np.random.default_rng(3)
    for _ in range(120):
        world.step_torque([5.0, 2.0], rng)
        q, _ = world.joint_state()
        assert np.all(q <= world.hard_max_rad + 0.03)


def test_step_and_measure_is_step_torque_then_measure_joints(world):
    """The ticks' noise from a stream of the generator is what the two calls per tick draw, and
    the generator ends where they leave it."""
    outcomes = []
    for combined in (False, True):
        rng = np.random.default_rng(11)
        world.set_joint_state([0.2, -0.3], [0.1, 0.0])
        world.reset_energy()
        world.begin_episode(rng)
        readings = [world.measure_joints(rng)]
        torques = ([0.4, -0.1], [-0.2, 0.05], [0.0, 0.1])
        if combined:
            with NormalStream(rng, block=4) as normals:  # a block smaller than a tick's draws, refilled
                readings += [world.step_and_measure(torque, normals) for torque in torques]
        else:
            for torque in torques:
                world.step_torque(torque, rng)
                readings.append(world.measure_joints(rng))
        outcomes.append((readings, world.energy_j, rng.random()))
    assert outcomes[0] == outcomes[1]
