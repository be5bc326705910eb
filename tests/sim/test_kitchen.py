"""Kitchen world: layout from a belief, table heights, history independence, B21 goto_pose."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_pipeline.sim.kitchen import KitchenWorld
from hri_pipeline.skills.goto_pose import GotoPose

B21_GOTO = dict(v_max_mps=0.7, a_max_mps2=0.5, omega_max_radps=1.0)


@pytest.fixture(scope="module")
def world():
    with KitchenWorld() as w:
        yield w


def belief(world, **overrides):
    top = world.table_top_height_m
    b = {
        "robot.x": 0.0, "robot.y": -1.0, "robot.phi": 0.3, "robot.v": 0.0,
        "table_a.x": -1.5, "table_a.y": 1.5, "table_a.z": top,
        "table_b.x": 1.8, "table_b.y": 1.2, "table_b.z": top,
        "cup1.x": -1.6, "cup1.y": 1.4, "cup1.z": top,
        "cup2.x": -1.3, "cup2.y": 1.35, "cup2.z": top,
    }
    b.update(overrides)
    return b


def test_table_top_is_the_urdf_box_top(world):
    assert world.table_top_height_m == pytest.approx(0.625)


def test_apply_belief_places_everything(world):
    world.apply_belief(belief(world))
    s = world.robot_state()
    assert (s.x, s.y, s.phi) == pytest.approx((0.0, -1.0, 0.3), abs=1e-6)
    assert world.table_position("table_b") == pytest.approx((1.8, 1.2))
    for _ in range(60):  # cups stand (a landing cylinder rocks a little, then settles)
        world.step_physics()
    assert world.cup_bottom("cup1") == pytest.approx((-1.6, 1.4, world.table_top_height_m), abs=2e-3)
    assert world.cup_tilt_rad("cup2") < 0.01


def test_belief_with_wrong_table_height_is_rejected(world):
    with pytest.raises(ValueError, match="table top"):
        world.apply_belief(belief(world, **{"table_a.z": 0.8}))


def test_episodes_are_history_independent(world):
    skill = GotoPose(**B21_GOTO)
    goal = {"x_g": 1.8, "y_g": 0.4, "phi_g": 0.5 * math.pi, "v_g": 0.0}

    def run():
        world.apply_belief(belief(world))
        params = {**skill.start_state(world), **goal}
        return skill.execute(world, params, np.random.default_rng(7))

    first = run()
    world.apply_belief(belief(world, **{"robot.x": 2.0}))  # something else in between
    skill.execute(world, {**skill.start_state(world), "x_g": -2, "y_g": -2, "phi_g": 0, "v_g": 0},
                  np.random.default_rng(3))
    second = run()
    assert first.duration_s == second.duration_s
    assert first.final_state == second.final_state


def test_goto_pose_reaches_a_stand_pose_in_front_of_a_table(world):
    skill = GotoPose(**B21_GOTO)
    world.apply_belief(belief(world))
    params = {**skill.start_state(world), "x_g": 1.8, "y_g": 0.4, "phi_g": 0.5 * math.pi, "v_g": 0.0}
    outcome = skill.execute(world, params, np.random.default_rng(0))
    assert outcome.success, outcome
    s = outcome.final_state
    assert math.hypot(s["x"] - 1.8, s["y"] - 0.4) < 0.15
    assert abs(s["phi"] - 0.5 * math.pi) < 0.2
    assert not world.robot_touches_table()


def test_goto_pose_without_tables_parks_them(world):
    skill = GotoPose(**B21_GOTO)
    params = dict(x=0, y=0, phi=0, v=0, x_g=2, y_g=1, phi_g=1, v_g=0)
    skill.reset_to(world, params)
    assert min(abs(world.table_position(t)[0]) for t in world.table_names) > 50
    assert skill.execute(world, params, np.random.default_rng(1)).success


def test_drive_runs_the_whole_control_period_and_returns_a_bool(world):
    world.apply_belief(belief(world))
    rng = np.random.default_rng(0)
    for watch in (False, True):
        t0 = world.time_s
        touched = world.drive(0.3, 0.0, rng, watch_ball=watch)
        assert touched is False  # far from the tables; never None
        assert world.time_s - t0 == pytest.approx(world.dt_control_s)  # all substeps ran


def test_drive_reports_driving_into_a_table(world):
    # straight at table_a (its top overhangs the base; the arm column hits its edge)
    world.apply_belief(belief(world, **{"robot.x": -1.5, "robot.y": -0.5, "robot.phi": 0.5 * math.pi}))
    rng = np.random.default_rng(0)
    hits = [world.drive(0.5, 0.0, rng, watch_ball=True) for _ in range(120)]
    assert any(hits)
    assert world.robot_touches_table()


def test_stretched_out_arm_accelerates_slower():
    with KitchenWorld(arm_rated_tool_m=(0.8, 0.0, 0.7)) as w:
        rest, nominal = w.rest_q_rad, w.arm_qddot_max_radps2
        near = w.solve_ik((0.6, 0.0, 0.7), 0.0, rest).q_rad
        far = w.solve_ik((1.05, 0.0, 0.7), 0.0, rest).q_rad
        np.testing.assert_allclose(w.arm_acceleration_limits(rest, near)[:2], nominal[:2])
        limits = w.arm_acceleration_limits(rest, far)
        assert np.all(limits <= nominal)
        assert limits[0] < 0.7 * nominal[0] and limits[1] < 0.7 * nominal[1]  # base and shoulder
        np.testing.assert_allclose(limits[3:], nominal[3:], rtol=0.02)  # the wrist hardly feels it
        np.testing.assert_allclose(limits, w.arm_acceleration_limits(far, rest))


def test_fixed_arm_limits_without_a_rated_reach(world):
    far = world.solve_ik((1.05, 0.0, 0.7), 0.0, world.rest_q_rad).q_rad
    np.testing.assert_array_equal(world.arm_acceleration_limits(world.rest_q_rad, far), world.arm_qddot_max_radps2)


def test_rated_reach_out_of_reach_is_rejected():
    with pytest.raises(ValueError, match="arm_rated_tool_m"):
        KitchenWorld(arm_rated_tool_m=(3.0, 0.0, 0.7))
