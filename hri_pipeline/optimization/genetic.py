"""The paper's genetic algorithm for subgoal refinement (Section IV).

One float gene per free parameter (in the unit cube of the bounds), tournament selection,
blend (BLX-alpha) crossover, Gaussian mutation whose scale is a fraction of the bound
width and shrinks every generation, elitism. INVALID individuals have cost ``inf`` and so
lose every tournament they meet a valid individual in.
"""

from __future__ import annotations

import numpy as np

from hri_pipeline.optimization.base import (
    BaseOptimizer,
    EvaluationTracker,
    StallCounter,
    check_float,
    check_int,
)


class GeneticOptimizer(BaseOptimizer):
    """Real-coded GA; stops after ``max_generations`` or ``patience`` stalled generations."""

    name = "genetic"

    def __init__(
        self,
        population_size: int = 32,
        max_generations: int = 80,
        tournament_size: int = 3,
        crossover_rate: float = 0.9,
        blend_alpha: float = 0.3,
        mutation_rate: float = 0.25,
        mutation_scale: float = 0.15,
        mutation_decay: float = 0.93,
        min_mutation_scale: float = 0.002,
        n_elite: int = 2,
        patience: int = 25,
        tol: float = 1e-6,
    ) -> None:
        n = type(self).__name__
        self.population_size = check_int(n, "population_size", population_size, 2)
        self.max_generations = check_int(n, "max_generations", max_generations, 0)
        self.tournament_size = check_int(n, "tournament_size", tournament_size, 1)
        self.crossover_rate = check_float(n, "crossover_rate", crossover_rate, 0.0, 1.0)
        self.blend_alpha = check_float(n, "blend_alpha", blend_alpha, 0.0, 2.0)
        self.mutation_rate = check_float(n, "mutation_rate", mutation_rate, 0.0, 1.0)
        self.mutation_scale = check_float(n, "mutation_scale", mutation_scale, 0.0, 10.0)
        self.mutation_decay = check_float(n, "mutation_decay", mutation_decay, 0.0, 1.0)
        self.min_mutation_scale = check_float(n, "min_mutation_scale", min_mutation_scale, 0.0, 10.0)
        self.n_elite = check_int(n, "n_elite", n_elite, 0)
        if self.n_elite >= self.population_size:
            raise ValueError(f"{n}: n_elite ({n_elite}) must be < population_size ({population_size})")
        self.patience = check_int(n, "patience", patience, 1)
        self.tol = check_float(n, "tol", tol)

    def _search(self, evaluate: EvaluationTracker, rng: np.random.Generator) -> int:
        d = evaluate.n_free
        pop = rng.random((self.population_size, d))
        cost = evaluate(pop)
        sigma = self.mutation_scale
        stall = StallCounter(self.tol, self.patience)
        n_children = self.population_size - self.n_elite
        generation = 0
        while generation < self.max_generations:
            generation += 1
            order = np.argsort(cost, kind="stable")
            elite = order[: self.n_elite]
            mothers = pop[self._tournament(cost, n_children, rng)]
            fathers = pop[self._tournament(cost, n_children, rng)]
            children = self._crossover(mothers, fathers, rng)
            children = self._mutate(children, sigma, rng)
            child_cost = evaluate(children)
            pop = np.concatenate([pop[elite], children])
            cost = np.concatenate([cost[elite], child_cost])
            sigma = max(self.min_mutation_scale, sigma * self.mutation_decay)
            if stall.update(evaluate.best_fun):
                break
        return generation

    def _tournament(self, cost: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
        """Indices of ``n`` tournament winners (lowest cost among ``tournament_size``)."""
        entrants = rng.integers(cost.size, size=(n, self.tournament_size))
        return entrants[np.arange(n), np.argmin(cost[entrants], axis=1)]

    def _crossover(
        self, a: np.ndarray, b: np.ndarray, rng: np.random.Generator
    ) -> np.ndarray:
        """BLX-alpha: each gene uniform on the parents' interval widened by ``blend_alpha``."""
        u = rng.uniform(-self.blend_alpha, 1.0 + self.blend_alpha, size=a.shape)
        child = a + u * (b - a)
        keep = rng.random(a.shape[0]) >= self.crossover_rate
        child[keep] = a[keep]
        return child

    def _mutate(self, x: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
        """Gaussian steps of ``sigma`` (bound widths) on a ``mutation_rate`` share of genes."""
        mask = rng.random(x.shape) < self.mutation_rate
        x = x + mask * rng.normal(0.0, sigma, size=x.shape)
        return np.clip(x, 0.0, 1.0)
