"""The paper's genetic algorithm for subgoal refinement (Section IV).

One float gene per free parameter (in the unit cube of the bounds), tournament selection,
blend (BLX-alpha) crossover, Gaussian mutation whose scale is a fraction of the bound
width and shrinks every generation, elitism. INVALID individuals have cost ``inf`` and so
lose every tournament they meet a valid individual in. The population may be split into
islands that evolve apart and pass their best individual on every ``migration_interval``
generations (a ring), which keeps several modes of a multimodal objective alive.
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
    """Real-coded GA; stops after ``max_generations`` or ``patience`` stalled generations.

    ``population_size`` is the total over ``n_islands`` equal islands; ``n_elite`` is per
    island.
    """

    name = "genetic"

    def __init__(
        self,
        population_size: int = 120,
        max_generations: int = 120,
        n_islands: int = 4,
        migration_interval: int = 20,
        tournament_size: int = 3,
        crossover_rate: float = 0.9,
        blend_alpha: float = 0.5,
        mutation_rate: float = 0.12,
        mutation_scale: float = 0.3,
        mutation_decay: float = 0.95,
        min_mutation_scale: float = 0.002,
        n_elite: int = 2,
        patience: int = 15,
        tol: float = 1e-6,
    ) -> None:
        n = type(self).__name__
        self.population_size = check_int(n, "population_size", population_size, 2)
        self.max_generations = check_int(n, "max_generations", max_generations, 0)
        self.n_islands = check_int(n, "n_islands", n_islands, 1)
        self.migration_interval = check_int(n, "migration_interval", migration_interval, 1)
        self.tournament_size = check_int(n, "tournament_size", tournament_size, 1)
        self.crossover_rate = check_float(n, "crossover_rate", crossover_rate, 0.0, 1.0)
        self.blend_alpha = check_float(n, "blend_alpha", blend_alpha, 0.0, 2.0)
        self.mutation_rate = check_float(n, "mutation_rate", mutation_rate, 0.0, 1.0)
        self.mutation_scale = check_float(n, "mutation_scale", mutation_scale, 0.0, 10.0)
        self.mutation_decay = check_float(n, "mutation_decay", mutation_decay, 0.0, 1.0)
        self.min_mutation_scale = check_float(n, "min_mutation_scale", min_mutation_scale, 0.0, 10.0)
        self.n_elite = check_int(n, "n_elite", n_elite, 0)
        island = self.population_size // self.n_islands
        if island < 2 or self.n_elite >= island:
            raise ValueError(
                f"{n}: each of the {n_islands} islands of population_size={population_size} needs "
                f"at least 2 individuals and more than n_elite={n_elite}"
            )
        self.patience = check_int(n, "patience", patience, 1)
        self.tol = check_float(n, "tol", tol)

    def _search(self, evaluate: EvaluationTracker, rng: np.random.Generator) -> int:
        k, m, d = self.n_islands, self.population_size // self.n_islands, evaluate.n_free
        pop = rng.random((k, m, d))
        cost = evaluate(pop.reshape(-1, d)).reshape(k, m)
        sigma = self.mutation_scale
        stall = StallCounter(self.tol, self.patience)
        n_children = m - self.n_elite
        offsets = (np.arange(k) * m)[:, None]  # island i's individuals at i * m .. in flat arrays
        generation = 0
        while generation < self.max_generations:
            generation += 1
            elite = np.argsort(cost, axis=1, kind="stable")[:, : self.n_elite] + offsets
            mothers = self._tournament(pop, cost, n_children, rng)
            fathers = self._tournament(pop, cost, n_children, rng)
            children = self._mutate(self._crossover(mothers, fathers, rng), sigma, rng)
            child_cost = evaluate(children.reshape(-1, d)).reshape(k, n_children)
            pop = np.concatenate([pop.reshape(-1, d)[elite], children], axis=1)
            cost = np.concatenate([cost.ravel()[elite], child_cost], axis=1)
            if k > 1 and generation % self.migration_interval == 0:
                self._migrate(pop, cost)
            sigma = max(self.min_mutation_scale, sigma * self.mutation_decay)
            if stall.update(evaluate.best_fun):
                break
        return generation

    def _tournament(
        self, pop: np.ndarray, cost: np.ndarray, n: int, rng: np.random.Generator
    ) -> np.ndarray:
        """``n`` tournament winners per island (lowest cost among ``tournament_size``)."""
        k, m = cost.shape
        entrants = rng.integers(m, size=(k * n, self.tournament_size))
        entrants += np.repeat(np.arange(0, k * m, m), n)[:, None]  # indices into the flat population
        winners = entrants[np.arange(k * n), np.argmin(cost.ravel()[entrants], axis=1)]
        return pop.reshape(k * m, -1)[winners].reshape(k, n, -1)

    def _crossover(self, a: np.ndarray, b: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """BLX-alpha: each gene uniform on the parents' interval widened by ``blend_alpha``."""
        u = rng.uniform(-self.blend_alpha, 1.0 + self.blend_alpha, size=a.shape)
        keep = rng.random(a.shape[:-1] + (1,)) >= self.crossover_rate
        return np.where(keep, a, a + u * (b - a))

    def _mutate(self, x: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
        """Gaussian steps of ``sigma`` (bound widths) on a ``mutation_rate`` share of genes."""
        mask = rng.random(x.shape) < self.mutation_rate
        return np.clip(x + mask * (sigma * rng.standard_normal(x.shape)), 0.0, 1.0)  # = rng.normal(0, sigma)

    @staticmethod
    def _migrate(pop: np.ndarray, cost: np.ndarray) -> None:
        """In place: each island's best replaces the worst of the next island (a ring)."""
        islands = np.arange(cost.shape[0])
        best, worst = np.argmin(cost, axis=1), np.argmax(cost, axis=1)
        src = np.roll(islands, 1)
        pop[islands, worst] = pop[src, best[src]]
        cost[islands, worst] = cost[src, best[src]]
