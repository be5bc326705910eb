"""The paper's goToPose feature space: dist, angle_to, angle_at, v, v_g.

``angle_to`` is the angle between the robot's heading and the direction to the goal;
``angle_at`` the angle between that direction and the goal heading. A differential-drive
robot is mirror symmetric, so with ``mirror=True`` both angles are flipped when ``angle_to``
is negative: the learner sees each situation once instead of twice.

For skills whose goal is a ball position rather than a robot pose (``approach_ball``),
``goal_offset_m`` moves the goal back along the goal heading to the robot's target pose.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from hri_pipeline.features.base import Columns, gather, wrap_angle

POSE_FEATURES = ("dist", "angle_to", "angle_at", "v", "v_g")


class PoseFeatures:
    """dist, angle_to, angle_at, v, v_g computed from start and goal poses."""

    def __init__(
        self,
        start: Sequence[str] = ("x", "y", "phi", "v"),
        goal: Sequence[str] = ("x_g", "y_g", "phi_g", "v_g"),
        mirror: bool = True,
        goal_offset_m: float = 0.0,
    ) -> None:
        if len(start) != 4 or len(goal) != 4:
            raise ValueError("start and goal must each name (x, y, phi, v) parameters")
        self.start = tuple(start)
        self.goal = tuple(goal)
        self.mirror = mirror
        self.goal_offset_m = float(goal_offset_m)
        self.required_parameters = self.start + self.goal
        self.names = POSE_FEATURES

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
        return np.column_stack([np.hypot(dx, dy), angle_to, angle_at, v, v_g])
