"""The planner's per-row work, compiled by numba: one row's start and goal joined to its layout's
corner graph (``PathPlanner.plan`` prepares the graphs and calls ``plan_rows``).

A refinement asks about a few dozen candidate goals at a time, thousands of times: as numpy
batches, each of the planner's ~150 array operations cost more in dispatch than in arithmetic.
Here each row is a loop over its tables and corners, with the same floating-point operations in
the same order as the vectorised definitions in ``geometry`` (Liang-Barsky clipping, box distances),
so the paths are the same to the last bit (``tests/navigation/test_planner.py`` checks them
against brute-force geometry). Compiled on first use and cached next to this file.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_EPS = 1e-9
SLACK_M = 0.02
"""How much closer than its own distance a segment from a start or goal near a table may come."""

_jit = numba.njit(cache=True, error_model="numpy", nogil=True)


@_jit
def _fmin(a: float, b: float) -> float:
    """``np.fmin``: the smaller, a NaN losing to a number."""
    if a != a:
        return b
    if b != b:
        return a
    return a if a < b else b


@_jit
def _fmax(a: float, b: float) -> float:
    """``np.fmax``: the larger, a NaN losing to a number."""
    if a != a:
        return b
    if b != b:
        return a
    return a if a > b else b


@_jit
def _hits(ax, ay, bx, by, lox, loy, hix, hiy) -> bool:
    """``geometry.segment_hits_box`` of one segment and box."""
    t0, t1 = 0.0, 1.0
    d = bx - ax
    ta, tb = (lox - ax) / d, (hix - ax) / d
    t0, t1 = _fmax(t0, _fmin(ta, tb)), _fmin(t1, _fmax(ta, tb))
    d = by - ay
    ta, tb = (loy - ay) / d, (hiy - ay) / d
    t0, t1 = _fmax(t0, _fmin(ta, tb)), _fmin(t1, _fmax(ta, tb))
    return t1 - t0 > _EPS


@_jit
def _blocked(ax, ay, bx, by, clear, low, high) -> bool:
    """Whether the segment a-b passes through any table ``low[t], high[t]`` grown by ``clear[t]``."""
    for t in range(low.shape[0]):
        c = clear[t]
        if _hits(ax, ay, bx, by, low[t, 0] - c, low[t, 1] - c, high[t, 0] + c, high[t, 1] + c):
            return True
    return False


@_jit
def _axis_gaps(px, py, low, high, t):
    """How far the point lies outside table ``t`` along x and along y (0 within its extent)."""
    return max(max(low[t, 0] - px, px - high[t, 0]), 0.0), max(max(low[t, 1] - py, py - high[t, 1]), 0.0)


@_jit
def _gap(px, py, low, high, t) -> float:
    """The Chebyshev (L-infinity) distance from the point to table ``t``: the largest gap for
    which the point is not inside the table grown by it on every side (0 inside)."""
    gx, gy = _axis_gaps(px, py, low, high, t)
    return max(gx, gy)


@_jit
def _own_clearance(px, py, low, high, clearance, out) -> None:
    """Per table, the clearance segments from the point keep (``clearance``, or its own gap
    less ``SLACK_M`` where that is smaller), into ``out``."""
    for t in range(low.shape[0]):
        out[t] = min(max(_gap(px, py, low, high, t) - SLACK_M, 0.0), clearance)


@_jit
def _touches(px, py, low, high, body_radius) -> bool:
    """Whether a base centred at the point touches a table (``geometry.point_box_distance``)."""
    for t in range(low.shape[0]):
        gx, gy = _axis_gaps(px, py, low, high, t)
        if math.hypot(gx, gy) < body_radius:
            return True
    return False


@_jit
def _in_room(px, py, limit_x, limit_y) -> bool:
    return abs(px) <= limit_x + _EPS and abs(py) <= limit_y + _EPS


@_jit
def _clear_of_tables(x, y, low, high, r):
    """The start moved out to ``r`` from any table it is closer to (through the nearest side
    from inside one), table by table."""
    for t in range(low.shape[0]):
        lox, loy, hix, hiy = low[t, 0], low[t, 1], high[t, 0], high[t, 1]
        nx, ny = min(max(x, lox), hix), min(max(y, loy), hiy)
        awx, awy = x - nx, y - ny
        d = math.hypot(awx, awy)
        if d < r:
            if d > 1e-9:
                scale = r / max(d, 1e-9)
                x, y = nx + awx * scale, ny + awy * scale
            else:
                gaps = (x - lox, hix - x, y - loy, hiy - y)
                side = 0
                for i in range(1, 4):
                    if gaps[i] < gaps[side]:
                        side = i
                if side == 0:
                    x = lox - r
                elif side == 1:
                    x = hix + r
                elif side == 2:
                    y = loy - r
                else:
                    y = hiy + r
    return x, y


@_jit
def plan_rows(start, goal, cos_h, sin_h, which, low, high, layout_ok, corners, corner_ok, distance, walks,
              approaches, clearance, body_radius, limit_x, limit_y):
    """Paths of ``n`` rows: ``start`` ``(n, 2)``, ``goal`` ``(n, 2)`` with its heading's cosine and
    sine, ``which`` layout of the ``u`` given (tables ``low``/``high`` ``(u, k, 2)``, whether the
    layout is valid, its grown corners ``(u, c, 2)``, which are usable, their shortest distances
    ``(u, c, c)`` and walks ``(u, c, c, c)``), trying the ``approaches`` distances longest first.
    Returns the vertices ``(n, c + 3, 2)``, their counts, found, and the approach length."""
    n, c, k = start.shape[0], corners.shape[1], low.shape[1]
    vertices = np.empty((n, c + 3, 2))
    counts = np.empty(n, dtype=np.int64)
    found = np.zeros(n, dtype=np.bool_)
    approach_m = np.zeros(n)
    clear_s, clear_p, clear_g, both = np.empty(k), np.empty(k), np.empty(k), np.empty(k)
    reach, first_for, via = np.empty(c), np.empty(c, dtype=np.int64), np.empty(c)
    last_u, last_x, last_y, sx, sy = -1, np.nan, np.nan, np.nan, np.nan
    for i in range(n):
        u = which[i]
        lo, hi, cs, ok_c, dist = low[u], high[u], corners[u], corner_ok[u], distance[u]
        gx, gy = goal[i, 0], goal[i, 1]
        if not (u == last_u and start[i, 0] == last_x and start[i, 1] == last_y):
            # the start's side (as the previous row's where they share it, as an optimiser's
            # candidates do): the shortest way to each corner through the corner graph
            last_u, last_x, last_y = u, start[i, 0], start[i, 1]
            sx, sy = _clear_of_tables(last_x, last_y, lo, hi, body_radius)
            _own_clearance(sx, sy, lo, hi, clearance, clear_s)
            for first in range(c):
                if not ok_c[first] or _blocked(sx, sy, cs[first, 0], cs[first, 1], clear_s, lo, hi):
                    to_corner = np.inf
                else:
                    dx, dy = cs[first, 0] - sx, cs[first, 1] - sy
                    to_corner = math.sqrt(dx * dx + dy * dy)
                for last in range(c):
                    total = to_corner + dist[first, last]
                    if first == 0 or total < reach[last]:  # the first of equal ways, as argmin
                        reach[last], first_for[last] = total, first
        # the goal's side: the longest approach that works
        use_corners, last_corner, px, py, hit = False, 0, gx, gy, False
        goal_ok = layout_ok[u] and _in_room(gx, gy, limit_x, limit_y) and not _touches(gx, gy, lo, hi, body_radius)
        for a in range(approaches.shape[0]):
            d = approaches[a]
            qx, qy = gx - d * cos_h[i], gy - d * sin_h[i]
            _own_clearance(qx, qy, lo, hi, clearance, clear_p)
            ok = goal_ok
            if ok and d > 0.0:
                _own_clearance(gx, gy, lo, hi, clearance, clear_g)
                for t in range(k):
                    both[t] = min(clear_p[t], clear_g[t])
                ok = (_in_room(qx, qy, limit_x, limit_y) and not _touches(qx, qy, lo, hi, body_radius)
                      and not _blocked(qx, qy, gx, gy, both, lo, hi))
            if not ok:
                continue
            best_via, best_last = np.inf, 0
            for last in range(c):
                if not ok_c[last] or _blocked(cs[last, 0], cs[last, 1], qx, qy, clear_p, lo, hi):
                    from_corner = np.inf
                else:
                    dx, dy = cs[last, 0] - qx, cs[last, 1] - qy
                    from_corner = math.sqrt(dx * dx + dy * dy)
                via[last] = reach[last] + from_corner
                if last == 0 or via[last] < best_via:
                    best_via, best_last = via[last], last
            for t in range(k):
                both[t] = min(clear_s[t], clear_p[t])
            if _blocked(sx, sy, qx, qy, both, lo, hi):
                direct = np.inf
            else:
                dx, dy = qx - sx, qy - sy
                direct = math.sqrt(dx * dx + dy * dy)
            if math.isfinite(min(direct, best_via)):
                hit, px, py, approach_m[i] = True, qx, qy, d
                use_corners, last_corner = best_via < direct, best_last
                break
        found[i] = hit
        # the vertices: start, [corners first ... last], [approach point], goal, padded with the goal
        for j in range(c + 3):
            vertices[i, j, 0], vertices[i, j, 1] = gx, gy
        vertices[i, 0, 0], vertices[i, 0, 1] = sx, sy
        n_corners = 0
        if use_corners:
            walk = walks[u, first_for[last_corner], last_corner]  # ends by repeating last_corner
            n_corners = 1
            for j in range(c):
                if walk[j] == last_corner:
                    n_corners = 1 + j
                    break
            for j in range(n_corners):
                vertices[i, 1 + j, 0], vertices[i, 1 + j, 1] = cs[walk[j], 0], cs[walk[j], 1]
        has_approach = hit and approach_m[i] > 0.0
        if has_approach:
            vertices[i, 1 + n_corners, 0], vertices[i, 1 + n_corners, 1] = px, py
        counts[i] = 2 + n_corners + (1 if has_approach else 0)
    return vertices, counts, found, approach_m
