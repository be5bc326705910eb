"""Scenarios of subgoal refinement (paper Sec. IV, Table III): soccer approach-and-dribble,
kitchen deliveries and letter drawing.

The same episodes are executed in a baseline mode (``greedy``: each action optimised alone,
or ``baseline``: fixed values such as zero waypoint velocities) and with refinement; the
paired durations give t_g, t_s, the improvement 1 - mean(t_s/t_g) and a dependent t-test.
"""

from __future__ import annotations

import itertools
from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd
from hydra.utils import get_class, instantiate

from hri_pipeline.pipeline import refinement_plots
from hri_pipeline.pipeline.action_models import ensure_duration_model
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.failure_models import ensure_failure_model
from hri_pipeline.pipeline.evaluation import EpisodeJob, ExecutionSetup, outcomes_table, paired_comparison, run_parallel
from hri_pipeline.pipeline.planning_stage import plan_task, run_plan_stage
from hri_pipeline.pipeline.tasks import letter_plan, letter_waypoints, sample_beliefs
from hri_pipeline.planning import InstantiatedPlan


def build_tasks(ctx: RunContext) -> tuple[list[InstantiatedPlan], list[dict[str, float] | None]]:
    """One instantiated plan per evaluation episode, and the belief that lays out its world
    (for scenarios with ``apply_belief: true``; else the first step's ``reset_to`` does)."""
    s = ctx.scenario_settings
    if s.get("tasks") == "letters":
        plans = [
            letter_plan(name, letter_waypoints(stroke, s["letter_space"]), s["velocity_limits"])
            for name, stroke in s["letters"].items()
        ]
        return plans, [None] * len(plans)
    beliefs = sample_beliefs(s["belief_sampler"], ctx.seed, int(s["n_episodes"]))
    planned = plan_task(ctx, beliefs[0])  # search once; the plan's structure is belief-free
    plans = [planned.plan] + [planned.instantiate_for(b) for b in beliefs[1:]]
    return plans, (beliefs if s.get("apply_belief") else [None] * len(plans))


def predictors_for(ctx: RunContext, skills: Sequence[str]) -> dict[str, Any]:
    """Duration predictor per skill of the plan; ``scenario.models`` may let one action's model
    predict another skill (approach_ball is goto_pose towards the ball) with feature overrides."""
    mapping = ctx.scenario_settings.get("models") or {}
    out = {}
    for skill in skills:
        entry = mapping.get(skill, {})
        trained = ensure_duration_model(ctx, ctx.action(entry.get("action", skill)))
        features = None
        if entry.get("features"):
            features = instantiate({**dict(ctx.action(trained.action).features), **dict(entry["features"])}, _convert_="all")
        out[skill] = trained.predictor(features)
    return out


def failure_validity(ctx: RunContext, mapping: Mapping[str, str], settings: Mapping[str, Any]) -> dict[str, Any]:
    """Skill -> success check of the action whose failure model guards it (``settings``: see
    ``TrainedClassifier.guard``); refinement treats predicted failures as INVALID."""
    return {skill: ensure_failure_model(ctx, ctx.action(action)).guard(settings) for skill, action in mapping.items()}


def scenario_optimizer(ctx: RunContext) -> dict[str, Any]:
    """The run's optimizer config with the scenario's settings for that optimizer
    (``optimizer_settings``: optimizer name -> constructor arguments; none: unchanged)."""
    by_name = ctx.scenario_settings.get("optimizer_settings") or {}
    name = getattr(get_class(ctx.optimizer["_target_"]), "name", "")
    spec = {**ctx.optimizer, **dict(by_name.get(name) or {})}
    if name in by_name:
        try:
            instantiate(spec)
        except Exception as error:  # hydra wraps the constructor's TypeError/ValueError
            raise ConfigError(f"scenario.optimizer_settings.{name}: {error}") from error
    return spec


def _skills_in(tasks: Sequence[InstantiatedPlan]) -> list[str]:
    return sorted({step.skill for plan in tasks for step in plan.steps})


def baseline_values(plan: InstantiatedPlan, value: float) -> dict[str, float]:
    return {name: float(np.clip(value, f.low, f.high)) for name, f in zip(plan.free_names, plan.free_parameters)}


def oracle_jobs(tasks: Sequence[InstantiatedPlan], beliefs: Sequence, n_episodes: int, points: int) -> list[EpisodeJob]:
    """Brute force: every grid combination of the free parameters, executed as fixed values."""
    jobs = []
    for episode, plan in enumerate(tasks[:n_episodes]):
        low, high = plan.bounds
        axes = [np.linspace(lo, hi, points) for lo, hi in zip(low, high)]
        for combo in itertools.product(*axes):
            jobs.append(EpisodeJob(episode, plan, "baseline", dict(zip(plan.free_names, map(float, combo))), belief=beliefs[episode]))
    return jobs


def run(ctx: RunContext, stages: Sequence[str]) -> None:
    s = ctx.scenario_settings
    if "plan" in stages:
        run_plan_stage(ctx, s["example_belief"])
    if not ({"train", "evaluate"} & set(stages)):
        return
    tasks, beliefs = build_tasks(ctx)
    skills = _skills_in(tasks)
    predictors = predictors_for(ctx, skills)
    if "evaluate" not in stages:
        return
    setup = ExecutionSetup(
        world=ctx.world,
        skills={name: ctx.action(name).collection.skill for name in skills},
        optimizer=scenario_optimizer(ctx),
        predictors=predictors,
        validity=failure_validity(ctx, s.get("failure_models") or {}, s),
        seed=ctx.seed,
    )
    base_mode, refined_mode = str(s.get("baseline_mode", "greedy")), str(s.get("refined_mode", "refined"))
    value = float(s.get("baseline_value", 0.0))
    jobs = []
    for episode, plan in enumerate(tasks):
        fixed = baseline_values(plan, value) if base_mode == "baseline" else None
        jobs.append(EpisodeJob(episode, plan, base_mode, fixed, belief=beliefs[episode]))
        jobs.append(EpisodeJob(episode, plan, refined_mode, belief=beliefs[episode]))
    results = run_parallel(setup, jobs, ctx.executor, f"evaluate {ctx.scenario}", ctx.show_progress)
    table = outcomes_table(results)
    comparison = paired_comparison(table, base_mode, refined_mode)
    refine_times = table.loc[table["mode"] == refined_mode, "refine_wall_s"].to_numpy(float)
    per_refinement = _refinement_wall_times(results, refined_mode)
    metrics = {
        **comparison.as_metrics(),
        "eval/n_episodes": len(tasks),
        "eval/refine_wall_median_s": float(np.median(per_refinement)) if per_refinement else 0.0,
        "eval/refine_wall_p95_s": float(np.percentile(per_refinement, 95)) if per_refinement else 0.0,
        "eval/refine_wall_per_episode_s": float(np.mean(refine_times)),
    }
    ctx.tracker.log_metrics(metrics)
    ctx.tracker.log_table(table, "tables/episodes.csv")
    summary = pd.DataFrame([{"scenario": ctx.scenario, "n": comparison.n, "t_g_s": round(comparison.mean_baseline_s, 2),
                             "t_s_s": round(comparison.mean_refined_s, 2), "improvement_pct": round(100 * comparison.improvement, 2),
                             "p": comparison.p_value, "success_greedy": comparison.success_baseline,
                             "success_refined": comparison.success_refined,
                             "paper": s.get("paper", "")}])
    ctx.tracker.log_table(summary, "tables/table_III.csv")
    print(f"\nTable III ({ctx.scenario}, simulated):\n{summary.to_string(index=False)}")
    print(f"refinement wall time per optimisation: median {metrics['eval/refine_wall_median_s'] * 1000:.1f} ms, "
          f"p95 {metrics['eval/refine_wall_p95_s'] * 1000:.1f} ms")
    _oracle(ctx, setup, tasks, beliefs, table, base_mode, refined_mode)
    refinement_plots.log_scenario_figures(ctx, setup, tasks, jobs, results, base_mode, refined_mode)


def _refinement_wall_times(results, mode: str) -> list[float]:
    return [s.refine_wall_s for _, m, o in results if m == mode for s in o.steps if s.refine_wall_s > 0]


def _oracle(ctx: RunContext, setup: ExecutionSetup, tasks, beliefs, table: pd.DataFrame, base_mode: str, refined_mode: str) -> None:
    spec = ctx.scenario_settings.get("oracle") or {}
    n, points = int(spec.get("n_episodes", 0)), int(spec.get("points_per_parameter", 0))
    if n <= 0 or points <= 0:
        return
    results = run_parallel(setup, oracle_jobs(tasks, beliefs, n, points), ctx.executor, "oracle (grid in simulation)", ctx.show_progress)
    best: dict[int, float] = {}
    for episode, _, outcome in results:
        if outcome.success:
            best[episode] = min(best.get(episode, np.inf), outcome.duration_s)
    rows = []
    for episode, t_oracle in best.items():
        mine = table[table["episode"] == episode].set_index("mode")
        if not (mine.loc[base_mode, "success"] and mine.loc[refined_mode, "success"]):
            continue
        t_g, t_s = mine.loc[base_mode, "duration_s"], mine.loc[refined_mode, "duration_s"]
        rows.append({"episode": episode, "t_g_s": t_g, "t_s_s": t_s, "t_oracle_s": t_oracle})
    if not rows:
        return
    oracle = pd.DataFrame(rows)
    gain_refined = float((oracle.t_g_s - oracle.t_s_s).sum())
    gain_oracle = float((oracle.t_g_s - oracle.t_oracle_s).sum())
    share = gain_refined / gain_oracle if gain_oracle > 0 else float("nan")
    ctx.tracker.log_table(oracle, "tables/oracle.csv")
    ctx.tracker.log_metrics({"oracle/n_episodes": len(oracle), "oracle/mean_t_oracle_s": float(oracle.t_oracle_s.mean()),
                             "oracle/share_of_oracle_gain": share})
    print(f"oracle over {len(oracle)} episodes: t_g {oracle.t_g_s.mean():.2f} s, t_s {oracle.t_s_s.mean():.2f} s, "
          f"best grid execution {oracle.t_oracle_s.mean():.2f} s; refinement achieves {100 * share:.0f} % of the oracle's gain")
