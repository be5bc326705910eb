"""Features of a planned path: what makes a drive around furniture take long.

``PathFeatures`` runs the navigating skill's own path planner (``planner``: the same object
configuration as the skill's, e.g. ``hri_pipeline.navigation.PathPlanner``; anything with
``plan(start, goal, tables) -> paths`` with ``vertices``, ``counts``, ``found``, ``approach_m``)
on the parameter columns and describes the path the skill will drive:

- ``path_length``: metres along the path; ``straight_m``: the start-goal distance (their
  difference is the detour);
- ``start_turn``: how far the base turns before it drives off (the first segment's bearing
  from the start heading); ``end_turn``: from the last segment into the goal heading;
- ``corner_turn``, ``max_corner_turn``, ``n_corners``: the turns at the path's inner vertices
  (sum, largest, count): each costs braking, a sharp one a turn in place;
- ``combined_turn``: the largest turn the follower meets at once: the turns of corners closer
  together than ``merge_within_m`` (the follower's lookahead) summed with their signs. Two
  0.9 rad corners 0.2 m apart stop the base for a turn in place that neither alone would;
- ``approach_m``: the straight final approach along the goal heading; ``v``: start speed;
- ``path_found``: 0 where no collision-free path exists (the skill fails at once as
  ``unreachable``; the other columns then describe the straight segment), for failure models.

All angles are unsigned (left and right turns cost the same).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from hri_pipeline.features.kernels import segment_geometry
from hri_pipeline.features.base import Columns, gather

PATH_FEATURES = (
    "path_length", "straight_m", "start_turn", "end_turn", "corner_turn", "max_corner_turn", "combined_turn",
    "n_corners", "approach_m", "v", "path_found",
)


class PathFeatures:
    """Features of the path ``planner`` plans from the start to the goal among the tables."""

    def __init__(
        self,
        planner: Any,
        start: Sequence[str] = ("x", "y", "phi", "v"),
        goal: Sequence[str] = ("x_g", "y_g", "phi_g"),
        tables: Sequence[Sequence[str]] = (("table_a_x", "table_a_y"), ("table_b_x", "table_b_y")),
        merge_within_m: float = 0.5,
    ) -> None:
        if len(start) != 4 or len(goal) != 3:
            raise ValueError("start names (x, y, phi, v) and goal (x, y, phi) parameters")
        if not tables or any(len(pair) != 2 for pair in tables):
            raise ValueError("tables must name (x, y) parameters per table")
        if not merge_within_m >= 0.0:
            raise ValueError(f"merge_within_m must be >= 0, got {merge_within_m}")
        self.planner = planner
        self.merge_within_m = float(merge_within_m)
        self.start, self.goal = tuple(start), tuple(goal)
        self.tables = tuple(tuple(pair) for pair in tables)
        self.required_parameters = self.start + self.goal + tuple(p for pair in self.tables for p in pair)
        self.names = PATH_FEATURES

    def transform(self, columns: Columns) -> np.ndarray:
        values = gather(columns, self.required_parameters, "path")
        x, y, phi, v, x_g, y_g, phi_g = values[:7]
        tables = np.stack(values[7:], axis=1).reshape(len(x), len(self.tables), 2)
        paths = self.planner.plan(np.column_stack((x, y)), np.column_stack((x_g, y_g, phi_g)), tables)
        counts = np.ascontiguousarray(paths.counts, dtype=np.int64)
        lengths, turns, start_turn, end_turn, combined_turn = segment_geometry(
            np.ascontiguousarray(paths.vertices, dtype=float), counts, np.ascontiguousarray(phi),
            np.ascontiguousarray(phi_g), self.merge_within_m,
        )
        return np.column_stack((
            lengths.sum(axis=1),
            np.hypot(x_g - x, y_g - y),
            start_turn,
            end_turn,
            turns.sum(axis=1),
            turns.max(axis=1, initial=0.0),
            combined_turn,
            (counts - 2).astype(float),
            paths.approach_m,
            v,
            paths.found.astype(float),
        ))
