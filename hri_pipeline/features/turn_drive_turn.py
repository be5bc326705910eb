"""Pose features plus the nominal time of a turn-drive-turn plan (dribble_ball with ``arcs: false``).

The dribbling robot brakes to a stop, pivots in place to face the goal, drives straight with a
trapezoidal speed profile and pivots into the goal heading. ``nominal_s`` is that plan's
duration in closed form:

- braking from the start speed ``v`` at ``accel_mps2`` (``v / accel_mps2``);
- each pivot at ``pivot_omega_radps``, ramped at ``pivot_alpha_radps2`` (a short pivot never
  reaches the top rate: ``2 sqrt(angle / alpha)``);
- the straight at ``top_speed_mps``, accelerating and braking at ``accel_mps2``.

Positions are BALL positions: the robot's centre is ``centre_to_ball_m`` behind the ball along
its heading, at the start and at the goal. The remaining columns are ``PoseFeatures``'. A model
tree's linear leaves then learn what the plan leaves out (tracking, the ball's drag), not how
time grows with the pivots, which its few rows per leaf rebuild only roughly from angles.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from hri_pipeline.features.base import Columns, gather, wrap_angle
from hri_pipeline.features.pose import PoseFeatures


class TurnDriveTurnFeatures(PoseFeatures):
    """``PoseFeatures`` (with ``turn_features``) and ``nominal_s``, the plan's duration."""

    def __init__(
        self,
        centre_to_ball_m: float,
        top_speed_mps: float,
        accel_mps2: float,
        pivot_omega_radps: float,
        pivot_alpha_radps2: float,
        start: Sequence[str] = ("x", "y", "phi", "v"),
        goal: Sequence[str] = ("x_g", "y_g", "phi_g", "v_g"),
        mirror: bool = True,
    ) -> None:
        super().__init__(start, goal, mirror, goal_offset_m=0.0, turn_features=True)
        rates = {"top_speed_mps": top_speed_mps, "accel_mps2": accel_mps2,
                 "pivot_omega_radps": pivot_omega_radps, "pivot_alpha_radps2": pivot_alpha_radps2}
        bad = {name: value for name, value in rates.items() if not value > 0.0}
        if bad or not centre_to_ball_m >= 0.0:
            raise ValueError(f"turn-drive-turn rates must be > 0 and centre_to_ball_m >= 0, got {bad or centre_to_ball_m}")
        self.centre_to_ball_m = float(centre_to_ball_m)
        self.top_speed_mps = float(top_speed_mps)
        self.accel_mps2 = float(accel_mps2)
        self.pivot_omega_radps = float(pivot_omega_radps)
        self.pivot_alpha_radps2 = float(pivot_alpha_radps2)
        self.names = self.names + ("nominal_s",)

    def transform(self, columns: Columns) -> np.ndarray:
        return np.column_stack([super().transform(columns), self.nominal_s(columns)])

    def nominal_s(self, columns: Columns) -> np.ndarray:
        """The turn-drive-turn plan's duration from each start to its goal (see the module)."""
        x, y, phi, v, x_g, y_g, phi_g, _ = gather(columns, self.required_parameters, "turn_drive_turn")
        v0 = np.maximum(v, 0.0)
        behind, stop_m = self.centre_to_ball_m, v0 * v0 / (2.0 * self.accel_mps2)
        # the robot's centre where it has braked to a stop, and where it ends behind the goal
        x0, y0 = x + (stop_m - behind) * np.cos(phi), y + (stop_m - behind) * np.sin(phi)
        x1, y1 = x_g - behind * np.cos(phi_g), y_g - behind * np.sin(phi_g)
        bearing = np.arctan2(y1 - y0, x1 - x0)
        first, last = wrap_angle(bearing - phi), wrap_angle(phi_g - bearing)
        return (v0 / self.accel_mps2 + self._pivot_s(first) + self._straight_s(np.hypot(x1 - x0, y1 - y0))
                + self._pivot_s(last))

    def _pivot_s(self, angle: np.ndarray) -> np.ndarray:
        w, a = self.pivot_omega_radps, self.pivot_alpha_radps2
        angle = np.abs(angle)
        return np.where(angle > w * w / a, angle / w + w / a, 2.0 * np.sqrt(angle / a))

    def _straight_s(self, distance_m: np.ndarray) -> np.ndarray:
        v, a = self.top_speed_mps, self.accel_mps2
        return np.where(distance_m >= v * v / a, distance_m / v + v / a, 2.0 * np.sqrt(distance_m / a))
