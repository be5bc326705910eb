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
  ``unreachable``; the other columns then describe the straight segment), for failure models;
- ``nominal_s``: the drive's nominal time, the path at ``top_speed_mps`` plus the turns the
  follower makes in place at ``turn_rate_radps``: the start turn where it exceeds
  ``turn_in_place_rad`` and the end turn (a path without a straight approach arrives facing
  away from the goal heading and turns there). A model tree's linear leaves extrapolate along
  it where its data are thin, e.g. a stand pose next to a wall that no approach fits.

All angles are unsigned (left and right turns cost the same).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from hri_pipeline.features.kernels import segment_geometry
from hri_pipeline.features.base import Columns, gather

PATH_FEATURES = (
    "path_length", "straight_m", "start_turn", "end_turn", "corner_turn", "max_corner_turn", "combined_turn",
    "n_corners", "approach_m", "v", "path_found", "nominal_s",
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
        top_speed_mps: float = 0.7,
        turn_rate_radps: float = 1.0,
        turn_in_place_rad: float = 0.8,
    ) -> None:
        if len(start) != 4 or len(goal) != 3:
            raise ValueError("start names (x, y, phi, v) and goal (x, y, phi) parameters")
        if not tables or any(len(pair) != 2 for pair in tables):
            raise ValueError("tables must name (x, y) parameters per table")
        if not merge_within_m >= 0.0:
            raise ValueError(f"merge_within_m must be >= 0, got {merge_within_m}")
        if not (top_speed_mps > 0.0 and turn_rate_radps > 0.0 and turn_in_place_rad >= 0.0):
            raise ValueError(
                f"top_speed_mps and turn_rate_radps must be > 0 and turn_in_place_rad >= 0, got "
                f"{top_speed_mps}, {turn_rate_radps}, {turn_in_place_rad}"
            )
        self.planner = planner
        self.merge_within_m = float(merge_within_m)
        self.top_speed_mps, self.turn_rate_radps = float(top_speed_mps), float(turn_rate_radps)
        self.turn_in_place_rad = float(turn_in_place_rad)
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
        path_length = lengths.sum(axis=1)
        in_place_rad = np.where(start_turn > self.turn_in_place_rad, start_turn, 0.0) + end_turn
        return np.column_stack((
            path_length,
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
            path_length / self.top_speed_mps + in_place_rad / self.turn_rate_radps,
        ))
