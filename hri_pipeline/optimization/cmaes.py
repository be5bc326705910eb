"""CMA-ES through ``cma.CMAEvolutionStrategy`` in ask/tell form, with optional IPOP restarts."""

from __future__ import annotations

import numpy as np

from hri_pipeline.optimization.base import (
    BaseOptimizer,
    EvaluationTracker,
    StallCounter,
    check_float,
    check_int,
)


def reflect_into_unit(Y: np.ndarray) -> np.ndarray:
    """Periodic reflection (a triangle wave) of unbounded points into ``[0, 1]``."""
    Y = np.mod(Y, 2.0)
    return np.where(Y > 1.0, 2.0 - Y, Y)


class CMAESOptimizer(BaseOptimizer):
    """CMA-ES on the unit cube of the free parameters.

    cma runs unbounded; samples are reflected into the cube (vectorised, unlike cma's
    per-sample BoundTransform, which costs more than the objective here).

    Flat-fitness and function-value stops are off (piecewise-flat objectives); a run ends
    at ``tolx``, after ``patience`` iterations without improvement by ``tol``, or when
    ``max_evaluations`` (shared by all runs) is spent. ``n_restarts`` further runs start
    at random points with the population multiplied by ``popsize_factor`` each time.
    While nothing valid has been found, a run gives up after ``patience`` iterations and
    another starts elsewhere (not counted in ``n_restarts``), until the budget is spent.
    ``popsize=0`` means cma's default ``4 + 3 ln n``; the default 48 is larger, which costs
    fewer objective calls and copes better with flat pieces and INVALID regions.
    Sampling uses the passed rng only.
    """

    name = "cmaes"

    def __init__(
        self,
        sigma0: float = 0.3,
        popsize: int = 48,
        max_evaluations: int = 5000,
        n_restarts: int = 0,
        popsize_factor: float = 2.0,
        tolx: float = 1e-6,
        patience: int = 40,
        tol: float = 1e-6,
        invalid_penalty: float = 1e9,
    ) -> None:
        n = type(self).__name__
        self.sigma0 = check_float(n, "sigma0", sigma0, 1e-9, 10.0)
        self.popsize = check_int(n, "popsize", popsize, 0)
        self.max_evaluations = check_int(n, "max_evaluations", max_evaluations)
        self.n_restarts = check_int(n, "n_restarts", n_restarts, 0)
        self.popsize_factor = check_float(n, "popsize_factor", popsize_factor, 1.0, 100.0)
        self.tolx = check_float(n, "tolx", tolx)
        self.patience = check_int(n, "patience", patience)
        self.tol = check_float(n, "tol", tol)
        self.invalid_penalty = check_float(n, "invalid_penalty", invalid_penalty, 1.0)

    def _search(self, evaluate: EvaluationTracker, rng: np.random.Generator) -> int:
        import cma  # lazy: importing cma takes about a second

        d = evaluate.n_free
        popsize = self.popsize or int(4 + 3 * np.log(d))
        n_iterations = 0
        restart = 0
        while restart <= self.n_restarts or evaluate.best_x is None:
            budget = self.max_evaluations - evaluate.n_evaluations
            if budget <= 0:
                break
            options = {
                "popsize": max(2, int(round(popsize * self.popsize_factor**restart))),
                "maxfevals": budget,
                "tolx": self.tolx,
                "tolfun": 0.0,
                "tolfunhist": 0.0,
                "tolfunrel": 0.0,
                "tolflatfitness": 10**9,
                "seed": np.nan,  # never touch numpy's global RNG ...
                "randn": lambda *shape: rng.standard_normal(shape),  # ... sample from ours
                "verbose": -9,
                "verb_log": 0,
                "verb_disp": 0,
            }
            es = cma.CMAEvolutionStrategy(rng.random(d), self.sigma0, options)
            stall = StallCounter(self.tol, self.patience)
            while not es.stop():
                Y = es.ask()
                es.tell(Y, evaluate.penalized(reflect_into_unit(np.asarray(Y))).tolist())
                n_iterations += 1
                if stall.update(evaluate.best_fun) or evaluate.n_evaluations >= self.max_evaluations:
                    break
                if evaluate.best_x is None and es.countiter >= self.patience:
                    break  # nothing valid yet: look elsewhere, not counted as a restart
            restart += evaluate.best_x is not None
        return n_iterations
