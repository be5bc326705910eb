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
        x, y, phi, v, x_g, y_g, phi_g, v_g = gathered[:8]
        c, s = np.cos(phi_g), np.sin(phi_g)
        gx, gy = x_g - self.goal_offset_m * c, y_g - self.goal_offset_m * s
        dx, dy = x - gx, y - gy
        x_rel, y_rel = c * dx + s * dy, -s * dx + c * dy
        phi_rel = wrap_angle(phi - phi_g)
        sign = np.where(y_rel < 0.0, -1.0, 1.0) if self.mirror else np.ones_like(y_rel)
        columns_out = [x_rel, y_rel * sign, phi_rel * sign, v, v_g]
        if self.target_distance:
            columns_out.append(np.hypot(x - x_g, y - y_g))
        if self.obstacle:
            ox, oy = gathered[8:]
            columns_out += _obstacle_columns((x, y), (gx, gy), (ox, oy), (c, s), sign)
            for d in self.via_m:
                via = (gx - d * c, gy - d * s)
                columns_out.append(np.minimum(_segment_distance((ox, oy), (x, y), via), _segment_distance((ox, oy), via, (gx, gy))))
            if self.start_frame:
                columns_out += _start_frame_columns((x, y, phi), (gx, gy), (ox, oy), sign)
        return np.column_stack(columns_out)


OBSTACLE_FEATURES = ("obs_x_rel", "obs_y_rel", "obs_dist_start", "obs_dist_goal", "obs_along", "obs_off")
START_FRAME_FEATURES = ("obs_fwd_start", "obs_side_start", "goal_bearing_start")


def _obstacle_columns(start, goal, obstacle, goal_axes, sign) -> list[np.ndarray]:
    """The obstacle in the goal frame and relative to the straight start-goal line."""
    (x, y), (gx, gy), (ox, oy), (c, s) = start, goal, obstacle, goal_axes
    dx, dy = ox - gx, oy - gy
    length = np.maximum(np.hypot(gx - x, gy - y), 1e-9)
    ux, uy = (gx - x) / length, (gy - y) / length
    along = ((ox - x) * ux + (oy - y) * uy) / length
    off = np.abs(-(ox - x) * uy + (oy - y) * ux)
    return [c * dx + s * dy, (-s * dx + c * dy) * sign, np.hypot(ox - x, oy - y), np.hypot(dx, dy), along, off]


def _start_frame_columns(start, goal, obstacle, sign) -> list[np.ndarray]:
    """The obstacle and the goal's bearing in the robot's frame at the start."""
    (x, y, phi), (gx, gy), (ox, oy) = start, goal, obstacle
    c, s = np.cos(phi), np.sin(phi)
    dx, dy = ox - x, oy - y
    bearing = wrap_angle(np.arctan2(gy - y, gx - x) - phi)
    return [c * dx + s * dy, (-s * dx + c * dy) * sign, bearing * sign]


def _segment_distance(point, a, b) -> np.ndarray:
    """Distance from ``point`` to the segment a-b (all (x, y) arrays)."""
    (px, py), (ax, ay), (bx, by) = point, a, b
    vx, vy = bx - ax, by - ay
    t = np.clip(((px - ax) * vx + (py - ay) * vy) / np.maximum(vx * vx + vy * vy, 1e-12), 0.0, 1.0)
    return np.hypot(px - ax - t * vx, py - ay - t * vy)
