"""The paper's goToPose feature space: dist, angle_to, angle_at, v, v_g.

``angle_to`` is the angle between the robot's heading and the direction to the goal;
``angle_at`` the angle between that direction and the goal heading. A differential-drive
robot is mirror symmetric, so with ``mirror=True`` both angles are flipped when ``angle_to``
is negative: the learner sees each situation once instead of twice.

For skills whose goal is a ball position rather than a robot pose (``approach_ball``),
``goal_offset_m`` moves the goal back along the goal heading to the robot's target pose.

``turn_features=True`` adds ``abs_angle_at`` (how far the arrival direction is off the
straight line, either side) and ``heading_change`` (|phi_g - phi|, the total turn): a model
tree then splits on "how much turning" directly instead of rebuilding it from signed angles.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from hri_pipeline.features.base import Columns, gather, wrap_angle

POSE_FEATURES = ("dist", "angle_to", "angle_at", "v", "v_g")
TURN_FEATURES = ("abs_angle_at", "heading_change")


class PoseFeatures:
    """dist, angle_to, angle_at, v, v_g computed from start and goal poses."""

    def __init__(
        self,
        start: Sequence[str] = ("x", "y", "phi", "v"),
        goal: Sequence[str] = ("x_g", "y_g", "phi_g", "v_g"),
        mirror: bool = True,
        goal_offset_m: float = 0.0,
        turn_features: bool = False,
    ) -> None:
        if len(start) != 4 or len(goal) != 4:
            raise ValueError("start and goal must each name (x, y, phi, v) parameters")
        self.start = tuple(start)
        self.goal = tuple(goal)
        self.mirror = mirror
        self.goal_offset_m = float(goal_offset_m)
        self.turn_features = turn_features
        self.required_parameters = self.start + self.goal
        self.names = POSE_FEATURES + (TURN_FEATURES if turn_features else ())

    def transform(self, columns: Columns) -> np.ndarray:
        x, y, phi, v, x_g, y_g, phi_g, v_g = gather(columns, self.required_parameters, "pose")
        x_g = x_g - self.goal_offset_m * np.cos(phi_g)
        y_g = y_g - self.goal_offset_m * np.sin(phi_g)
        dx, dy = x_g - x, y_g - y
        bearing = np.arctan2(dy, dx)
        angle_to = wrap_angle(bearing - phi)
        angle_at = wrap_angle(phi_g - bearing)
        if self.mirror:
            sign = np.where(angle_to < 0.0, -1.0, 1.0)
            angle_to, angle_at = angle_to * sign, angle_at * sign
        columns = [np.hypot(dx, dy), angle_to, angle_at, v, v_g]
        if self.turn_features:
            columns += [np.abs(angle_at), np.abs(wrap_angle(phi_g - phi))]
        return np.column_stack(columns)
