"""Differential evolution through ``scipy.optimize.differential_evolution``."""

from __future__ import annotations

import numpy as np

from hri_pipeline.optimization.base import BaseOptimizer, EvaluationTracker, check_float, check_int


class DifferentialEvolutionOptimizer(BaseOptimizer):
    """SciPy DE, vectorised with deferred updating and no polishing.

    ``tol`` is 0 and ``atol`` tiny, so a run only stops early once the whole population
    has the same cost (a flat piece); otherwise after ``maxiter`` generations.
    INVALID costs become a finite penalty above every valid cost seen; a population that is
    all INVALID is flat too, so then DE restarts from a fresh population while generations
    of the ``maxiter`` budget remain.
    ``popsize`` is SciPy's multiplier: the population holds ``popsize * n_free`` points.
    """

    name = "differential_evolution"

    def __init__(
        self,
        popsize: int = 10,
        maxiter: int = 60,
        strategy: str = "best1bin",
        mutation_min: float = 0.5,
        mutation_max: float = 1.0,
        recombination: float = 0.7,
        init: str = "latinhypercube",
        atol: float = 1e-12,
        invalid_penalty: float = 1e9,
    ) -> None:
        n = type(self).__name__
        self.popsize = check_int(n, "popsize", popsize)
        self.maxiter = check_int(n, "maxiter", maxiter)
        self.strategy = str(strategy)
        self.mutation_min = check_float(n, "mutation_min", mutation_min, 0.0, 2.0)
        self.mutation_max = check_float(n, "mutation_max", mutation_max, self.mutation_min, 2.0)
        self.recombination = check_float(n, "recombination", recombination, 0.0, 1.0)
        self.init = str(init)
        self.atol = check_float(n, "atol", atol)
        self.invalid_penalty = check_float(n, "invalid_penalty", invalid_penalty, 1.0)

    def _search(self, evaluate: EvaluationTracker, rng: np.random.Generator) -> int:
        from scipy.optimize import differential_evolution  # lazy: keeps package import light

        mutation = (
            self.mutation_min
            if self.mutation_min == self.mutation_max
            else (self.mutation_min, self.mutation_max)
        )
        n_iterations = 0
        while n_iterations < self.maxiter and (n_iterations == 0 or evaluate.best_x is None):
            try:
                res = differential_evolution(
                    lambda U: evaluate.penalized(U.T),  # vectorised: SciPy passes (n_free, S)
                    bounds=[(0.0, 1.0)] * evaluate.n_free,
                    strategy=self.strategy,
                    maxiter=self.maxiter - n_iterations,
                    popsize=self.popsize,
                    tol=0.0,
                    atol=self.atol,
                    mutation=mutation,
                    recombination=self.recombination,
                    rng=rng,
                    polish=False,
                    init=self.init,
                    updating="deferred",
                    vectorized=True,
                )
            except RuntimeError as e:  # SciPy wraps our ValueError (NaN, shape) in RuntimeError
                if isinstance(e.__cause__, ValueError):
                    raise e.__cause__ from None
                raise
            n_iterations += max(1, int(res.nit))
        return n_iterations
