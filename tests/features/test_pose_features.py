import numpy as np
import pytest

from hri_pipeline.features import GoalFrameFeatures, JointFeatures, PoseFeatures, RawFeatures, wrap_angle


def columns(**values):
    return {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in values.items()}


BASE = dict(x=0.0, y=0.0, phi=0.0, v=0.2, x_g=2.0, y_g=0.0, phi_g=0.0, v_g=0.1)


def test_straight_ahead_goal_has_zero_angles():
    out = PoseFeatures().transform(columns(**BASE))
    np.testing.assert_allclose(out, [[2.0, 0.0, 0.0, 0.2, 0.1]], atol=1e-12)


def test_angles_to_and_at_are_relative_to_the_bearing():
    c = columns(**{**BASE, "x_g": 0.0, "y_g": 3.0, "phi": 0.0, "phi_g": np.pi})
    dist, angle_to, angle_at, _, _ = PoseFeatures(mirror=False).transform(c)[0]
    assert dist == pytest.approx(3.0)
    assert angle_to == pytest.approx(np.pi / 2)  # goal is to the left
    assert angle_at == pytest.approx(np.pi / 2)  # arrive heading -x after driving +y


def test_mirror_maps_left_and_right_situations_to_the_same_features():
    left = columns(**{**BASE, "y_g": 1.0, "phi_g": 0.4})
    right = columns(**{**BASE, "y_g": -1.0, "phi_g": -0.4})
    features = PoseFeatures(mirror=True)
    np.testing.assert_allclose(features.transform(left), features.transform(right), atol=1e-12)
    assert features.transform(left)[0, 1] >= 0


def test_goal_offset_moves_target_back_along_goal_heading():
    c = columns(**{**BASE, "x_g": 3.0, "phi_g": 0.0})
    assert PoseFeatures(goal_offset_m=0.5).transform(c)[0, 0] == pytest.approx(2.5)


def test_vectorised_over_rows():
    rng = np.random.default_rng(0)
    c = {k: rng.uniform(-3, 3, 1000) for k in BASE}
    out = PoseFeatures().transform(c)
    assert out.shape == (1000, 5)
    assert np.all(np.abs(out[:, 1:3]) <= np.pi)


def test_missing_parameter_is_named():
    c = columns(**{k: v for k, v in BASE.items() if k != "phi_g"})
    with pytest.raises(KeyError, match="phi_g"):
        PoseFeatures().transform(c)


def test_wrap_angle_range():
    a = wrap_angle(np.array([3 * np.pi, -3 * np.pi, 0.1, 2 * np.pi + 0.1]))
    np.testing.assert_allclose(a, [-np.pi, -np.pi, 0.1, 0.1], atol=1e-12)


def test_joint_features_sign_velocities_along_motion():
    c = columns(q1=0.0, q2=1.0, qd1=0.3, qd2=0.3, q1_g=1.0, q2_g=0.0, qd1_g=0.2, qd2_g=-0.2)
    f = JointFeatures(2)
    out = dict(zip(f.names, f.transform(c)[0]))
    assert out == pytest.approx({"dq1": 1.0, "qd1": 0.3, "qd1_g": 0.2, "dq2": 1.0, "qd2": -0.3, "qd2_g": 0.2})


def test_raw_features_pass_parameters_through():
    out = RawFeatures(["x", "v"]).transform(columns(**BASE))
    np.testing.assert_allclose(out, [[0.0, 0.2]])


def test_joint_features_with_squared_velocities():
    c = columns(q1=0.0, q2=1.0, qd1=0.3, qd2=-0.5, q1_g=1.0, q2_g=0.0, qd1_g=0.2, qd2_g=-0.2)
    f = JointFeatures(2, squared_velocities=True)
    out = dict(zip(f.names, f.transform(c)[0]))
    assert len(f.names) == 10
    assert out["qd1_sq"] == pytest.approx(0.09) and out["qd2_g_sq"] == pytest.approx(0.04)
    assert out["qd2"] == pytest.approx(0.5)  # moving towards the goal


def test_goal_frame_features_place_the_start_around_the_goal():
    from hri_pipeline.features import GoalFrameFeatures

    behind = columns(x=-2.0, y=0.0, phi=0.0, v=0.0, x_g=0.0, y_g=0.0, phi_g=0.0, v_g=0.1)
    out = GoalFrameFeatures(mirror=False).transform(behind)[0]
    np.testing.assert_allclose(out, [-2.0, 0.0, 0.0, 0.0, 0.1], atol=1e-12)
    # goal heading +y: a start at +x is to the goal's right (negative y_rel)
    side = columns(x=1.0, y=0.0, phi=np.pi / 2, v=0.0, x_g=0.0, y_g=0.0, phi_g=np.pi / 2, v_g=0.0)
    x_rel, y_rel, phi_rel, _, _ = GoalFrameFeatures(mirror=False).transform(side)[0]
    assert (x_rel, y_rel, phi_rel) == pytest.approx((0.0, -1.0, 0.0), abs=1e-12)
    assert GoalFrameFeatures(mirror=True).transform(side)[0, 1] == pytest.approx(1.0)
    offset = GoalFrameFeatures(goal_offset_m=0.5, mirror=False).transform(behind)[0]
    assert offset[0] == pytest.approx(-1.5)


def test_turn_features():
    c = columns(**{**BASE, "phi": 0.5, "phi_g": -2.0, "y_g": 1.0})
    f = PoseFeatures(turn_features=True)
    out = dict(zip(f.names, f.transform(c)[0]))
    assert out["abs_angle_at"] == pytest.approx(abs(out["angle_at"]))
    assert out["heading_change"] == pytest.approx(2.5)


def test_target_in_base_frame():
    from hri_pipeline.features import TargetInBaseFrame

    c = columns(x=1.0, y=1.0, phi=np.pi / 2, obj_x=1.0, obj_y=2.0, obj_z=0.6)
    distance, bearing, forward, lateral = TargetInBaseFrame().transform(c)[0]
    assert (distance, bearing, forward, lateral) == pytest.approx((1.0, 0.0, 1.0, 0.0), abs=1e-12)
    c = columns(x=0.0, y=0.0, phi=0.0, obj_x=0.0, obj_y=-0.5, obj_z=0.6)
    assert TargetInBaseFrame().transform(c)[0, 3] == pytest.approx(-0.5)  # to the right


def test_goal_frame_target_distance_is_from_the_unshifted_goal():
    from hri_pipeline.features import GoalFrameFeatures

    f = GoalFrameFeatures(goal_offset_m=0.4, target_distance=True, mirror=True)
    assert f.names[-1] == "dist_target"
    c = columns(x=3.0, y=-4.0, phi=0.0, v=0.0, x_g=0.0, y_g=0.0, phi_g=1.0, v_g=0.0)
    assert f.transform(c)[0, -1] == pytest.approx(5.0)  # the ball, not the robot goal behind it
    assert GoalFrameFeatures().names == ("x_rel", "y_rel", "phi_rel", "v", "v_g")


def test_goal_frame_obstacle_relative_to_the_line_from_start_to_goal():
    f = GoalFrameFeatures(obstacle=("ball_x", "ball_y"))
    cols = {"x": np.array([0.0, 0.0]), "y": np.array([0.0, 0.0]), "phi": np.zeros(2), "v": np.zeros(2),
            "x_g": np.array([2.0, 2.0]), "y_g": np.zeros(2), "phi_g": np.zeros(2), "v_g": np.zeros(2),
            "ball_x": np.array([1.0, 3.0]), "ball_y": np.array([-0.5, 0.0])}
    row = dict(zip(f.names, f.transform(cols).T))
    assert row["obs_along"] == pytest.approx([0.5, 1.5])     # halfway along / beyond the goal
    assert row["obs_off"] == pytest.approx([0.5, 0.0])
    assert row["obs_dist_start"] == pytest.approx([np.hypot(1, 0.5), 3.0])
    assert row["obs_dist_goal"] == pytest.approx([np.hypot(1, 0.5), 1.0])
    assert row["obs_x_rel"] == pytest.approx([-1.0, 1.0])
    with pytest.raises(KeyError, match="ball_x"):
        f.transform({k: v for k, v in cols.items() if k != "ball_x"})


def test_goal_frame_obstacle_clearance_from_the_path_via_a_point_behind_the_goal():
    f = GoalFrameFeatures(obstacle=("ball_x", "ball_y"), via_m=(1.0,))
    # start (0, 2) beside the goal (0, 0) heading +x: the path runs via (-1, 0)
    cols = dict(x=0.0, y=2.0, phi=0.0, v=0.0, x_g=0.0, y_g=0.0, phi_g=0.0, v_g=0.0)
    cols = {k: np.array([v, v]) for k, v in cols.items()}
    cols |= {"ball_x": np.array([-1.5, 1.0]), "ball_y": np.array([0.0, 0.0])}
    clear = f.transform(cols)[:, f.names.index("obs_clear_1")]
    assert clear == pytest.approx([0.5, 1.0])  # from the via point; from the goal
    with pytest.raises(ValueError, match="obstacle"):
        GoalFrameFeatures(via_m=(1.0,))


def test_goal_frame_start_frame_sees_the_obstacle_from_the_robot():
    f = GoalFrameFeatures(obstacle=("ball_x", "ball_y"), start_frame=True, mirror=False)
    # robot at the origin facing +y; ball 1 m ahead and 0.5 m to its right; goal 2 m along +x
    c = columns(x=0.0, y=0.0, phi=np.pi / 2, v=0.3, x_g=2.0, y_g=0.0, phi_g=0.0, v_g=0.0, ball_x=0.5, ball_y=1.0)
    row = dict(zip(f.names, f.transform(c)[0]))
    assert row["obs_fwd_start"] == pytest.approx(1.0)
    assert row["obs_side_start"] == pytest.approx(-0.5)
    assert row["goal_bearing_start"] == pytest.approx(-np.pi / 2)  # the goal lies to the right
    with pytest.raises(ValueError, match="start_frame needs an obstacle"):
        GoalFrameFeatures(start_frame=True)
