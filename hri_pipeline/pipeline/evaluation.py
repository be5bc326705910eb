"""Paired evaluation of execution modes on the same episodes (the paper's Table III protocol).

Episodes run in batches on the run's executor (local worker processes or Ray tasks), each
batch with its own world; episode ``i`` uses noise and optimiser generators seeded by
``(seed, i)`` only, so results do not depend on the executor or the number of workers, and
every mode of one episode sees the same start.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd
from hydra.utils import instantiate
from scipy import stats

from hri_pipeline.executors import Executor
from hri_pipeline.pipeline.execution import ChainOutcome, execute_plan
from hri_pipeline.pipeline.progress import Progress
from hri_pipeline.pipeline.refinement import Predictor, Validity
from hri_pipeline.planning import InstantiatedPlan


@dataclass(frozen=True)
class ExecutionSetup:
    """Everything a worker needs to execute plans: plain specs and picklable predictors."""

    world: Mapping[str, Any]
    skills: Mapping[str, Mapping[str, Any]]
    optimizer: Mapping[str, Any]
    predictors: Mapping[str, Predictor]
    validity: Mapping[str, Validity]
    seed: int


@dataclass(frozen=True)
class EpisodeJob:
    """One execution: an episode's plan in one mode (``baseline``: fixed free values;
    ``setup``: the skill and parameters whose ``reset_to`` starts the episode)."""

    episode: int
    plan: InstantiatedPlan
    mode: str
    baseline: Mapping[str, float] | None = None
    setup: tuple[str, Mapping[str, float]] | None = None
    belief: Mapping[str, float] | None = None


def _rngs(seed: int, episode: int) -> tuple[np.random.Generator, np.random.Generator]:
    noise = np.random.default_rng(np.random.SeedSequence([seed, 7, episode]))
    optimizer = np.random.default_rng(np.random.SeedSequence([seed, 8, episode]))
    return noise, optimizer


def run_episodes(
    setup: ExecutionSetup, jobs: Sequence[EpisodeJob], record_trajectory: bool = False
) -> list[tuple[int, str, ChainOutcome]]:
    """Execute jobs in one fresh world; ``(episode, mode, outcome)`` per job."""
    world = instantiate(dict(setup.world), _convert_="all")
    skills = {name: instantiate(dict(spec), _convert_="all") for name, spec in setup.skills.items()}
    optimizer = instantiate(dict(setup.optimizer), _convert_="all")
    out = []
    try:
        for job in jobs:
            noise_rng, optimizer_rng = _rngs(setup.seed, job.episode)
            outcome = execute_plan(
                world, skills, job.plan, setup.predictors, job.mode, optimizer, noise_rng, optimizer_rng,
                baseline=job.baseline, validity=setup.validity, record_trajectory=record_trajectory, setup=job.setup,
                belief=job.belief,
            )
            out.append((job.episode, job.mode, outcome))
    finally:
        world.close()
    return out


def run_parallel(
    setup: ExecutionSetup,
    jobs: Sequence[EpisodeJob],
    executor: Executor,
    label: str,
    show_progress: bool,
    batch: int = 4,
    record_trajectory: bool = False,
) -> list[tuple[int, str, ChainOutcome]]:
    """``run_episodes`` over batches of jobs on ``executor``, with progress."""
    batches = [jobs[i : i + batch] for i in range(0, len(jobs), batch)]
    progress = Progress(label, total=len(jobs), enabled=show_progress, unit="run")
    results: list[tuple[int, str, ChainOutcome]] = []
    for part in executor.map_unordered(run_episodes, [(setup, b, record_trajectory) for b in batches]):
        results.extend(part)
        progress.advance(len(part))
    progress.close()
    return sorted(results, key=lambda r: (r[0], r[1]))


def outcomes_table(results: Sequence[tuple[int, str, ChainOutcome]]) -> pd.DataFrame:
    """One row per (episode, mode): total observed and predicted duration, success, steps."""
    rows = []
    for episode, mode, outcome in results:
        rows.append(
            {
                "episode": episode,
                "mode": mode,
                "duration_s": outcome.duration_s,
                "predicted_s": outcome.predicted_s,
                "success": outcome.success,
                "failure": next((s.failure for s in outcome.steps if not s.success), ""),
                "n_steps": len(outcome.steps),
                "refine_wall_s": float(sum(s.refine_wall_s for s in outcome.steps)),
                "relaxations": int(sum(s.relaxations for s in outcome.steps)),
                **{f"step{s.step}_{s.skill}_observed_s": s.observed_s for s in outcome.steps},
                **{f"step{s.step}_{s.skill}_predicted_s": s.predicted_s for s in outcome.steps},
                **{f"free.{k}": v for k, v in outcome.free_values.items()},
            }
        )
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class PairedComparison:
    """Table III: baseline (greedy) against refined on the episodes where both succeeded."""

    n: int
    mean_baseline_s: float
    mean_refined_s: float
    improvement: float
    p_value: float
    success_baseline: float
    success_refined: float

    def as_metrics(self) -> dict[str, float]:
        return {
            "eval/n_paired": self.n,
            "eval/t_g_s": self.mean_baseline_s,
            "eval/t_s_s": self.mean_refined_s,
            "eval/improvement": self.improvement,
            "eval/p_value": self.p_value,
            "eval/success_greedy": self.success_baseline,
            "eval/success_refined": self.success_refined,
        }


def paired_comparison(table: pd.DataFrame, baseline: str, refined: str) -> PairedComparison:
    """Improvement 1 - mean(t_s / t_g) and the dependent t-test over paired successful episodes."""
    wide = table.pivot(index="episode", columns="mode", values=["duration_s", "success"])
    both = wide["success"][baseline].astype(bool) & wide["success"][refined].astype(bool)
    t_g = wide["duration_s"][baseline][both].to_numpy(float)
    t_s = wide["duration_s"][refined][both].to_numpy(float)
    p = float(stats.ttest_rel(t_s, t_g).pvalue) if len(t_g) >= 2 else float("nan")
    return PairedComparison(
        n=int(both.sum()),
        mean_baseline_s=float(t_g.mean()) if len(t_g) else float("nan"),
        mean_refined_s=float(t_s.mean()) if len(t_s) else float("nan"),
        improvement=float(1.0 - np.mean(t_s / t_g)) if len(t_g) else float("nan"),
        p_value=p,
        success_baseline=float(wide["success"][baseline].astype(bool).mean()),
        success_refined=float(wide["success"][refined].astype(bool).mean()),
    )
