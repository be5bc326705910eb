"""Optimizers over box-bounded free parameters whose objective may return INVALID (``inf``).

Used for subgoal refinement (paper, Section IV): the objective is the summed predicted cost
of an action chain; INVALID marks states the failure models reject (Section V).
Each optimizer's ``minimize(objective, bounds, rng)`` returns an :class:`OptimizeResult`.
"""

from hri_pipeline.optimization.base import (
    INVALID,
    BaseOptimizer,
    Bounds,
    EvaluationTracker,
    Objective,
    OptimizeResult,
    Optimizer,
)
from hri_pipeline.optimization.cmaes import CMAESOptimizer
from hri_pipeline.optimization.differential_evolution import DifferentialEvolutionOptimizer
from hri_pipeline.optimization.genetic import GeneticOptimizer
from hri_pipeline.optimization.grid import GridOptimizer
from hri_pipeline.optimization.random_search import RandomSearchOptimizer

OPTIMIZERS: dict[str, type[BaseOptimizer]] = {
    cls.name: cls
    for cls in (
        GeneticOptimizer,
        DifferentialEvolutionOptimizer,
        CMAESOptimizer,
        RandomSearchOptimizer,
        GridOptimizer,
    )
}
"""Optimizer classes by their short name (as in ``conf/optimizer/<name>.yaml``)."""

__all__ = [
    "INVALID",
    "OPTIMIZERS",
    "BaseOptimizer",
    "Bounds",
    "CMAESOptimizer",
    "DifferentialEvolutionOptimizer",
    "EvaluationTracker",
    "GeneticOptimizer",
    "GridOptimizer",
    "Objective",
    "OptimizeResult",
    "Optimizer",
    "RandomSearchOptimizer",
]
