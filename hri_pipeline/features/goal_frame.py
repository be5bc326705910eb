"""The start pose seen from the goal: where the robot comes from, relative to where it must
arrive (paper Fig. 6: the Fail/Success regions are drawn around the goal pose).

``x_rel`` points along the goal heading, ``y_rel`` to its left; ``phi_rel`` is the start
heading relative to the goal heading. With ``goal_offset_m`` the goal is moved back along its
heading (a ball position -> the robot's target pose behind the ball). ``mirror=True`` uses the
robot's left/right symmetry (y_rel and phi_rel flip sign together).

``target_distance=True`` adds ``dist_target``: the distance of the start from the given goal
point itself (before the offset; for ``approach_ball`` the ball). A start within reach of the
ball touches it whatever the approach, which the goal-frame coordinates only express as a
small disc around (``goal_offset_m``, 0) that a tree cuts poorly; the distance is one split.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from hri_pipeline.features.base import Columns, gather, wrap_angle


class GoalFrameFeatures:
    """x_rel, y_rel, phi_rel, v, v_g of the start pose in the goal frame (and optionally
    ``dist_target``)."""

    def __init__(
        self,
        start: Sequence[str] = ("x", "y", "phi", "v"),
        goal: Sequence[str] = ("x_g", "y_g", "phi_g", "v_g"),
        goal_offset_m: float = 0.0,
        mirror: bool = True,
        target_distance: bool = False,
    ) -> None:
        if len(start) != 4 or len(goal) != 4:
            raise ValueError("start and goal must each name (x, y, phi, v) parameters")
        self.start, self.goal = tuple(start), tuple(goal)
        self.goal_offset_m = float(goal_offset_m)
        self.mirror = mirror
        self.required_parameters = self.start + self.goal
        self.target_distance = target_distance
        self.names = ("x_rel", "y_rel", "phi_rel", "v", "v_g") + (("dist_target",) if target_distance else ())

    def transform(self, columns: Columns) -> np.ndarray:
        x, y, phi, v, x_g, y_g, phi_g, v_g = gather(columns, self.required_parameters, "goal_frame")
        c, s = np.cos(phi_g), np.sin(phi_g)
        gx, gy = x_g - self.goal_offset_m * c, y_g - self.goal_offset_m * s
        dx, dy = x - gx, y - gy
        x_rel, y_rel = c * dx + s * dy, -s * dx + c * dy
        phi_rel = wrap_angle(phi - phi_g)
        if self.mirror:
            sign = np.where(y_rel < 0.0, -1.0, 1.0)
            y_rel, phi_rel = y_rel * sign, phi_rel * sign
        columns_out = [x_rel, y_rel, phi_rel, v, v_g]
        if self.target_distance:
            columns_out.append(np.hypot(x - x_g, y - y_g))
        return np.column_stack(columns_out)
