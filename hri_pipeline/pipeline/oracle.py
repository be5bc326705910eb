"""The oracle: the best choice of free parameters found by brute force in simulation.

Every combination of a grid over an episode's free parameters is executed with the same
assertion and failure checks as the mode it bounds (asserted subgoals are refined as that
mode refines them), on noise streams independent of the episode's own (the optimiser's draws
stay the episode's own: a point's first decision is the same on every stream). The grid point that
succeeded most often, and then was fastest on average, is the oracle's choice; it is executed
once more on the episode's own noise stream, as every mode is, and that execution is the
oracle's time. (The fastest of many noisy executions would be biased low: it picks the
luckiest noise, not the best parameters.)

The oracle may pick a point that its mode would never run: one its failure model rates likelier
to fail than the mode's risk policy allows (it succeeded on the few selection streams). So the
same grid also gives the oracle *within the policy*: the best of the points the mode's own
checks and risk bound admit at the first step (``admitted_points``), whose first decision
relaxed the checks no more often than the mode's own did (``as_unrelaxed_as_own``: where a
subgoal is asserted, a pinned point's subgoal may pass only relaxed checks), and of the mode's
own choice (a coarse grid may admit few points near it): what a mode with perfect duration
knowledge but the same caution could gain.

Whether the risk-blind oracle's gain is one of luck is told by running its choice again, beside
the modes as they decide, on noise streams it was not chosen on (``confirm_jobs``, ``confirmed``):
each one's success rate and mean all-episodes cost per episode.
"""

from __future__ import annotations

import itertools
import math
from collections import defaultdict
from dataclasses import replace
from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd

from hri_pipeline.pipeline.assertion import ExecutionPlan
from hri_pipeline.pipeline.comparison import all_episodes_cost
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.evaluation import EpisodeJob
from hri_pipeline.pipeline.execution import ChainOutcome
from hri_pipeline.pipeline.modes import Mode, grid_axis
from hri_pipeline.pipeline.refinement import (
    RISK_ROUNDING_S, ChainObjective, Predictor, assessed, refine_step, risk_limit, window,
)
from hri_pipeline.pipeline.tasks import EpisodeTask

ORACLE_MODE = "oracle"


def oracle_mode(like: Mode) -> Mode:
    """``like``'s checks and assertion, with the task's free parameters fixed by the grid."""
    return replace(like, name=ORACLE_MODE, parameters="fixed")


DEFAULT_POINTS = 5
MAX_GRID_EXECUTIONS = 200_000
"""The largest grid ``grid_jobs`` lays out (soccer's: 30 episodes x 64 points x 2 streams = 3840);
a grid over many free parameters grows as points ** parameters and would not fit in memory."""


def point_key(job: EpisodeJob) -> tuple[int, tuple[tuple[str, float], ...]]:
    """A pinned job's episode and grid point, as a dictionary key."""
    return job.episode, tuple(job.pinned.items())


def grid_jobs(tasks: Sequence[EpisodeTask], points: int | Mapping[str, int], streams: int) -> list[EpisodeJob]:
    """Every grid combination of each task's free parameters, pinned, on noise streams
    1..``streams`` (``points``: per free parameter, or one number for all; an angle's range is
    a circle, so its grid leaves out the duplicate end)."""
    sizes = {name: _count(name, points) for task in tasks for name in task.plan.free_names}
    executions = streams * sum(math.prod(_count(n, points) for n in task.plan.free_names) for task in tasks)
    if executions > MAX_GRID_EXECUTIONS:
        raise ConfigError(
            f"scenario.oracle: its grid would execute {executions:.3g} times (points per free parameter {sizes}, "
            f"{len(tasks)} episodes x {streams} streams), more than {MAX_GRID_EXECUTIONS}; give fewer "
            "oracle.points_per_parameter or oracle.episodes"
        )
    jobs = []
    for task in tasks:
        low, high = task.plan.bounds
        axes = [grid_axis(name, lo, hi, _count(name, points)) for name, lo, hi in zip(task.plan.free_names, low, high)]
        for combo in itertools.product(*axes):
            pinned = dict(zip(task.plan.free_names, map(float, combo)))
            for stream in range(1, streams + 1):
                jobs.append(EpisodeJob(task.episode, task.plan, ORACLE_MODE, pinned, task.setup, task.belief, stream))
    return jobs


def chosen_jobs(tasks: Sequence[EpisodeTask], grid: Sequence[EpisodeJob],
                results: Sequence[tuple[int, str, ChainOutcome]]) -> list[EpisodeJob]:
    """Per task, its grid point with the most successes and then the lowest mean successful
    time (``results``: one per ``grid`` job, in order), pinned on the episode's own stream."""
    runs: dict[int, dict[tuple[tuple[str, float], ...], list[ChainOutcome]]] = defaultdict(lambda: defaultdict(list))
    for job, (_, _, outcome) in zip(grid, results, strict=True):
        runs[job.episode][point_key(job)[1]].append(outcome)

    def score(outcomes: list[ChainOutcome]) -> tuple[int, float]:
        times = [o.duration_s for o in outcomes if o.success]
        return len(times), -float(np.mean(times)) if times else -np.inf

    jobs = []
    for task in tasks:
        points = runs[task.episode]
        best = max(points, key=lambda point: score(points[point]))
        jobs.append(EpisodeJob(task.episode, task.plan, ORACLE_MODE, dict(best), task.setup, task.belief))
    return jobs


def admitted_points(task: EpisodeTask, points: Sequence[Mapping[str, float]], mode: Mode,
                    predictors: Mapping[str, Predictor], optimizer: Any, rng: np.random.Generator) -> np.ndarray:
    """Which grid ``points`` (values of all the task's free parameters) ``mode`` could run at the
    task's first step, as it decides there (``Mode.choose``): if any point passes the step's
    failure check, only passing points (it asserts a subgoal only where none passes); with
    ``risk_over_greedy_s``, only those whose priced risk exceeds that of greedy's choice
    (``rng``: its optimiser's draws) by at most the bound, or the least risky passing ones when
    none does. All points when the step has no check or none passes."""
    plan = ExecutionPlan.of(task.plan)
    checks = mode.step_checks(plan)
    everything = np.ones(len(points), dtype=bool)
    if not points or checks[0] is None:
        return everything
    X = np.array([[point[name] for name in task.plan.free_names] for point in points], dtype=float)
    passed, risk_s = assessed(checks[0], ChainObjective(task.plan, predictors, ()).step_columns(X)[0])
    if not passed.any():
        return everything
    if mode.risk_over_greedy_s is None:
        return passed
    greedy = refine_step(task.plan, predictors, 0, window("greedy", 0, plan.inserted), optimizer, rng, {}, None, checks,
                         relax=False)
    limit_s = risk_limit(task.plan, predictors, 0, greedy, None, checks, mode.risk_over_greedy_s)
    if limit_s is None:
        return passed
    limit_s = max(limit_s, float(risk_s[passed].min()))
    return passed & (risk_s <= limit_s + RISK_ROUNDING_S)


def as_unrelaxed_as_own(grid: Sequence[EpisodeJob], results: Sequence[tuple[int, str, ChainOutcome]],
                        table: pd.DataFrame, mode: str) -> list[bool]:
    """Per ``grid`` job (``results``: one per job, in order), whether its first decision relaxed
    the failure checks no more often than ``mode``'s own first decision of the episode did (the
    ``first_relaxations`` of the outcomes ``table``). A point admitted at the first step may still
    need relaxed checks for the subgoal asserted before it; where the mode found a decision that
    passes them unrelaxed, its caution would not run that point."""
    own = table[table["mode"] == mode].set_index("episode")["first_relaxations"]
    return [outcome.first_relaxations <= own[job.episode] for job, (_, _, outcome) in zip(grid, results, strict=True)]


def own_choice_jobs(tasks: Sequence[EpisodeTask], table: pd.DataFrame, mode: str, streams: int) -> list[EpisodeJob]:
    """``mode``'s own choice of each task's free parameters (its ``free.<name>`` columns in the
    outcomes ``table``, as it ran them), pinned on selection streams 1..``streams``: a candidate
    of the oracle within the policy, which so is never worse than the mode on the streams it
    selects on. A task whose mode chose nothing (no valid choice) has none."""
    ran = table[table["mode"] == mode].set_index("episode")
    jobs = []
    for task in tasks:
        pinned = {name: float(ran.loc[task.episode, f"free.{name}"]) for name in task.plan.free_names}
        if not all(np.isfinite(list(pinned.values()))):
            continue
        jobs += [EpisodeJob(task.episode, task.plan, ORACLE_MODE, pinned, task.setup, task.belief, stream)
                 for stream in range(1, streams + 1)]
    return jobs


def confirm_jobs(tasks: Sequence[EpisodeTask], chosen: Sequence[EpisodeJob], modes: Sequence[str],
                 streams: range) -> list[tuple[str, EpisodeJob]]:
    """The oracle's chosen point (``chosen``: one per task) and each of ``modes`` as it decides,
    on each task's noise ``streams``, labelled by who runs: does the oracle's gain hold on noise
    it was not chosen on, and at what risk? (The streams must not be the selection streams: on
    those the chosen point succeeded because it was chosen.)"""
    jobs = []
    for task, pick in zip(tasks, chosen, strict=True):
        for stream in streams:
            jobs.append((ORACLE_MODE, replace(pick, stream=stream)))
            jobs += [(mode, EpisodeJob(task.episode, task.plan, mode, None, task.setup, task.belief, stream)) for mode in modes]
    return jobs


def confirmed(jobs: Sequence[tuple[str, EpisodeJob]], results: Sequence[tuple[int, str, ChainOutcome]],
              retry_penalty_s: float) -> pd.DataFrame:
    """Per episode and runner (``jobs`` and their ``results``, in order): executions, success
    rate, mean time of the successful ones and the mean all-episodes cost (a failure costs its
    time until failure plus ``retry_penalty_s``, as in the modes' comparison)."""
    frame = pd.DataFrame([{"episode": job.episode, "who": who, "success": outcome.success, "duration_s": outcome.duration_s}
                          for (who, job), (_, _, outcome) in zip(jobs, results, strict=True)])
    return (frame.assign(successful_s=frame["duration_s"].where(frame["success"]),
                         cost_s=all_episodes_cost(frame["duration_s"], frame["success"], retry_penalty_s))
            .groupby(["episode", "who"], sort=True)
            .agg(executions=("success", "size"), success_rate=("success", "mean"),
                 mean_successful_s=("successful_s", "mean"), mean_cost_s=("cost_s", "mean"))
            .reset_index())


def _count(name: str, points: int | Mapping[str, int]) -> int:
    return points if isinstance(points, int) else points.get(name, DEFAULT_POINTS)
