"""The oracle: the best execution found by brute force in simulation.

Every combination of a grid over an episode's free parameters is executed with the same
assertion and failure checks as the mode it bounds (asserted subgoals are refined as that
mode refines them); the fastest successful execution is the oracle's time for the episode.
"""

from __future__ import annotations

import itertools
from dataclasses import replace
from typing import Sequence

import numpy as np

from hri_pipeline.pipeline.evaluation import EpisodeJob
from hri_pipeline.pipeline.execution import ChainOutcome
from hri_pipeline.pipeline.modes import Mode
from hri_pipeline.pipeline.tasks import EpisodeTask

ORACLE_MODE = "oracle"


def oracle_mode(like: Mode) -> Mode:
    """``like``'s checks and assertion, with the task's free parameters fixed by the grid."""
    return replace(like, name=ORACLE_MODE, parameters="fixed")


def oracle_jobs(tasks: Sequence[EpisodeTask], points: int) -> list[EpisodeJob]:
    """Every grid combination of each task's free parameters, pinned."""
    jobs = []
    for task in tasks:
        low, high = task.plan.bounds
        axes = [np.linspace(lo, hi, points) for lo, hi in zip(low, high)]
        for combo in itertools.product(*axes):
            pinned = dict(zip(task.plan.free_names, map(float, combo)))
            jobs.append(EpisodeJob(task.episode, task.plan, ORACLE_MODE, pinned, task.setup, task.belief))
    return jobs


def best_times(results: Sequence[tuple[int, str, ChainOutcome]]) -> dict[int, float]:
    """Episode -> the fastest successful grid execution (episodes with none are absent)."""
    best: dict[int, float] = {}
    for episode, _, outcome in results:
        if outcome.success:
            best[episode] = min(best.get(episode, np.inf), outcome.duration_s)
    return best
