"""Exhaustive grid search (the oracle for low-dimensional problems)."""

from __future__ import annotations

import numpy as np

from hri_pipeline.optimization.base import BaseOptimizer, EvaluationTracker, check_int


class GridOptimizer(BaseOptimizer):
    """``points_per_dim`` evenly spaced values per free parameter, bounds included.

    Refuses grids of more than ``max_points`` points. The rng is not used.
    """

    name = "grid"

    def __init__(
        self, points_per_dim: int = 21, max_points: int = 1_000_000, batch_size: int = 10_000
    ) -> None:
        n = type(self).__name__
        self.points_per_dim = check_int(n, "points_per_dim", points_per_dim)
        self.max_points = check_int(n, "max_points", max_points)
        self.batch_size = check_int(n, "batch_size", batch_size)

    def _search(self, evaluate: EvaluationTracker, rng: np.random.Generator) -> int:
        d = evaluate.n_free
        total = self.points_per_dim**d
        if total > self.max_points:
            raise ValueError(
                f"{self.name}: {self.points_per_dim}^{d} = {total} grid points exceed "
                f"max_points={self.max_points}; lower points_per_dim or raise max_points"
            )
        axis = np.linspace(0.0, 1.0, self.points_per_dim) if self.points_per_dim > 1 else np.array([0.5])
        n_batches = 0
        for start in range(0, total, self.batch_size):
            flat = np.arange(start, min(start + self.batch_size, total))
            digits = np.stack(np.unravel_index(flat, (self.points_per_dim,) * d), axis=1)
            evaluate(axis[digits])
            n_batches += 1
        return n_batches
