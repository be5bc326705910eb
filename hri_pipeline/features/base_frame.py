"""Manipulation features: the target seen from the robot's base (distance, bearing, and the
forward/lateral offsets), the quantities that decide how far and which way the arm moves."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from hri_pipeline.features.base import Columns, gather, wrap_angle


class TargetInBaseFrame:
    """distance, bearing, forward, lateral (and optionally height) of the target."""

    def __init__(
        self,
        base: Sequence[str] = ("x", "y", "phi"),
        target: Sequence[str] = ("obj_x", "obj_y", "obj_z"),
        include_height: bool = False,
    ) -> None:
        if len(base) != 3 or len(target) != 3:
            raise ValueError("base names (x, y, phi) and target names (x, y, z) parameters")
        self.base, self.target = tuple(base), tuple(target)
        self.include_height = include_height
        self.required_parameters = self.base + self.target
        self.names = ("distance", "bearing", "forward", "lateral") + (("height",) if include_height else ())

    def transform(self, columns: Columns) -> np.ndarray:
        x, y, phi, tx, ty, tz = gather(columns, self.required_parameters, "base_frame")
        dx, dy = tx - x, ty - y
        forward = np.cos(phi) * dx + np.sin(phi) * dy
        lateral = -np.sin(phi) * dx + np.cos(phi) * dy
        out = [np.hypot(dx, dy), wrap_angle(np.arctan2(dy, dx) - phi), forward, lateral]
        if self.include_height:
            out.append(tz)
        return np.column_stack(out)
