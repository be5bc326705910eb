"""Executing episodes in several execution modes, in parallel (the paper's Table III protocol).

Episodes run in batches on the run's executor (local worker processes or Ray tasks), each
batch with its own world; episode ``i`` uses noise and optimiser generators seeded by
``(seed, i)`` only, so results do not depend on the executor or the number of workers, and
every mode of one episode sees the same start and the same noise stream. A job may ask for
another, independent noise stream of its episode (the oracle selects its grid point on those);
its optimiser draws stay the episode's own, so a mode decides the first step on every stream
as on the episode's own. That decision is made once per batch (``FirstDecision``): jobs of
the same episode, mode and pinned values that differ only in their noise stream share it.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any, Hashable, Mapping, Sequence

import numpy as np
import pandas as pd
from hydra.utils import instantiate

from hri_pipeline.executors import Executor
from hri_pipeline.pipeline.execution import ChainOutcome, FirstDecision, execute_plan
from hri_pipeline.pipeline.modes import Mode
from hri_pipeline.pipeline.progress import Progress
from hri_pipeline.pipeline.refinement import Predictor
from hri_pipeline.pipeline.tasks import EpisodeTask
from hri_pipeline.planning import InstantiatedPlan


@dataclass(frozen=True)
class ExecutionSetup:
    """Everything a worker needs to execute plans: plain specs and picklable predictors."""

    world: Mapping[str, Any]
    skills: Mapping[str, Mapping[str, Any]]
    optimizer: Mapping[str, Any]
    predictors: Mapping[str, Predictor]
    modes: Mapping[str, Mode]
    seed: int
    mode_predictors: Mapping[str, Mapping[str, Predictor]] = field(default_factory=dict)
    """A mode's own predictors (an objective with other criteria than the duration)."""

    def predictors_of(self, mode: str) -> Mapping[str, Predictor]:
        return self.mode_predictors.get(mode, self.predictors)


@dataclass(frozen=True)
class EpisodeJob:
    """One execution: an episode's plan in one of the setup's modes (``pinned``: free values
    fixed beforehand, as the oracle's grid; ``setup``: the skill and parameters whose
    ``reset_to`` starts the episode; ``belief``: the world's layout; ``stream``: 0 is the
    episode's own noise, which every mode sees, others are independent replicates)."""

    episode: int
    plan: InstantiatedPlan
    mode: str
    pinned: Mapping[str, float] | None = None
    setup: tuple[str, Mapping[str, float]] | None = None
    belief: Mapping[str, float] | None = None
    stream: int = 0


def episode_jobs(tasks: Sequence[EpisodeTask], modes: Sequence[str]) -> list[EpisodeJob]:
    """Every task in every mode (a task's modes next to each other)."""
    return [EpisodeJob(t.episode, t.plan, mode, setup=t.setup, belief=t.belief) for t in tasks for mode in modes]


def _rngs(seed: int, episode: int, stream: int = 0) -> tuple[np.random.Generator, np.random.Generator]:
    """The job's noise generator (of its stream) and optimiser generator (the episode's)."""
    replicate = [stream] if stream else []
    noise = np.random.default_rng(np.random.SeedSequence([seed, 7, episode, *replicate]))
    optimizer = np.random.default_rng(np.random.SeedSequence([seed, 8, episode]))
    return noise, optimizer


def first_decision_key(job: EpisodeJob) -> Hashable:
    """What a job's first decision depends on besides the setup: its episode (start, plan,
    optimiser draws), mode and pinned values; not its noise stream."""
    return job.episode, job.mode, tuple(sorted((job.pinned or {}).items()))


def run_episodes(
    setup: ExecutionSetup, jobs: Sequence[EpisodeJob], record_trajectory: bool = False
) -> list[tuple[int, str, ChainOutcome]]:
    """Execute jobs in one fresh world; ``(episode, mode, outcome)`` per job."""
    world = instantiate(dict(setup.world), _convert_="all")
    skills = {name: instantiate(dict(spec), _convert_="all") for name, spec in setup.skills.items()}
    optimizer = instantiate(dict(setup.optimizer), _convert_="all")
    first_decisions: defaultdict[Hashable, FirstDecision] = defaultdict(FirstDecision)  # by first_decision_key
    out = []
    try:
        for job in jobs:
            noise_rng, optimizer_rng = _rngs(setup.seed, job.episode, job.stream)
            outcome = execute_plan(
                world, skills, job.plan, setup.modes[job.mode], setup.predictors_of(job.mode), optimizer, noise_rng, optimizer_rng,
                pinned=job.pinned, record_trajectory=record_trajectory, setup=job.setup, belief=job.belief,
                first_decision=first_decisions[first_decision_key(job)],
            )
            out.append((job.episode, job.mode, outcome))
    finally:
        world.close()
    return out


def _run_batch(start: int, setup: ExecutionSetup, jobs: Sequence[EpisodeJob],
               record_trajectory: bool) -> tuple[int, list[tuple[int, str, ChainOutcome]]]:
    return start, run_episodes(setup, jobs, record_trajectory)


def run_parallel(
    setup: ExecutionSetup,
    jobs: Sequence[EpisodeJob],
    executor: Executor,
    label: str,
    show_progress: bool,
    batch: int = 4,
    record_trajectory: bool = False,
) -> list[tuple[int, str, ChainOutcome]]:
    """``run_episodes`` over batches of jobs on ``executor``, with progress; one result per
    job, in the order of ``jobs``."""
    calls = [(i, setup, jobs[i : i + batch], record_trajectory) for i in range(0, len(jobs), batch)]
    progress = Progress(label, total=len(jobs), enabled=show_progress, unit="run")
    parts: dict[int, list[tuple[int, str, ChainOutcome]]] = {}
    for start, part in executor.map_unordered(_run_batch, calls):
        parts[start] = part
        progress.advance(len(part))
    progress.close()
    return [result for start in sorted(parts) for result in parts[start]]


def run_with_setups(
    setups: Mapping[int, ExecutionSetup],
    jobs: Sequence[EpisodeJob],
    executor: Executor,
    label: str,
    show_progress: bool,
    record_trajectory: bool = False,
) -> list[tuple[int, str, ChainOutcome]]:
    """``run_parallel`` where each job runs with the setup of its episode (``setups``: episode
    -> setup; online learning gives each block of episodes its own models); one result per
    job, in the order of ``jobs``."""
    groups: dict[int, list[int]] = {}
    for i, job in enumerate(jobs):
        groups.setdefault(id(setups[job.episode]), []).append(i)
    out: list[Any] = [None] * len(jobs)
    for indices in groups.values():
        setup = setups[jobs[indices[0]].episode]
        results = run_parallel(setup, [jobs[i] for i in indices], executor, label, show_progress, record_trajectory=record_trajectory)
        for i, result in zip(indices, results, strict=True):
            out[i] = result
    return out


def outcomes_table(results: Sequence[tuple[int, str, ChainOutcome]]) -> pd.DataFrame:
    """One row per (episode, mode): total observed and predicted duration, energy spent,
    success, the first failure's cause, steps run, subgoals asserted, refinement time and
    relaxations (of all decisions, and of the first)."""
    rows = []
    for episode, mode, outcome in results:
        rows.append(
            {
                "episode": episode,
                "mode": mode,
                "duration_s": outcome.duration_s,
                "predicted_s": outcome.predicted_s,
                "energy_j": outcome.energy_j,
                "success": outcome.success,
                "failure": outcome.failure,
                "n_steps": len(outcome.steps),
                "subgoals": outcome.n_subgoals,
                "refine_wall_s": float(sum(s.refine_wall_s for s in outcome.steps)),
                "relaxations": int(sum(s.relaxations for s in outcome.steps)),
                "first_relaxations": outcome.first_relaxations,
                **{f"step{s.step}_{s.skill}_observed_s": s.observed_s for s in outcome.steps},
                **{f"step{s.step}_{s.skill}_predicted_s": s.predicted_s for s in outcome.steps},
                **{f"step{s.step}_{s.skill}_observed_j": s.observed_j for s in outcome.steps},
                **{f"free.{k}": v for k, v in outcome.free_values.items()},
            }
        )
    return pd.DataFrame(rows)
