"""What the controller sees of the base: white noise by default; sensing latency and a
drifting localisation error for the real-robot proxy (robot=pioneer_real)."""

from __future__ import annotations

import numpy as np
import pytest

from hri_pipeline.sim.noise import BaseNoise, PoseSensor
from hri_pipeline.sim.soccer import SoccerWorld

QUIET = dict(position_std_m=0.0, heading_std_rad=0.0, speed_std_mps=0.0)


def test_default_sensor_is_the_white_noise_it_always_was():
    noise = BaseNoise()
    sensor, a, b = PoseSensor(noise), np.random.default_rng(5), np.random.default_rng(5)
    sensor.begin_episode(a)
    sensor.record((9.0, 9.0, 0.0, 0.0), a)  # no latency, no drift: nothing kept, no draw
    assert sensor.sense((1.0, 2.0, 0.5, 0.3), a) == noise.perturb_observation(1.0, 2.0, 0.5, 0.3, b)
    assert a.random() == b.random()  # the same number of draws


def test_latency_shows_the_state_of_that_many_ticks_ago():
    sensor, rng = PoseSensor(BaseNoise(sensing_latency_ticks=2, **QUIET)), np.random.default_rng(0)
    states = [(0.1 * k, 0.0, 0.0, 1.0) for k in range(6)]
    assert sensor.sense(states[0], rng) == states[0]  # just placed: nothing older yet
    for k, state in enumerate(states):
        sensor.record(state, rng)
        if k >= 2:
            assert sensor.sense(state, rng) == states[k - 2]
    sensor.reset()
    assert sensor.sense(states[5], rng) == states[5]


def test_localisation_error_drifts_slowly_around_zero():
    noise = BaseNoise(localisation_drift_std_m=0.05, localisation_drift_corr=0.98, **QUIET)
    sensor, rng = PoseSensor(noise), np.random.default_rng(1)
    errors = []
    for episode in range(40):
        sensor.begin_episode(rng)
        for _ in range(200):
            sensor.record((0.0, 0.0, 0.0, 0.0), rng)
            errors.append(sensor.sense((0.0, 0.0, 0.0, 0.0), rng)[:2])
    e = np.asarray(errors)
    assert np.abs(e.mean(axis=0)).max() < 0.015
    assert e.std(axis=0) == pytest.approx([0.05, 0.05], rel=0.2)
    lag1 = np.corrcoef(e[:-1, 0], e[1:, 0])[0, 1]
    assert lag1 > 0.95  # slowly varying, unlike white sensing noise


def test_a_driving_robot_is_seen_behind_where_it_is():
    with SoccerWorld(noise=dict(sensing_latency_ticks=3, **QUIET)) as world:
        rng = np.random.default_rng(2)
        world.reset_episode()
        world.set_robot_state(0.0, 0.0, 0.0, 0.8)
        world.begin_episode(rng)
        for _ in range(30):
            world.drive(0.8, 0.0, rng)
        seen, true = world.sense_robot(rng), world.robot_state()
        assert true.x - seen.x == pytest.approx(3 * world.dt_control_s * true.v, rel=0.25)
