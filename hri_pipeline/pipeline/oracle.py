"""The oracle: the best execution found by brute force in simulation.

Every combination of a grid over an episode's free parameters is executed with the same
assertion and failure checks as the mode it bounds (asserted subgoals are refined as that
mode refines them); the fastest successful execution is the oracle's time for the episode.
"""

from __future__ import annotations

import itertools
from dataclasses import replace
from typing import Mapping, Sequence

import numpy as np

from hri_pipeline.pipeline.evaluation import EpisodeJob
from hri_pipeline.pipeline.execution import ChainOutcome
from hri_pipeline.pipeline.modes import Mode
from hri_pipeline.pipeline.tasks import EpisodeTask

ORACLE_MODE = "oracle"


def oracle_mode(like: Mode) -> Mode:
    """``like``'s checks and assertion, with the task's free parameters fixed by the grid."""
    return replace(like, name=ORACLE_MODE, parameters="fixed")


DEFAULT_POINTS = 5


def oracle_jobs(tasks: Sequence[EpisodeTask], points: int | Mapping[str, int]) -> list[EpisodeJob]:
    """Every grid combination of each task's free parameters, pinned (``points``: per free
    parameter, or one number for all; an angle's range is a circle, so its grid leaves out the
    duplicate end)."""
    jobs = []
    for task in tasks:
        low, high = task.plan.bounds
        axes = [_axis(name, lo, hi, points) for name, lo, hi in zip(task.plan.free_names, low, high)]
        for combo in itertools.product(*axes):
            pinned = dict(zip(task.plan.free_names, map(float, combo)))
            jobs.append(EpisodeJob(task.episode, task.plan, ORACLE_MODE, pinned, task.setup, task.belief))
    return jobs


def _axis(name: str, low: float, high: float, points: int | Mapping[str, int]) -> np.ndarray:
    n = points if isinstance(points, int) else points.get(name, DEFAULT_POINTS)
    if name.endswith("phi") and np.isclose(high - low, 2 * np.pi, atol=1e-3):
        return np.linspace(low, high, n, endpoint=False)
    return np.linspace(low, high, n)


def best_times(results: Sequence[tuple[int, str, ChainOutcome]]) -> dict[int, float]:
    """Episode -> the fastest successful grid execution (episodes with none are absent)."""
    best: dict[int, float] = {}
    for episode, _, outcome in results:
        if outcome.success:
            best[episode] = min(best.get(episode, np.inf), outcome.duration_s)
    return best
