"""Test functions with known optima, vectorised: ``f(X) -> (n,)`` for ``X.shape == (n, d)``."""

from __future__ import annotations

import numpy as np

SHIFT = np.array([0.7, -1.3, 2.1, 0.4, -0.6])


def sphere(X: np.ndarray) -> np.ndarray:
    """Shifted sphere, minimum 0 at ``SHIFT[:d]``."""
    return np.sum((X - SHIFT[: X.shape[1]]) ** 2, axis=1)


def steps_and_lines(X: np.ndarray) -> np.ndarray:
    """Piecewise linear and flat per coordinate: flat at 1 on x < -1, a valley at 0.5, a step at 2.

    Minimum ``0.2 * d`` on the flat-bottomed interval ``x in [0.4, 0.6]``.
    """
    pieces = np.where(X < -1.0, 1.0, np.abs(X - 0.5) + 0.2)
    pieces = np.where(np.abs(X - 0.5) <= 0.1, 0.2, pieces)
    pieces = np.where(X > 2.0, pieces + 3.0, pieces)
    return pieces.sum(axis=1)


def rosenbrock(X: np.ndarray) -> np.ndarray:
    """2-D Rosenbrock, minimum 0 at (1, 1)."""
    return (1.0 - X[:, 0]) ** 2 + 100.0 * (X[:, 1] - X[:, 0] ** 2) ** 2


def sphere_with_invalid_half(X: np.ndarray) -> np.ndarray:
    """Sphere centred at (1, 1) with ``x0 + x1 > 1`` INVALID: optimum (0.5, 0.5), cost 0.5."""
    f = np.sum((X - 1.0) ** 2, axis=1)
    return np.where(X[:, 0] + X[:, 1] > 1.0, np.inf, f)


def all_invalid(X: np.ndarray) -> np.ndarray:
    return np.full(X.shape[0], np.inf)


def nan_somewhere(X: np.ndarray) -> np.ndarray:
    f = sphere(X)
    f[X[:, 0] > 0.0] = np.nan
    return f
