"""SoccerWorld / SimWorld basics: clock, resets, noise switch, ball physics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_pipeline.sim.diff_drive import DiffDriveActuator, DriveLimits
from hri_pipeline.sim.energy import WheelDrive
from hri_pipeline.sim.noise import BaseNoise
from hri_pipeline.sim.soccer import SoccerWorld


@pytest.fixture(scope="module")
def world():
    with SoccerWorld() as w:
        yield w


def test_rates_and_clock(world):
    assert world.substeps_per_control == 6
    world.reset_episode()
    world.set_robot_state(0.0, 0.0, 0.0, 0.0)
    for _ in range(20):
        world.drive(0.5, 0.0, np.random.default_rng(0))
    assert world.time_s == pytest.approx(1.0)
    world.reset_episode()
    assert world.time_s == 0.0


def test_rejects_incompatible_rates():
    with pytest.raises(ValueError):
        SoccerWorld(physics_hz=100.0, control_hz=30.0)


def test_robot_state_roundtrip_and_drive(world):
    world.reset_episode()
    world.set_robot_state(1.0, -2.0, 0.5, 0.4)
    s = world.robot_state()
    assert (s.x, s.y, s.phi, s.v) == pytest.approx((1.0, -2.0, 0.5, 0.4), abs=1e-6)
    rng = np.random.default_rng(1)
    for _ in range(40):
        world.drive(1.0, 0.0, rng)
    s2 = world.robot_state()
    assert s2.v == pytest.approx(1.0, abs=0.1)  # accelerated to v_max within 2 s
    assert math.hypot(s2.x - 1.0, s2.y + 2.0) > 1.2


def test_free_ball_slows_down(world):
    world.reset_episode()
    world.set_robot_state(4.0, 2.5, 0.0, 0.0)
    world.set_ball(0.0, 0.0, 1.0, 0.0)
    rng = np.random.default_rng(0)
    for _ in range(20):
        world.drive(0.0, 0.0, rng)
    vx, _ = world.ball_velocity()
    assert 0.3 < vx < 0.9  # rolling friction: a few tenths of m/s^2
    assert world.ball_position()[0] > 0.5


def test_noise_off_ignores_rng():
    noise = BaseNoise.off()
    assert noise.effective_latency_ticks == 0
    rng = np.random.default_rng(0)
    before = rng.bit_generator.state
    assert noise.perturb_command(0.5, 0.2, rng) == (0.5, 0.2)
    assert noise.perturb_observation(1, 2, 3, 4, rng) == (1, 2, 3, 4)
    assert rng.bit_generator.state == before


def test_noise_config_rejects_unknown_keys():
    with pytest.raises(KeyError):
        BaseNoise.from_config({"bogus": 1.0})
    assert BaseNoise.from_config({"latency_ticks": 2}).latency_ticks == 2


def test_attach_and_detach_ball(world):
    world.reset_episode()
    world.set_robot_state(0.0, 0.0, 0.0, 0.0)
    world.set_ball(world.hold_distance_m, 0.0)
    world.attach_ball(1.0)
    assert world.ball_attached and world.ball_drift_m() < 0.01
    world.reset_episode()
    assert not world.ball_attached


def test_a_control_periods_ramp_is_its_substeps_ramps():
    """``ramp`` computes a whole period at once: the same wheel speeds and work as substep by
    substep, and the speeds stay within the acceleration limits."""
    limits, noise = DriveLimits(a_max_mps2=1.0, alpha_max_radps2=6.0), BaseNoise()
    actuators = [DiffDriveActuator(limits, noise, WheelDrive(10.0, 0.33, 0.25)) for _ in range(2)]
    for actuator in actuators:
        actuator.reset(0.2, 0.0)
        actuator.command(0.9, 1.5, np.random.default_rng(3))
        actuator.command(0.9, 1.5, np.random.default_rng(4))  # past the one-tick latency
    whole = actuators[0].ramp(6, 1 / 120)
    assert whole == [step for _ in range(6) for step in actuators[1].ramp(1, 1 / 120)]
    speeds = [v for v, _, _ in whole]
    assert all(0 < b - a <= 1.0 / 120 + 1e-12 for a, b in zip(speeds, speeds[1:]))
    assert all(work > 0 for _, _, work in whole)
