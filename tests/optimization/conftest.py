"""The optimizers under test, as fixtures."""

from __future__ import annotations

import pytest

from hri_pipeline.optimization import (
    CMAESOptimizer,
    DifferentialEvolutionOptimizer,
    GeneticOptimizer,
    GridOptimizer,
    RandomSearchOptimizer,
)

# Defaults, except where a coarse default would fail the test tolerances.
STOCHASTIC = {
    "genetic": lambda: GeneticOptimizer(),
    "differential_evolution": lambda: DifferentialEvolutionOptimizer(),
    "cmaes": lambda: CMAESOptimizer(),
}
ALL = {
    **STOCHASTIC,
    "random_search": lambda: RandomSearchOptimizer(n_samples=4000),
    "grid": lambda: GridOptimizer(points_per_dim=41),
}


@pytest.fixture(params=sorted(STOCHASTIC))
def stochastic(request: pytest.FixtureRequest):
    return STOCHASTIC[request.param]()


@pytest.fixture(params=sorted(ALL))
def any_optimizer(request: pytest.FixtureRequest):
    return ALL[request.param]()
