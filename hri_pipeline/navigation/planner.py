"""Shortest paths for a round base among known axis-aligned tables in a rectangular room.

A visibility graph, vectorised over a batch of (start, goal, layout) rows: its nodes are the
start, an *approach point* a little behind the goal (the base arrives straight along the goal
heading, so it faces the table head-on), and the corners of every table grown by
``corner_margin_m``; an edge is a segment that keeps ``clearance_m`` from every table top.
Shortest paths come from Floyd-Warshall over the corners of each distinct layout (the
optimiser's candidates share one), joined to each row's start and approach point.

A start or goal closer to a table than ``clearance_m`` (a stand pose at a table) keeps its own
distance instead: the segments from it must not come closer to any table than it is. A start
closer than ``body_radius_m`` (which the base cannot be at) is planned from that distance. Only the
arm column reaches above a table's underside, so a base centre ``body_radius_m`` from the edge
of the top is clear of it. Corners, approach points and goals must lie in the room, at least
``wall_clearance_m`` from its walls (the base's radius and a little more).

The corner graphs are numpy batches, one per distinct layout (kept for the next call); each
row's start and goal are joined to its graph by the compiled loops of ``kernels``. Only numpy
and numba: the skill that drives the path and the feature space that describes it to the
duration model use the same planner (``hri_pipeline.navigation`` imports nothing else).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from hri_pipeline.navigation import kernels
from hri_pipeline.navigation.geometry import inside_box, point_box_distance, segment_hits_box

_CORNER_SIGNS = np.array([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)])


class LayoutError(ValueError):
    """A table layout the planner cannot work in (overlapping tables, a table outside the room)."""


@dataclass(frozen=True)
class Paths:
    """A batch of planned paths. ``vertices[i, :counts[i]]`` runs from the start to the goal
    (the tail repeats the goal); ``found[i]`` is False where no collision-free path exists (its
    vertices are then the straight start-goal segment); ``approach_m[i]`` is the length of the
    straight final approach along the goal heading (0: none fitted)."""

    vertices: np.ndarray
    counts: np.ndarray
    found: np.ndarray
    approach_m: np.ndarray

    def path(self, row: int = 0) -> np.ndarray:
        """The ``(m, 2)`` vertices of one row's path."""
        return self.vertices[row, : self.counts[row]]

    def lengths(self) -> np.ndarray:
        """Path lengths (m)."""
        return np.linalg.norm(np.diff(self.vertices, axis=1), axis=-1).sum(axis=1)


@dataclass(frozen=True)
class PathPlanner:
    """Visibility-graph planner around tables of ``table_size_m`` (x, y extent) centred at the
    given positions; see the module docstring."""

    table_size_m: tuple[float, float] = (1.5, 1.0)
    clearance_m: float = 0.3
    corner_margin_m: float = 0.45
    approach_m: tuple[float, ...] = (0.6, 0.3, 0.0)
    body_radius_m: float = 0.09
    room_length_m: float = 8.0
    room_width_m: float = 6.0
    wall_clearance_m: float = 0.3
    min_table_gap_m: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "table_size_m", tuple(float(v) for v in self.table_size_m))
        object.__setattr__(self, "approach_m", tuple(sorted((float(v) for v in self.approach_m), reverse=True)))
        if len(self.table_size_m) != 2 or min(self.table_size_m) <= 0:
            raise ValueError(f"table_size_m must be two positive extents, got {self.table_size_m}")
        if not 0.0 < self.body_radius_m < self.clearance_m < self.corner_margin_m:
            raise ValueError(
                "need 0 < body_radius_m < clearance_m < corner_margin_m, got "
                f"{self.body_radius_m}, {self.clearance_m}, {self.corner_margin_m}"
            )
        if not self.approach_m or any(d < 0 for d in self.approach_m):
            raise ValueError(f"approach_m must list distances >= 0, got {self.approach_m}")
        if min(self.room_length_m, self.room_width_m) <= 2 * self.wall_clearance_m or self.wall_clearance_m < 0:
            raise ValueError("the room must be larger than twice wall_clearance_m")

    # -- layouts ---------------------------------------------------------------------------
    def layout_problems(self, tables: np.ndarray, names: Sequence[str] | None = None) -> list[str]:
        """What is wrong with one layout ``(k, 2)`` of table centres (empty: nothing)."""
        tables = np.asarray(tables, dtype=float).reshape(-1, 2)
        names = list(names) if names is not None else [f"table {i}" for i in range(len(tables))]
        half = np.asarray(self.table_size_m) / 2.0
        room = np.array((self.room_length_m, self.room_width_m)) / 2.0
        problems = []
        for name, centre in zip(names, tables):
            if not np.all(np.isfinite(centre)):
                problems.append(f"{name} has no finite position ({centre[0]}, {centre[1]})")
            elif np.any(np.abs(centre) + half > room + 1e-9):
                problems.append(
                    f"{name} at ({centre[0]:.2f}, {centre[1]:.2f}) does not fit in the "
                    f"{self.room_length_m:g} x {self.room_width_m:g} m room (a table is "
                    f"{self.table_size_m[0]:g} x {self.table_size_m[1]:g} m)"
                )
        for i in range(len(tables)):
            for j in range(i + 1, len(tables)):
                gap = float(_box_gap(tables[i], tables[j], half))
                if gap < self.min_table_gap_m:
                    how = "overlap" if gap == 0.0 else f"are {gap:.2f} m apart"
                    problems.append(
                        f"{names[i]} at ({tables[i][0]:.2f}, {tables[i][1]:.2f}) and {names[j]} at "
                        f"({tables[j][0]:.2f}, {tables[j][1]:.2f}) {how}; navigation needs at least "
                        f"{self.min_table_gap_m:g} m between tables"
                    )
        return problems

    def check_layout(self, tables: np.ndarray, names: Sequence[str] | None = None) -> None:
        """Raise ``LayoutError`` naming every problem of one layout."""
        problems = self.layout_problems(tables, names)
        if problems:
            raise LayoutError("bad table layout: " + "; ".join(problems))

    def layouts_ok(self, tables: np.ndarray) -> np.ndarray:
        """Vectorised ``layout_problems`` is empty, for ``(n, k, 2)`` layouts."""
        half = np.asarray(self.table_size_m) / 2.0
        room = np.array((self.room_length_m, self.room_width_m)) / 2.0
        ok = np.all(np.isfinite(tables), axis=(1, 2)) & np.all(np.abs(tables) + half <= room + 1e-9, axis=(1, 2))
        k = tables.shape[1]
        for i in range(k):
            for j in range(i + 1, k):
                ok &= _box_gap(tables[:, i], tables[:, j], half) >= self.min_table_gap_m
        return ok

    def in_room(self, points: np.ndarray) -> np.ndarray:
        """Whether points lie at least ``wall_clearance_m`` inside the walls."""
        limit = np.array((self.room_length_m, self.room_width_m)) / 2.0 - self.wall_clearance_m
        return np.all(np.abs(points) <= limit + 1e-9, axis=-1)

    def touches_table(self, points: np.ndarray, tables: np.ndarray) -> np.ndarray:
        """Whether a base centre at ``points`` ``(n, ..., 2)`` would touch a table of ``(n, k, 2)``."""
        low, high = self._boxes(tables)
        shape = (len(tables),) + (1,) * (points.ndim - 2)
        d = point_box_distance(points[..., None, :], low.reshape(shape + low.shape[1:]), high.reshape(shape + high.shape[1:]))
        return np.any(d < self.body_radius_m, axis=-1)

    # -- planning --------------------------------------------------------------------------
    def plan(self, start: np.ndarray, goal: np.ndarray, tables: np.ndarray) -> Paths:
        """Paths for ``start`` ``(n, 2)`` (x, y), ``goal`` ``(n, 3)`` (x, y, heading) and
        table centres ``(n, k, 2)``: each distinct layout's corner graph here, each row's start
        and goal joined to it by ``kernels.plan_rows``."""
        start = np.ascontiguousarray(np.asarray(start, dtype=float).reshape(-1, 2))
        n = len(start)
        goal = np.asarray(goal, dtype=float).reshape(n, 3)
        tables = np.asarray(tables, dtype=float).reshape(n, -1, 2)
        layouts, which = self._distinct_layouts(tables)
        corners, corner_ok, distance, walks = self._corner_graphs(layouts)
        low, high = self._boxes(layouts)
        limit = np.array((self.room_length_m, self.room_width_m)) / 2.0 - self.wall_clearance_m
        vertices, counts, found, approach = kernels.plan_rows(
            start, np.ascontiguousarray(goal[:, :2]), np.cos(goal[:, 2]), np.sin(goal[:, 2]), which,
            low, high, self.layouts_ok(layouts), corners, corner_ok,
            distance, walks, np.array(self.approach_m), self.clearance_m, self.body_radius_m,
            float(limit[0]), float(limit[1]),
        )
        return Paths(vertices, counts, found, approach)

    # -- parts -----------------------------------------------------------------------------
    def _boxes(self, tables: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        half = np.asarray(self.table_size_m) / 2.0
        return tables - half, tables + half

    def _blocked(self, a: np.ndarray, b: np.ndarray, clearance: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
        """Whether segments a-b pass through any table grown by ``clearance`` (last axis: tables)."""
        grow = clearance[..., None]
        return np.any(segment_hits_box(a[..., None, :], b[..., None, :], low - grow, high + grow), axis=-1)

    @staticmethod
    def _distinct_layouts(tables: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The distinct layouts ``(u, k, 2)`` of the rows and each row's index among them."""
        flat = tables.reshape(len(tables), -1)
        if np.all(flat == flat[0]):  # the optimiser's candidates share their episode's layout
            return tables[:1], np.zeros(len(tables), dtype=np.int64)
        layouts, which = np.unique(flat, axis=0, return_inverse=True)
        return layouts.reshape(len(layouts), -1, 2), which.reshape(-1).astype(np.int64)

    def _corner_graphs(self, layouts: np.ndarray) -> tuple[np.ndarray, ...]:
        """``_corner_graph`` of ``(u, k, 2)`` distinct layouts (one: kept for the next call)."""
        if len(layouts) == 1:
            return self._layout_graph(layouts.tobytes())
        graphs = tuple(np.ascontiguousarray(part) for part in self._corner_graph(layouts))
        for part in graphs:
            part.flags.writeable = False  # as the kept ones: one compiled variant of the kernel
        return graphs

    @functools.lru_cache(maxsize=64)
    def _layout_graph(self, layout: bytes) -> tuple[np.ndarray, ...]:
        """``_corner_graph`` of one layout (its centres' float64 bytes), kept for the next call:
        an optimisation asks about one layout thousands of times."""
        graphs = self._corner_graph(np.frombuffer(layout, dtype=float).reshape(1, -1, 2))
        for part in graphs:
            part.flags.writeable = False
        return graphs

    def _corner_graph(self, layouts: np.ndarray) -> tuple[np.ndarray, ...]:
        """For ``(u, k, 2)`` layouts: grown-table corners ``(u, 4k, 2)``, which are usable,
        all-pairs shortest distances between them, and each shortest path's corners
        ``(u, first, last, 4k)`` (from ``first``, then repeating ``last`` once it is reached)."""
        u, k = layouts.shape[:2]
        half = np.asarray(self.table_size_m) / 2.0
        corners = (layouts[:, :, None, :] + _CORNER_SIGNS * (half + self.corner_margin_m)).reshape(u, 4 * k, 2)
        low, high = self._boxes(layouts)
        grown_low, grown_high = low - self.clearance_m, high + self.clearance_m
        ok = self.in_room(corners) & ~np.any(inside_box(corners[:, :, None], grown_low[:, None], grown_high[:, None]), axis=-1)
        ok &= self.layouts_ok(layouts)[:, None]
        c = 4 * k
        distance = np.linalg.norm(corners[:, :, None] - corners[:, None], axis=-1)
        wide = np.full((1, 1, 1, k), self.clearance_m)
        blocked = self._blocked(corners[:, :, None], corners[:, None], wide, low[:, None, None], high[:, None, None])
        distance[blocked | ~ok[:, :, None] | ~ok[:, None, :]] = np.inf
        distance[:, np.arange(c), np.arange(c)] = np.where(ok, 0.0, np.inf)
        nxt = np.broadcast_to(np.arange(c), (u, c, c)).copy()
        for via in range(c):
            through = distance[:, :, via, None] + distance[:, None, via, :]
            better = through < distance
            distance = np.where(better, through, distance)
            nxt = np.where(better, nxt[:, :, via, None], nxt)
        layout, first, last = np.indices((u, c, c))
        walk = [first]
        for _ in range(c - 1):
            here = walk[-1]
            walk.append(np.where(here == last, last, nxt[layout, here, last]))
        return corners, ok, distance, np.stack(walk, axis=-1)


def _box_gap(a: np.ndarray, b: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Distance between two equal axis-aligned boxes centred at ``a`` and ``b`` (0 if they overlap)."""
    gap = np.maximum(np.abs(np.asarray(a) - np.asarray(b)) - 2.0 * half, 0.0)
    return np.hypot(gap[..., 0], gap[..., 1])

