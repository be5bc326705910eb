"""Executors: where independent episode chunks run (local joblib processes or Ray tasks).

Everything that runs episodes in parallel (collection, evaluation, the oracle, figure
rollouts) hands its chunks to an ``Executor``; results do not depend on which one, because
every episode is seeded by its own index. ``ray_executor`` is the only module that imports ray.
"""

from hri_pipeline.executors.base import Executor
from hri_pipeline.executors.local import LocalExecutor
from hri_pipeline.executors.ray_executor import RayExecutor

__all__ = ["Executor", "LocalExecutor", "RayExecutor"]
