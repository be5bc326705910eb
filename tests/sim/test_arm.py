"""PowerCubeArmWorld: configuration, state get/set, noise, dynamics model, hard limits."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from hri_pipeline.sim.arm import PowerCubeArmWorld
from hri_pipeline.sim.normals import NormalStream


def drive(world: PowerCubeArmWorld, torque: tuple[float, float], ticks: int, rng: np.random.Generator) -> None:
    """``ticks`` control ticks at a constant commanded torque."""
    with NormalStream(rng) as normals:
        tick = world.torque_ticker(normals if world.noise else None)
        for _ in range(ticks):
            tick(*torque)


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
    q, qd, qdd = [0.4, -0.9], [0.5, -0.3], [1.2, -2.0]
    ideal_world.set_joint_state(q, qd)
    ideal_world.torque_ticker(None)(*ideal_world.inverse_dynamics(q, qd, qdd))
    _, qd_after = ideal_world.joint_state()
    np.testing.assert_allclose((qd_after - qd) / ideal_world.dt_control_s, qdd, atol=0.2)


def test_closed_form_inverse_dynamics_is_pybullets(world):
    """The closed form identified from the mass matrix gives pybullet's torques to rounding,
    far from the states it was checked at on construction."""
    rng = np.random.default_rng(42)
    for _ in range(200):
        q, qd, qdd = rng.uniform(-2.9, 2.9, 2).tolist(), rng.uniform(-3, 3, 2).tolist(), rng.uniform(-100, 100, 2).tolist()
        expected = p.calculateInverseDynamics(world.arm, q, qd, qdd, 0, world.client_id)
        np.testing.assert_allclose(world.inverse_dynamics(q, qd, qdd), expected, rtol=1e-10, atol=1e-12)


def test_state_reset_forgets_history(world):
    def probe() -> np.ndarray:
        rng = np.random.default_rng(1)
        world.set_joint_state([0.6, -0.1], [-0.4, 0.4])
        world.begin_episode(rng)
        drive(world, (0.5, -0.05), 30, rng)
        return np.concatenate(world.joint_state())

    before = probe()
    world.set_joint_state([2.4, 2.1], [0.9, 1.2])  # run into the hard limits in between
    drive(world, (40.0, 20.0), 100, np.random.default_rng(2))
    np.testing.assert_array_equal(probe(), before)


def test_end_stops_hold_a_joint_driven_into_them(world):
    """pybullet's limits are soft end stops: a few centimradians under a steady push."""
    world.set_joint_state([2.5, 2.2], [0.9, 1.2])
    with NormalStream(np.random.default_rng(3)) as normals:
        tick = world.torque_ticker(normals)
        for _ in range(120):
            tick(5.0, 2.0)
            q, _ = world.joint_state()
            assert np.all(q <= world.hard_max_rad + 0.03)


def test_a_tick_draws_torque_then_reading_noise_and_reads_the_state_it_stepped_to(world):
    """Six normals a tick from the stream, in order: torque noise, then encoder and velocity
    noise on the true state after the step; the generator ends 6 normals a tick further."""
    rng, copy = np.random.default_rng(11), np.random.default_rng(11)
    world.set_joint_state([0.2, -0.3], [0.1, 0.0])
    world.begin_episode(rng)
    copy.standard_normal(2)  # begin_episode's bias
    with NormalStream(rng, block=4) as normals:  # a block smaller than a tick's draws, refilled
        tick = world.torque_ticker(normals)
        for torque in ((0.4, -0.1), (-0.2, 0.05), (0.0, 0.1)):
            reading = tick(*torque)
            noise = copy.standard_normal(6)
            q, qd = world.joint_state()
            expected = np.concatenate([q + world.encoder_noise_rad * noise[2:4], qd + world.velocity_noise_radps * noise[4:]])
            np.testing.assert_allclose(reading, expected, rtol=0, atol=1e-15)
    assert rng.random() == copy.random()


def test_a_tick_saturates_the_torque_and_meters_the_motors_work(ideal_world):
    """Beyond ``torque_max_nm`` a command acts as the limit; the energy is |tau x qd| over the
    period, qd measured before the tick."""
    steps = []
    for command in ((100.0, -50.0), (40.0, -20.0)):
        ideal_world.set_joint_state([0.1, 0.2], [0.3, -0.2])
        ideal_world.reset_energy()
        steps.append((ideal_world.torque_ticker(None)(*command), ideal_world.energy_j))
    assert steps[0] == steps[1]
    assert steps[1][1] == pytest.approx((40.0 * 0.3 + 20.0 * 0.2) * ideal_world.dt_control_s)


def test_stepping_the_world_outside_its_ticker_is_an_error(ideal_world):
    """The ticker carries the joint velocities friction acts on: a step it did not take would
    make them stale."""
    ideal_world.set_joint_state([0.1, 0.2], [0.0, 0.0])
    tick = ideal_world.torque_ticker(None)
    tick(0.1, 0.1)
    ideal_world.step_physics()
    with pytest.raises(RuntimeError, match="outside its torque ticker"):
        tick(0.1, 0.1)


def test_a_noisy_arm_needs_a_normal_stream(world):
    with pytest.raises(ValueError, match="NormalStream"):
        world.torque_ticker(None)
