"""Compiled per-row geometry of planned polylines for ``PathFeatures`` (numba).

The same floating-point operations as the numpy definitions (``np.arctan2`` of each segment,
turns wrapped as ``wrap_angle`` does), row by row, so that a refinement's thousands of small
calls do not pay numpy's dispatch per operation; sums over a row are left to numpy, whose
pairwise order they keep.
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, error_model="numpy", nogil=True)
def segment_geometry(vertices, counts, phi, phi_g):
    """For ``(n, m, 2)`` polylines of which the first ``counts`` vertices are the path (the rest
    repeat the last): each segment's length ``(n, m - 1)``, the unsigned turn at each inner
    vertex ``(n, m - 2)`` (0 past the path), the turn from ``phi`` into the first segment and
    from the last segment into ``phi_g``."""
    n, m = vertices.shape[0], vertices.shape[1]
    lengths = np.empty((n, m - 1))
    turns = np.zeros((n, max(m - 2, 0)))
    start_turn, end_turn = np.empty(n), np.empty(n)
    heading = np.empty(m - 1)
    for i in range(n):
        for j in range(m - 1):
            dx = vertices[i, j + 1, 0] - vertices[i, j, 0]
            dy = vertices[i, j + 1, 1] - vertices[i, j, 1]
            lengths[i, j] = math.sqrt(dx * dx + dy * dy)
            heading[j] = math.atan2(dy, dx)
        for j in range(m - 2):
            if j + 1 <= counts[i] - 2:
                turns[i, j] = abs(_wrap(heading[j + 1] - heading[j]))
        start_turn[i] = abs(_wrap(heading[0] - phi[i]))
        end_turn[i] = abs(_wrap(phi_g[i] - heading[counts[i] - 2]))
    return lengths, turns, start_turn, end_turn


@numba.njit(cache=True, error_model="numpy", nogil=True)
def _wrap(angle: float) -> float:
    """``wrap_angle`` of one angle: into [-pi, pi)."""
    return (angle + np.pi) % (2.0 * np.pi) - np.pi
