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

Only numpy: the skill that drives the path and the feature space that describes it to the
duration model use the same planner (``hri_pipeline.navigation`` imports nothing else).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from hri_pipeline.navigation.geometry import inside_box, point_box_distance, point_box_gap, segment_hits_box

_SLACK_M = 0.02
"""How much closer than its own distance a segment from a start or goal near a table may come."""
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
        table centres ``(n, k, 2)``."""
        start = np.asarray(start, dtype=float).reshape(-1, 2)
        n = len(start)
        goal = np.asarray(goal, dtype=float).reshape(n, 3)
        tables = np.asarray(tables, dtype=float).reshape(n, -1, 2)
        low, high = self._boxes(tables)
        start = self._clear_of_tables(start, low, high)
        g = goal[:, :2]
        corners, corner_ok, distance, walks = self._corner_graphs(tables)
        flat = tables.reshape(n, -1)
        # the start's and the goal's side of the graph, once per distinct start and goal (an
        # optimiser's candidates share the start, a failure check's margins move only it)
        s_rows, s_of = _distinct(np.concatenate((start, flat), axis=1))
        reach, first_for, clear_start = self._start_side(
            start[s_rows], low[s_rows], high[s_rows], corners[s_rows], corner_ok[s_rows], distance[s_rows]
        )
        found, use_corners = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
        approach, point, last = np.zeros(n), g.copy(), np.zeros(n, dtype=int)
        todo = np.arange(n)
        for d in self.approach_m:  # the longest approach that works, row by row
            g_rows, g_of = _distinct(np.concatenate((goal[todo], flat[todo]), axis=1))
            g_rows = todo[g_rows]
            p, p_ok, clear_p, from_corner = (part[g_of] for part in self._goal_side(
                d, goal[g_rows], tables[g_rows], low[g_rows], high[g_rows], corners[g_rows], corner_ok[g_rows]
            ))
            via = reach[s_of[todo]] + from_corner  # (m, last corner)
            direct = np.linalg.norm(p - start[todo], axis=-1)
            direct[self._blocked(start[todo], p, np.minimum(clear_start[s_of[todo]], clear_p), low[todo], high[todo])] = np.inf
            best_via = via.min(axis=1)
            hit = p_ok & np.isfinite(np.minimum(direct, best_via))
            rows = todo[hit]
            found[rows], approach[rows], point[rows] = True, d, p[hit]
            use_corners[rows] = best_via[hit] < direct[hit]
            last[rows] = via[hit].argmin(axis=1)
            todo = todo[~hit]
            if not len(todo):
                break
        first = first_for[s_of, last]
        return self._assemble(start, g, corners, walks, point, approach, found, use_corners, first, last)

    def _start_side(self, start, low, high, corners, corner_ok, distance) -> tuple[np.ndarray, ...]:
        """Per start: the shortest distance to each corner through the corner graph, the
        first corner on that way, and the start's own clearance from each table."""
        clear_start = self._own_clearance(start, low, high)  # (m, k)
        to_corner = np.linalg.norm(corners - start[:, None], axis=-1)  # (m, c)
        to_corner[~corner_ok | self._blocked(start[:, None], corners, clear_start[:, None], low[:, None], high[:, None])] = np.inf
        to_last = to_corner[:, :, None] + distance  # (m, first corner, last corner)
        return to_last.min(axis=1), to_last.argmin(axis=1), clear_start

    def _goal_side(self, d: float, goal, tables, low, high, corners, corner_ok) -> tuple[np.ndarray, ...]:
        """Per goal, for the approach distance ``d``: the approach point, whether it is usable
        (the goal and it in the room and clear of the tables, the straight approach clear), its
        own clearance, and the distance to it from each corner that sees it."""
        g = goal[:, :2]
        point = g - d * np.stack((np.cos(goal[:, 2]), np.sin(goal[:, 2])), axis=-1)
        clear_point = self._own_clearance(point, low, high)  # (m, k)
        ok = self.layouts_ok(tables) & self.in_room(g) & ~self.touches_table(g[:, None], tables)[:, 0]
        if d > 0.0:
            ok &= self.in_room(point) & ~self.touches_table(point[:, None], tables)[:, 0]
            ok &= ~self._blocked(point, g, np.minimum(clear_point, self._own_clearance(g, low, high)), low, high)
        from_corner = np.linalg.norm(corners - point[:, None], axis=-1)  # (m, c)
        from_corner[~corner_ok | self._blocked(corners, point[:, None], clear_point[:, None], low[:, None], high[:, None])] = np.inf
        return point, ok, clear_point, from_corner

    # -- parts -----------------------------------------------------------------------------
    def _boxes(self, tables: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        half = np.asarray(self.table_size_m) / 2.0
        return tables - half, tables + half

    def _clear_of_tables(self, points: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
        """``(n, 2)`` points moved out to ``body_radius_m`` from any table they are closer to
        (a base is never inside a table; a start moved there by a failure model's margins is
        planned from where the base would have stopped)."""
        r = self.body_radius_m
        out = points.copy()
        for k in range(low.shape[1]):
            lo, hi = low[:, k], high[:, k]
            nearest = np.clip(out, lo, hi)
            away = out - nearest
            d = np.hypot(away[:, 0], away[:, 1])
            outside = d > 1e-9
            scale = np.where(outside, r / np.maximum(d, 1e-9), 0.0)
            pushed = np.where(outside[:, None], nearest + away * scale[:, None], out)
            # inside the box: out through the nearest side
            gaps = np.stack((out[:, 0] - lo[:, 0], hi[:, 0] - out[:, 0], out[:, 1] - lo[:, 1], hi[:, 1] - out[:, 1]), axis=1)
            side = np.argmin(gaps, axis=1)
            exit_point = out.copy()
            exit_point[:, 0] = np.where(side == 0, lo[:, 0] - r, np.where(side == 1, hi[:, 0] + r, out[:, 0]))
            exit_point[:, 1] = np.where(side == 2, lo[:, 1] - r, np.where(side == 3, hi[:, 1] + r, out[:, 1]))
            pushed = np.where(outside[:, None], pushed, exit_point)
            out = np.where((d < r)[:, None], pushed, out)
        return out

    def _own_clearance(self, points: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
        """Per table, the clearance segments from ``points`` keep: ``clearance_m``, or less for
        a point that is itself closer (minus a slack, so that its own segments may leave). The
        tables are grown as boxes, so closer is measured as they grow (Chebyshev distance: a
        point diagonally off a table's corner is closer to its grown box than to the table)."""
        d = point_box_gap(points[..., None, :], low, high)
        return np.clip(d - _SLACK_M, 0.0, self.clearance_m)

    def _blocked(self, a: np.ndarray, b: np.ndarray, clearance: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
        """Whether segments a-b pass through any table grown by ``clearance`` (last axis: tables)."""
        grow = clearance[..., None]
        return np.any(segment_hits_box(a[..., None, :], b[..., None, :], low - grow, high + grow), axis=-1)

    def _corner_graphs(self, tables: np.ndarray) -> tuple[np.ndarray, ...]:
        """``_corner_graph`` of each row's layout, computed once per distinct layout."""
        flat = tables.reshape(len(tables), -1)
        if np.all(flat == flat[0]):  # the optimiser's candidates share their episode's layout
            graphs = self._layout_graph(flat[0].tobytes())
            return tuple(np.broadcast_to(part, (len(flat),) + part.shape[1:]) for part in graphs)
        layouts, which = np.unique(flat, axis=0, return_inverse=True)
        graphs = self._corner_graph(layouts.reshape(len(layouts), -1, 2))
        return tuple(part[which.reshape(-1)] for part in graphs)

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

    def _assemble(self, start, goal, corners, walks, point, approach, found, use_corners, first, last) -> Paths:
        """Vertices start, [corners first ... last], [approach point], goal, padded with the goal."""
        n, c = corners.shape[:2]
        rows = np.arange(n)
        sequence = walks[rows, first, last]  # (n, c), ends by repeating `last`
        n_corners = np.where(use_corners, 1 + np.argmax(sequence == last[:, None], axis=1), 0)
        vertices = np.repeat(goal[:, None], c + 3, axis=1)
        vertices[:, 0] = start
        on_path = (np.arange(c)[None, :] < n_corners[:, None])[..., None]
        vertices[:, 1 : 1 + c] = np.where(on_path, corners[rows[:, None], sequence], goal[:, None])
        has_approach = found & (approach > 0.0)
        vertices[rows[has_approach], 1 + n_corners[has_approach]] = point[has_approach]
        counts = 2 + n_corners + has_approach
        return Paths(vertices, counts, found, np.where(found, approach, 0.0))


def _distinct(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One representative row index per distinct row, and each row's representative's position."""
    if np.all(rows == rows[0]):
        return np.zeros(1, dtype=int), np.zeros(len(rows), dtype=int)
    rows = np.ascontiguousarray(rows) + 0.0  # one void scalar per row (and -0.0 == 0.0)
    keys = rows.view(np.dtype((np.void, rows.dtype.itemsize * rows.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return first, inverse.reshape(-1)


def _box_gap(a: np.ndarray, b: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Distance between two equal axis-aligned boxes centred at ``a`` and ``b`` (0 if they overlap)."""
    gap = np.maximum(np.abs(np.asarray(a) - np.asarray(b)) - 2.0 * half, 0.0)
    return np.hypot(gap[..., 0], gap[..., 1])

