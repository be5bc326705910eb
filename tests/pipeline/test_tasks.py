import numpy as np
import pytest

from hri_pipeline.pipeline.tasks import letter_plan, pen_to_joint_space, waypoint_velocity_range


def test_velocity_range_follows_the_direction_of_travel():
    assert waypoint_velocity_range(0.0, 1.0, 2.0, 0.9) == (0.0, 0.9)
    assert waypoint_velocity_range(2.0, 1.0, 0.0, 0.9) == (-0.9, 0.0)
    assert waypoint_velocity_range(0.0, 1.0, 0.5, 0.9) is None  # reverses: must stop
    assert waypoint_velocity_range(1.0, 1.0, 2.0, 0.9) is None  # was at rest in this joint


def test_letter_plan_chains_reaches_through_shared_waypoint_velocities():
    plan = letter_plan("L", [[0.0, 1.0], [0.0, 0.5], [0.0, 0.0], [1.0, 0.0]], [0.9, 1.2])
    assert [s.skill for s in plan.steps] == ["reach"] * 3
    assert plan.free_names == ("L.wp1.qd2",)
    assert plan.free_parameters[0].low == -1.2 and plan.free_parameters[0].high == 0.0
    first, second, _ = plan.parameters_for([-0.7])
    assert first["qd2_g"] == second["qd2"] == -0.7
    assert first["qd1"] == 0.0 and plan.parameters_for([-0.7])[-1]["qd1_g"] == 0.0


def test_pen_inverse_kinematics_round_trip():
    l1, l2 = 0.35, 0.30
    q = pen_to_joint_space([[0.5, 0.5]], [l1, l2], [0.3, -0.1], 0.2)[0]
    x = l1 * np.cos(q[0]) + l2 * np.cos(q[0] + q[1])
    y = l1 * np.sin(q[0]) + l2 * np.sin(q[0] + q[1])
    assert (x, y) == pytest.approx((0.4, 0.0), abs=1e-9)
    with pytest.raises(ValueError, match="out of the arm's reach"):
        pen_to_joint_space([[1.0, 1.0]], [l1, l2], [0.6, 0.6], 0.2)
