"""Compiled per-row geometry of the feature spaces an optimiser calls most (numba).

A refinement asks its models about a few dozen candidates at a time, thousands of times: as
numpy batches, each column costs more in dispatch than in arithmetic. These loops do the same
floating-point operations in the same order as the numpy expressions they replace (angles
wrapped as ``wrap_angle`` does), so the features are the same to the last bit. Cosines and sines
come from numpy (its vectorised ones may differ from the C library's in the last bit); sums over
a row are left to numpy, whose pairwise order they keep.
"""

from __future__ import annotations

import math

import numba
import numpy as np


_jit = numba.njit(cache=True, error_model="numpy", nogil=True)


@_jit
def segment_geometry(vertices, counts, phi, phi_g, merge_m):
    """For ``(n, m, 2)`` polylines of which the first ``counts`` vertices are the path (the rest
    repeat the last): each segment's length ``(n, m - 1)``, the unsigned turn at each inner
    vertex ``(n, m - 2)`` (0 past the path), the turn from ``phi`` into the first segment and
    from the last segment into ``phi_g``, and the largest combined turn ``(n,)``: the signed
    turns of consecutive inner vertices less than ``merge_m`` apart summed (a follower looking
    that far ahead meets them as one turn), unsigned."""
    n, m = vertices.shape[0], vertices.shape[1]
    lengths = np.empty((n, m - 1))
    turns = np.zeros((n, max(m - 2, 0)))
    start_turn, end_turn, combined = np.empty(n), np.empty(n), np.zeros(n)
    heading = np.empty(m - 1)
    for i in range(n):
        for j in range(m - 1):
            dx = vertices[i, j + 1, 0] - vertices[i, j, 0]
            dy = vertices[i, j + 1, 1] - vertices[i, j, 1]
            lengths[i, j] = math.sqrt(dx * dx + dy * dy)
            heading[j] = math.atan2(dy, dx)
        run = 0.0
        for j in range(m - 2):
            if j + 1 <= counts[i] - 2:
                signed = _wrap(heading[j + 1] - heading[j])
                turns[i, j] = abs(signed)
                run = run + signed if (j > 0 and lengths[i, j] < merge_m) else signed
                combined[i] = max(combined[i], abs(run))
        start_turn[i] = abs(_wrap(heading[0] - phi[i]))
        end_turn[i] = abs(_wrap(phi_g[i] - heading[counts[i] - 2]))
    return lengths, turns, start_turn, end_turn, combined


@_jit
def _wrap(angle: float) -> float:
    """``wrap_angle`` of one angle: into [-pi, pi)."""
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


@_jit
def _segment_distance(px, py, ax, ay, bx, by) -> float:
    """Distance from the point p to the segment a-b."""
    vx, vy = bx - ax, by - ay
    t = min(max(((px - ax) * vx + (py - ay) * vy) / max(vx * vx + vy * vy, 1e-12), 0.0), 1.0)
    return math.hypot(px - ax - t * vx, py - ay - t * vy)


@_jit
def goal_frame_rows(start, goal, cos_g, sin_g, cos_s, sin_s, obstacle, goal_offset_m, mirror, target_distance,
                    via_m, start_frame, width):
    """``GoalFrameFeatures`` of ``n`` rows: ``start`` and ``goal`` ``(n, 4)`` (x, y, phi, v), the
    goal heading's and the start heading's cosine and sine, ``obstacle`` ``(n, 2)`` (no columns:
    none); returns ``(n, width)`` in the order of its ``names``."""
    n = start.shape[0]
    out = np.empty((n, width))
    has_obstacle = obstacle.shape[1] == 2
    for i in range(n):
        x, y, phi, v = start[i, 0], start[i, 1], start[i, 2], start[i, 3]
        x_g, y_g, phi_g, v_g = goal[i, 0], goal[i, 1], goal[i, 2], goal[i, 3]
        c, s = cos_g[i], sin_g[i]
        gx, gy = x_g - goal_offset_m * c, y_g - goal_offset_m * s
        dx, dy = x - gx, y - gy
        x_rel, y_rel = c * dx + s * dy, -s * dx + c * dy
        sign = -1.0 if (mirror and y_rel < 0.0) else 1.0
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4] = x_rel, y_rel * sign, _wrap(phi - phi_g) * sign, v, v_g
        j = 5
        if target_distance:
            out[i, j] = math.hypot(x - x_g, y - y_g)
            j += 1
        if has_obstacle:
            ox, oy = obstacle[i, 0], obstacle[i, 1]
            odx, ody = ox - gx, oy - gy
            length = max(math.hypot(gx - x, gy - y), 1e-9)
            ux, uy = (gx - x) / length, (gy - y) / length
            out[i, j] = c * odx + s * ody
            out[i, j + 1] = (-s * odx + c * ody) * sign
            out[i, j + 2] = math.hypot(ox - x, oy - y)
            out[i, j + 3] = math.hypot(odx, ody)
            out[i, j + 4] = ((ox - x) * ux + (oy - y) * uy) / length
            out[i, j + 5] = abs(-(ox - x) * uy + (oy - y) * ux)
            j += 6
            for d in via_m:
                vx, vy = gx - d * c, gy - d * s
                out[i, j] = min(_segment_distance(ox, oy, x, y, vx, vy), _segment_distance(ox, oy, vx, vy, gx, gy))
                j += 1
            if start_frame:
                cs, ss = cos_s[i], sin_s[i]
                sdx, sdy = ox - x, oy - y
                out[i, j] = cs * sdx + ss * sdy
                out[i, j + 1] = (-ss * sdx + cs * sdy) * sign
                out[i, j + 2] = _wrap(math.atan2(gy - y, gx - x) - phi) * sign
    return out
