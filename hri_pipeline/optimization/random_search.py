"""Uniform random search, evaluated in batches."""

from __future__ import annotations

import numpy as np

from hri_pipeline.optimization.base import BaseOptimizer, EvaluationTracker, check_int


class RandomSearchOptimizer(BaseOptimizer):
    """``n_samples`` uniform points in the box, ``batch_size`` per objective call."""

    name = "random_search"

    def __init__(self, n_samples: int = 2000, batch_size: int = 1000) -> None:
        n = type(self).__name__
        self.n_samples = check_int(n, "n_samples", n_samples)
        self.batch_size = check_int(n, "batch_size", batch_size)

    def _search(self, evaluate: EvaluationTracker, rng: np.random.Generator) -> int:
        n_batches = 0
        for start in range(0, self.n_samples, self.batch_size):
            n = min(self.batch_size, self.n_samples - start)
            evaluate(rng.random((n, evaluate.n_free)))
            n_batches += 1
        return n_batches
