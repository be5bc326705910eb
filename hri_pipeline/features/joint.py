"""Joint-space features for reaching: per joint the distance to go and the velocities
expressed along the direction of motion, so that the learner sees "moving towards the goal"
the same way for both directions.
"""

from __future__ import annotations

import numpy as np

from hri_pipeline.features.base import Columns, gather


class JointFeatures:
    """For each joint i: ``dq{i}`` = |q_g - q|, ``qd{i}`` and ``qd{i}_g`` signed along the motion;
    with ``squared_velocities`` also their squares, the terms in which the time of a
    velocity- and acceleration-limited profile is linear (a model tree then needs fewer leaves)."""

    def __init__(self, n_joints: int = 2, squared_velocities: bool = False) -> None:
        if n_joints < 1:
            raise ValueError(f"n_joints must be >= 1, got {n_joints}")
        self.n_joints = n_joints
        self.squared_velocities = squared_velocities
        joints = range(1, n_joints + 1)
        self.required_parameters = tuple(
            f"{kind}{i}{suffix}" for suffix in ("", "_g") for kind in ("q", "qd") for i in joints
        )
        per_joint = ("dq{i}", "qd{i}", "qd{i}_g") + (("qd{i}_sq", "qd{i}_g_sq") if squared_velocities else ())
        self.names = tuple(name.format(i=i) for i in joints for name in per_joint)

    def transform(self, columns: Columns) -> np.ndarray:
        out = []
        for i in range(1, self.n_joints + 1):
            q, qd, q_g, qd_g = gather(columns, (f"q{i}", f"qd{i}", f"q{i}_g", f"qd{i}_g"), "joint")
            direction = np.where(q_g - q < 0.0, -1.0, 1.0)
            out += [np.abs(q_g - q), qd * direction, qd_g * direction]
            if self.squared_velocities:
                out += [qd * qd, qd_g * qd_g]
        return np.column_stack(out)
