"""Vectorised plane geometry of axis-aligned boxes and segments (numpy only).

Arrays broadcast: points and box corners are ``(..., 2)`` arrays (x, y).
"""

from __future__ import annotations

import numpy as np

_EPS = 1e-9


def point_box_distance(point: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Euclidean distance from ``point`` to the closed box [low, high] (0 inside)."""
    gap = np.maximum(np.maximum(low - point, point - high), 0.0)
    return np.hypot(gap[..., 0], gap[..., 1])


def inside_box(point: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Whether ``point`` lies strictly inside the box (not on its boundary)."""
    return np.all((point > low + _EPS) & (point < high - _EPS), axis=-1)


def segment_hits_box(start: np.ndarray, end: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Whether the segment start-end passes through the open interior of the box (Liang-Barsky
    clipping): running along a side or touching a corner does not count. (On an axis the
    segment does not move along, the slab bounds are +-inf outside it and NaN on its boundary,
    which ``fmin``/``fmax`` skip, so a segment on the boundary never enters.)"""
    t0, t1 = 0.0, 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        for axis in (0, 1):
            p = start[..., axis]
            d = end[..., axis] - p
            ta, tb = (low[..., axis] - p) / d, (high[..., axis] - p) / d
            t0 = np.fmax(t0, np.fmin(ta, tb))
            t1 = np.fmin(t1, np.fmax(ta, tb))
    return t1 - t0 > _EPS


def headings(points: np.ndarray) -> np.ndarray:
    """Direction (rad) of each segment of polylines ``(..., m, 2)``: ``(..., m - 1)``."""
    d = np.diff(points, axis=-2)
    return np.arctan2(d[..., 1], d[..., 0])


def wrap(angle: np.ndarray) -> np.ndarray:
    """Wrap angles to [-pi, pi)."""
    return (np.asarray(angle, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi
