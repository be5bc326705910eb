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

``obstacle=("ball_x", "ball_y")`` adds where an obstacle lies: ``obs_x_rel, obs_y_rel`` in
the goal frame (mirrored with the start), its distances from the start and from the goal, and
its place along the straight line from start to goal (``obs_along``: 0 at the start, 1 at the
goal) and off it (``obs_off``, unsigned). ``via_m`` adds, per distance d, ``obs_clear_<d>``:
the obstacle's distance from the polyline start -> the point d behind the goal -> goal, the way
a pose controller that lines up behind the goal drives. Whether the drive touches the obstacle
is mostly "near that path", which these columns make a few splits.

``start_frame=True`` (with an obstacle) adds the obstacle as the robot sees it at the start:
``obs_fwd_start`` ahead and ``obs_side_start`` to the side (mirrored with the start), and
``goal_bearing_start``, the goal's bearing from the start heading. A start right next to the
obstacle is touching it or not by how the robot first moves: forwards at its start speed and
turning towards the goal, which the goal-frame columns express only in combination.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from hri_pipeline.features.base import Columns, gather
from hri_pipeline.features.kernels import goal_frame_rows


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
        obstacle: Sequence[str] | None = None,
        via_m: Sequence[float] = (),
        start_frame: bool = False,
    ) -> None:
        if len(start) != 4 or len(goal) != 4:
            raise ValueError("start and goal must each name (x, y, phi, v) parameters")
        self.start, self.goal = tuple(start), tuple(goal)
        self.goal_offset_m = float(goal_offset_m)
        self.mirror = mirror
        if obstacle is not None and len(obstacle) != 2:
            raise ValueError("obstacle must name its (x, y) parameters")
        self.obstacle = tuple(obstacle) if obstacle is not None else ()
        self.via_m = tuple(float(d) for d in via_m)
        if self.via_m and not self.obstacle:
            raise ValueError("via_m needs an obstacle")
        if start_frame and not self.obstacle:
            raise ValueError("start_frame needs an obstacle")
        self.start_frame = start_frame
        self.required_parameters = self.start + self.goal + self.obstacle
        self.target_distance = target_distance
        self.names = (
            ("x_rel", "y_rel", "phi_rel", "v", "v_g")
            + (("dist_target",) if target_distance else ())
            + (OBSTACLE_FEATURES if self.obstacle else ())
            + tuple(f"obs_clear_{d:g}" for d in self.via_m)
            + (START_FRAME_FEATURES if start_frame else ())
        )

    def transform(self, columns: Columns) -> np.ndarray:
        gathered = gather(columns, self.required_parameters, "goal_frame")
        start, goal = np.column_stack(gathered[:4]), np.column_stack(gathered[4:8])
        obstacle = np.column_stack(gathered[8:]) if self.obstacle else np.empty((len(start), 0))
        phi_g, phi = goal[:, 2], start[:, 2]
        no_angles = np.empty(0)
        return goal_frame_rows(
            start, goal, np.cos(phi_g), np.sin(phi_g), np.cos(phi) if self.start_frame else no_angles,
            np.sin(phi) if self.start_frame else no_angles, obstacle, self.goal_offset_m, self.mirror,
            self.target_distance, np.array(self.via_m, dtype=float), self.start_frame, len(self.names),
        )


OBSTACLE_FEATURES = ("obs_x_rel", "obs_y_rel", "obs_dist_start", "obs_dist_goal", "obs_along", "obs_off")
START_FRAME_FEATURES = ("obs_fwd_start", "obs_side_start", "goal_bearing_start")
