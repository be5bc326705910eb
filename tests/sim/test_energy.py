"""Energy of the drives: the wheel-work and joint-work formulas on hand-made motions, and the
meters of the worlds (a skill's episode reports what its drives spent)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_pipeline.sim.energy import GRAVITY_MPS2, WheelDrive, joint_power_w
from hri_pipeline.sim.noise import BaseNoise
from hri_pipeline.sim.soccer import SoccerWorld
from hri_pipeline.skills.goto_pose import GotoPose

DRIVE = WheelDrive(mass_kg=10.0, track_m=0.4, radius_m=0.25, rolling_resistance=0.02)


def test_cruising_costs_the_rolling_resistance_only():
    assert DRIVE.power_w(0.5, 0.0, 0.0, 0.0) == pytest.approx(0.02 * 10.0 * GRAVITY_MPS2 * 0.5)
    assert DRIVE.power_w(-0.5, 0.0, 0.0, 0.0) == pytest.approx(0.02 * 10.0 * GRAVITY_MPS2 * 0.5)


def test_accelerating_and_braking_both_cost_the_inertial_work():
    rolling = 0.02 * 10.0 * GRAVITY_MPS2 * 0.5
    assert DRIVE.power_w(0.5, 0.0, 1.0, 0.0) == pytest.approx(10.0 * 1.0 * 0.5 + rolling)
    assert DRIVE.power_w(0.5, 0.0, -1.0, 0.0) == pytest.approx(abs(-10.0 * 0.5 + rolling))  # no recuperation
    assert DRIVE.power_w(0.0, 0.0, 1.0, 0.0) == 0.0  # standing still: nothing moves yet


def test_turning_in_place_moves_both_wheels_against_rolling_and_the_yaw_inertia():
    wheel_speed = 1.0 * 0.2
    rolling = 0.02 * 5.0 * GRAVITY_MPS2
    assert DRIVE.power_w(0.0, 1.0, 0.0, 0.0) == pytest.approx(2 * rolling * wheel_speed)
    inertia = 0.5 * 10.0 * 0.25**2
    turning = inertia * 2.0 / 0.4  # each wheel's share of I alpha over the half track
    assert DRIVE.power_w(0.0, 1.0, 0.0, 2.0) == pytest.approx(2 * (rolling + turning) * wheel_speed)


def test_joint_power_sums_the_magnitudes_of_a_hand_made_trace():
    torques = [[2.0, -1.0], [1.0, 1.0], [-3.0, 0.5]]
    velocities = [[0.5, 0.5], [-1.0, 2.0], [0.2, -4.0]]
    work = sum(joint_power_w(t, v) for t, v in zip(torques, velocities)) * 0.1
    assert work == pytest.approx(0.1 * (1.0 + 0.5 + 1.0 + 2.0 + 0.6 + 2.0))
    with pytest.raises(ValueError):
        joint_power_w([1.0], [1.0, 2.0])


def test_a_bad_drive_train_is_refused():
    with pytest.raises(ValueError, match="positive mass"):
        WheelDrive(mass_kg=0.0, track_m=0.3, radius_m=0.2)


def test_a_goto_pose_episode_reports_at_least_the_rolling_work_over_its_path_and_more_for_a_longer_drive():
    skill = GotoPose(v_max_mps=1.0, a_max_mps2=1.0, omega_max_radps=2.0)
    spent = {}
    with SoccerWorld(noise=BaseNoise(enabled=False)) as world:
        for goal_x in (1.5, 3.0):
            params = {"x": 0.0, "y": 0.0, "phi": 0.0, "v": 0.0, "x_g": goal_x, "y_g": 0.0, "phi_g": 0.0, "v_g": 0.0}
            skill.reset_to(world, params)
            world.add_energy(123.0)  # whatever ran before
            outcome = skill.execute(world, params, np.random.default_rng(0))
            assert outcome.success and outcome.energy_j == world.energy_j
            spent[goal_x] = outcome.energy_j
    rolling_per_m = 0.02 * 10.0 * GRAVITY_MPS2  # SoccerWorld's default mass and rolling resistance
    assert spent[1.5] > 1.5 * rolling_per_m * 0.9
    assert spent[3.0] > spent[1.5]
    assert math.isfinite(spent[3.0]) and spent[3.0] < 3.0 * rolling_per_m + 10.0 * 1.0**2  # rolling + two speed ramps


def test_a_longer_powercube_reach_spends_more():
    from hri_pipeline.sim.arm import PowerCubeArmWorld
    from hri_pipeline.skills.reach import Reach

    skill = Reach()
    spent = []
    with PowerCubeArmWorld() as world:
        for goal in (0.3, 1.0):
            params = {"q1": 0.0, "q2": 0.0, "qd1": 0.0, "qd2": 0.0, "q1_g": goal, "q2_g": goal, "qd1_g": 0.0, "qd2_g": 0.0}
            skill.reset_to(world, params)
            outcome = skill.execute(world, params, np.random.default_rng(1))
            assert outcome.success
            spent.append(outcome.energy_j)
    assert 0.0 < spent[0] < spent[1]


def test_a_b21_reach_spends_its_servos_work_and_a_farther_cup_costs_more():
    from hri_pipeline.sim.kitchen import KitchenWorld
    from hri_pipeline.skills.manipulation import Reach

    skill, spent = Reach(), []
    with KitchenWorld() as world:
        for stand_y in (-0.7, -1.0):  # the cup 0.5 m, then 0.8 m ahead of the base
            p = dict(x=0.0, y=stand_y, phi=0.5 * math.pi, obj_x=0.0, obj_y=0.0, obj_z=world.table_top_height_m)
            skill.reset_to(world, p)
            outcome = skill.execute(world, p, np.random.default_rng(0))
            assert outcome.success
            spent.append(outcome.energy_j)
    assert 0.0 < spent[0] < spent[1]
