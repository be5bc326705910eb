"""Scenario kind ``execution``: execute a task in named execution modes on the same episodes
and compare them (paper Table III: greedy vs refined; Sec. V: without vs with assertion).

Every mode runs every episode. Each non-baseline mode is compared with the baseline on all
episodes (success rates, McNemar), on the episodes where both succeeded (the paper's
improvement and t-test) and on all episodes with a retry penalty per failure; see
``comparison``. An oracle (brute force in simulation) bounds what refinement could gain.
With ``online`` on, the episodes run in blocks and the duration models are refitted on the
executed steps after each (``online``); each episode is then re-run (figures, oracle) with
the models of its block.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from hydra.utils import instantiate

from hri_pipeline.pipeline import execution_plots
from hri_pipeline.pipeline.comparison import ModeComparison, cheap_failure_warning, compare_modes, oracle_share
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.evaluation import (
    EpisodeJob, ExecutionSetup, episode_jobs, outcomes_table, run_parallel, run_with_setups,
)
from hri_pipeline.pipeline.execution_setup import (
    build_modes,
    build_tasks,
    criterion_predictors,
    failure_checks,
    mode_predictors,
    scenario_optimizer,
    scenario_skills,
    subgoal_predictors,
    trained_for,
)
from hri_pipeline.pipeline.failure_models import TrainedClassifier
from hri_pipeline.pipeline.modes import Mode
from hri_pipeline.pipeline.on_policy import learn_on_policy
from hri_pipeline.pipeline.online import run_online
from hri_pipeline.pipeline.online_report import report_online
from hri_pipeline.pipeline.oracle import (
    ORACLE_MODE, admitted_points, as_unrelaxed_as_own, chosen_jobs, confirm_jobs, confirmed, grid_jobs, oracle_mode,
    own_choice_jobs, point_key,
)
from hri_pipeline.pipeline.planning_stage import run_plan_stage
from hri_pipeline.pipeline.refinement import Predictor
from hri_pipeline.pipeline.scenario_settings import ExecutionScenario
from hri_pipeline.pipeline.tasks import EpisodeTask, flatten_belief


def run(ctx: RunContext, stages: Sequence[str]) -> None:
    s: ExecutionScenario = ctx.scenario_settings  # type: ignore[assignment]
    if "plan" in stages and s.task.pddl is not None:
        run_plan_stage(ctx, s.task.pddl, flatten_belief(s.task.example_belief or {}))
    if not ({"train", "evaluate"} & set(stages)):
        return
    tasks = build_tasks(ctx, s)
    skills = scenario_skills(tasks, s)
    trained = trained_for(ctx, s, skills)
    from_subgoal = subgoal_predictors(ctx, s)  # fixed, also online
    models = failure_checks(ctx, s, lambda trained: _report_failure_model(ctx, trained))
    others = criterion_predictors(ctx, s, skills)
    optimizer = scenario_optimizer(ctx, s)
    durations = {skill: model.predictor(features) for skill, (model, features) in trained.items()}

    def setup_of(modes: Mapping[str, Mode], durations: Mapping[str, Predictor]) -> ExecutionSetup:
        durations = {**durations, **from_subgoal}
        own = mode_predictors(s, durations, others)
        if s.oracle.episodes and s.oracle.like in own:  # the oracle refines subgoals as its mode does
            own[ORACLE_MODE] = own[s.oracle.like]
        return ExecutionSetup(world=ctx.world, skills={name: ctx.action(name).collection.skill for name in skills},
                              optimizer=optimizer, predictors=dict(durations), modes=modes, seed=ctx.seed, mode_predictors=own)

    if s.on_policy is not None:
        models = learn_on_policy(ctx, s, models, lambda ids: build_tasks(ctx, s, ids),
                                 lambda current: setup_of(build_modes(ctx, s, current), durations), optimizer)
    if "evaluate" not in stages:
        return
    modes = build_modes(ctx, s, models)
    if s.oracle.episodes:
        modes[ORACLE_MODE] = oracle_mode(modes[s.oracle.like])

    def setup_with(durations: Mapping[str, Predictor]) -> ExecutionSetup:
        return setup_of(modes, durations)

    jobs = episode_jobs(tasks, list(s.modes))
    online = run_online(ctx, s, tasks, trained, setup_with) if s.online_settings.enabled else None
    if online is not None:
        results, setups = online.results, online.setups
    else:
        setup = setup_with(durations)
        results = run_parallel(setup, jobs, ctx.executor, f"evaluate {ctx.scenario}", ctx.show_progress)
        setups = {t.episode: setup for t in tasks}
    table = outcomes_table(results)
    ctx.tracker.log_table(table, "tables/episodes.csv")
    per_mode = _mode_summary(table, list(s.modes))
    comparisons = [compare_modes(table, s.baseline, m, s.retry_penalty_s) for m in s.modes if m != s.baseline]
    _report(ctx, s, per_mode, comparisons, results)
    if warning := cheap_failure_warning(table, s.retry_penalty_s):
        print(warning)
    if online is not None:
        report_online(ctx, s, online.blocks)
    if s.oracle.episodes:
        _oracle(ctx, s, setups, tasks[: s.oracle.episodes], table)
    _figures(ctx, s, setups, tasks, jobs, table, results)


def _report_failure_model(ctx: RunContext, trained: TrainedClassifier) -> None:
    """Log and print a failure model's held-out scores (Table II for approach_ball)."""
    scores = {k: v for k, v in trained.metrics.items() if k.startswith("failure/")}
    ctx.tracker.log_metrics({k.replace("failure/", f"failure/{trained.action}.", 1): v for k, v in scores.items()})
    print(f"failure model of {trained.action}: {100 * scores['failure/accuracy']:.1f} % of "
          f"{int(trained.metrics['collect/n_test'])} held-out episodes correct "
          f"(observed fail rate {100 * scores['failure/observed_fail_rate']:.0f} %)")


def _mode_summary(table: pd.DataFrame, modes: Sequence[str]) -> pd.DataFrame:
    """Per mode: episodes, success rate, mean executed duration and energy (over all its
    episodes), how often subgoals were asserted and checks relaxed, and the causes of its
    failures."""
    rows = []
    for mode in modes:
        mine = table[table["mode"] == mode]
        causes = mine.loc[~mine["success"].astype(bool), "failure"].value_counts()
        rows.append({
            "mode": mode,
            "n": len(mine),
            "success_rate": float(mine["success"].mean()),
            "mean_duration_s": float(mine["duration_s"].mean()),
            "mean_energy_j": float(mine["energy_j"].mean()),
            "asserted_rate": float((mine["subgoals"] > 0).mean()),
            "two_subgoals_rate": float((mine["subgoals"] >= 2).mean()),
            "relaxed_rate": float((mine["relaxations"] > 0).mean()),
            "failures": ", ".join(f"{cause} {count}" for cause, count in causes.items()),
        })
    return pd.DataFrame(rows)


def _report(ctx: RunContext, s: ExecutionScenario, per_mode: pd.DataFrame, comparisons: list[ModeComparison], results) -> None:
    metrics: dict[str, float] = {"eval/n_episodes": float(per_mode["n"].max())}
    for row in per_mode.itertuples():
        for figure in ("success_rate", "mean_duration_s", "mean_energy_j", "asserted_rate", "two_subgoals_rate", "relaxed_rate"):
            metrics[f"eval/{row.mode}.{figure}"] = getattr(row, figure)
    for comparison in comparisons:
        metrics.update(comparison.as_metrics())
    walls = [r.refine_wall_s for _, _, o in results for r in o.steps if r.refine_wall_s > 0]
    if walls:
        metrics["eval/refine_wall_median_s"] = float(np.median(walls))
        metrics["eval/refine_wall_p95_s"] = float(np.percentile(walls, 95))
    ctx.tracker.log_metrics(metrics)
    ctx.tracker.log_table(per_mode, "tables/modes.csv")
    table_iii = pd.DataFrame([_table_iii_row(ctx.scenario, c, s.paper) for c in comparisons])
    ctx.tracker.log_table(table_iii, "tables/table_III.csv")
    with pd.option_context("display.width", 200, "display.max_columns", 30):
        print(f"\nExecution modes ({ctx.scenario}, simulated, {int(per_mode['n'].max())} episodes):\n{per_mode.to_string(index=False)}")
        print(f"\nTable III ({ctx.scenario}, simulated; paired: episodes both modes succeeded; all: a failure costs "
              f"its time + {s.retry_penalty_s:g} s):\n{table_iii.to_string(index=False)}")
    if walls:
        print(f"refinement wall time per optimisation: median {1000 * metrics['eval/refine_wall_median_s']:.1f} ms, "
              f"p95 {1000 * metrics['eval/refine_wall_p95_s']:.1f} ms")


def _table_iii_row(scenario: str, c: ModeComparison, paper: dict) -> dict[str, object]:
    return {
        "scenario": scenario,
        "modes": f"{c.baseline} -> {c.mode}",
        "n": c.n,
        "success_b_pct": round(100 * c.success_baseline, 1),
        "success_m_pct": round(100 * c.success_mode, 1),
        "mcnemar_p": round(c.mcnemar_p, 4),
        "n_paired": c.n_paired,
        "t_b_s": round(c.t_baseline_s, 2),
        "t_m_s": round(c.t_mode_s, 2),
        "improvement_pct": round(100 * c.improvement, 2),
        "p": float(f"{c.p_value:.3g}"),
        "all_t_b_s": round(c.all_t_baseline_s, 2),
        "all_t_m_s": round(c.all_t_mode_s, 2),
        "all_improvement_pct": round(100 * c.all_improvement, 2),
        "all_p": float(f"{c.all_p_value:.3g}"),
        "e_b_j": round(c.e_baseline_j, 1),
        "e_m_j": round(c.e_mode_j, 1),
        "energy_saving_pct": round(100 * c.energy_saving, 2),
        "energy_p": float(f"{c.energy_p_value:.3g}"),
        "paper": ", ".join(f"{k} {v}" for k, v in paper.items()),
    }


def _oracle(ctx: RunContext, s: ExecutionScenario, setups: Mapping[int, ExecutionSetup], tasks: Sequence[EpisodeTask],
            table: pd.DataFrame) -> None:
    """The oracle's time per episode, and the share of its gain that ``oracle.like`` achieves
    (``setups``: each episode's setup, whose models refine the oracle's asserted subgoals);
    the same for the oracle within ``like``'s risk policy (``oracle.admitted_points`` and
    ``oracle.as_unrelaxed_as_own``)."""
    points = s.oracle.points_per_parameter
    unknown = sorted(set(points) - set(tasks[0].plan.free_names)) if isinstance(points, Mapping) else []
    if unknown:
        raise ConfigError(f"scenario.oracle.points_per_parameter names {unknown}, not free parameters of the task "
                          f"({list(tasks[0].plan.free_names)})")
    grid = grid_jobs(tasks, points, s.oracle.selection_streams)
    own = own_choice_jobs(tasks, table, s.oracle.like, s.oracle.selection_streams)
    searched = run_with_setups(setups, grid + own, ctx.executor, "oracle (grid in simulation)", ctx.show_progress)
    unrelaxed = as_unrelaxed_as_own(grid, searched[: len(grid)], table, s.oracle.like)
    admitted = [ok and calm for ok, calm in zip(_admitted(ctx, setups, tasks, grid), unrelaxed)] + [True] * len(own)
    n_admitted = sum(admitted[: len(grid)])
    kept = [(job, result) for job, result, ok in zip(grid + own, searched, admitted) if ok]
    choices = {"": chosen_jobs(tasks, grid, searched[: len(grid)]),
               "policy_": chosen_jobs(tasks, [job for job, _ in kept], [result for _, result in kept])}
    unique = list({point_key(job): job for jobs in choices.values() for job in jobs}.values())
    ran = run_with_setups(setups, unique, ctx.executor, "oracle (its choices, episode noise)", False)
    executed = {point_key(job): outcome for job, (_, _, outcome) in zip(unique, ran, strict=True)}
    wide = table.pivot(index="episode", columns="mode", values=["duration_s", "success"])
    rows = []
    for i, task in enumerate(tasks):
        e = task.episode
        done = bool(wide["success"][s.baseline][e]) and bool(wide["success"][s.oracle.like][e])
        row = {"episode": e, "t_b_s": wide["duration_s"][s.baseline][e], "t_m_s": wide["duration_s"][s.oracle.like][e],
               "both_succeeded": done}
        for prefix, jobs in choices.items():
            outcome = executed[point_key(jobs[i])]
            row |= {f"t_{prefix}oracle_s": outcome.duration_s, f"{prefix}oracle_succeeded": outcome.success,
                    **{f"{prefix}oracle.{k}": v for k, v in outcome.free_values.items()}}
        rows.append(row)
    oracle = pd.DataFrame(rows)
    ctx.tracker.log_table(oracle, "tables/oracle.csv")
    print(f"oracle ({points} points per free parameter, chosen on {s.oracle.selection_streams} independent noise "
          f"streams, {s.oracle.like}'s assertion and checks; within its risk policy: {n_admitted} of {len(grid)} "
          f"grid executions admitted at the first step and relaxing its checks no more often than {s.oracle.like}'s own "
          f"first decision ({len(grid) - sum(unrelaxed)} relaxed more), and {s.oracle.like}'s own choice):")
    for prefix, label in (("", "oracle"), ("policy_", "oracle within the policy")):
        used = oracle[oracle["both_succeeded"] & oracle[f"{prefix}oracle_succeeded"]]
        share = oracle_share(used["t_b_s"], used["t_m_s"], used[f"t_{prefix}oracle_s"],
                             np.random.default_rng([ctx.seed, 11]), s.oracle.bootstrap_samples)
        ctx.tracker.log_metrics({f"oracle/{prefix}n_used": share.n,
                                 f"oracle/{prefix}success_rate": float(oracle[f"{prefix}oracle_succeeded"].mean()),
                                 f"oracle/{prefix}mean_t_oracle_s": share.t_oracle_s, f"oracle/{prefix}share_of_gain": share.share,
                                 f"oracle/{prefix}share_low": share.low, f"oracle/{prefix}share_high": share.high})
        print(f"  {label} succeeded in {int(oracle[f'{prefix}oracle_succeeded'].sum())} of {len(oracle)} episodes; over "
              f"the {share.n} where {s.baseline}, {s.oracle.like} and it succeeded: t_b {share.t_baseline_s:.2f} s, "
              f"t_m {share.t_mode_s:.2f} s, {label} {share.t_oracle_s:.2f} s; {s.oracle.like} achieves "
              f"{100 * share.share:.0f} % of its gain (95 % bootstrap interval {100 * share.low:.0f}-{100 * share.high:.0f} %)")
    ctx.tracker.log_metrics({"oracle/n_episodes": len(oracle), "oracle/policy_admitted_executions": n_admitted})
    if s.oracle.confirm_streams:
        _confirm(ctx, s, setups, tasks, choices[""])


def _confirm(ctx: RunContext, s: ExecutionScenario, setups: Mapping[int, ExecutionSetup], tasks: Sequence[EpisodeTask],
             chosen: Sequence[EpisodeJob]) -> None:
    """The oracle's choice (``chosen``), the baseline and ``oracle.like`` on ``oracle.confirm_streams``
    noise streams that chose nothing: per episode their success rates, mean times and mean
    all-episodes costs (``tables/oracle_confirmed.csv``), and the share of the oracle's gain in
    mean all-episodes cost that ``like`` reaches: a gain bought with risk counts its failures."""
    first = s.oracle.selection_streams + 1
    jobs = confirm_jobs(tasks, chosen, (s.baseline, s.oracle.like), range(first, first + s.oracle.confirm_streams))
    results = run_with_setups(setups, [job for _, job in jobs], ctx.executor, "oracle (its choice on more noise)",
                              ctx.show_progress)
    table = confirmed(jobs, results, s.retry_penalty_s)
    ctx.tracker.log_table(table, "tables/oracle_confirmed.csv")
    cost = table.pivot(index="episode", columns="who", values="mean_cost_s")
    share = oracle_share(cost[s.baseline], cost[s.oracle.like], cost[ORACLE_MODE], np.random.default_rng([ctx.seed, 13]),
                         s.oracle.bootstrap_samples)
    rates = table.groupby("who")["success_rate"].mean()
    ctx.tracker.log_metrics({"oracle/confirmed_share_of_gain": share.share, "oracle/confirmed_share_low": share.low,
                             "oracle/confirmed_share_high": share.high,
                             **{f"oracle/confirmed_success_rate.{who}": float(rate) for who, rate in rates.items()}})
    print(f"  on {s.oracle.confirm_streams} more noise streams per episode (mean all-episodes cost, a failure + "
          f"{s.retry_penalty_s:g} s): success " + ", ".join(f"{who} {100 * rate:.1f} %" for who, rate in rates.items())
          + f"; {s.baseline} {share.t_baseline_s:.2f} s, {s.oracle.like} {share.t_mode_s:.2f} s, oracle "
          f"{share.t_oracle_s:.2f} s; {s.oracle.like} achieves {100 * share.share:.0f} % of its gain (95 % bootstrap "
          f"interval {100 * share.low:.0f}-{100 * share.high:.0f} %)")


def _admitted(ctx: RunContext, setups: Mapping[int, ExecutionSetup], tasks: Sequence[EpisodeTask],
              grid: Sequence[EpisodeJob]) -> list[bool]:
    """Per grid job, whether the oracle's mode could choose its point (``admitted_points``;
    greedy's reference choice seeded by ``(seed, 12, episode)``)."""
    points: dict[int, dict[tuple, Mapping[str, float]]] = {}
    for job in grid:  # each point once, whatever the streams it runs on
        points.setdefault(job.episode, {})[point_key(job)] = job.pinned
    admitted = {}
    for task in tasks:
        setup, keys = setups[task.episode], list(points[task.episode])
        mask = admitted_points(task, list(points[task.episode].values()), setup.modes[ORACLE_MODE],
                               setup.predictors_of(ORACLE_MODE), instantiate(dict(setup.optimizer), _convert_="all"),
                               np.random.default_rng([ctx.seed, 12, task.episode]))
        admitted |= dict(zip(keys, map(bool, mask)))
    return [admitted[point_key(job)] for job in grid]


def _figures(ctx: RunContext, s: ExecutionScenario, setups: Mapping[int, ExecutionSetup], tasks: Sequence[EpisodeTask],
             jobs: Sequence[EpisodeJob], table: pd.DataFrame, results) -> None:
    """Trajectories of a few episodes (their jobs run again, recording; seeded, so the same
    executions), Fig. 11 for episodes with asserted subgoals, Fig. 9 for the first episode;
    ``figures.trajectories: 0`` leaves out the trajectory figures."""
    if s.figures.trajectories and tasks:
        _trajectory_figures(ctx, s, setups, tasks, jobs, table)
    vary = s.figures.search_space_parameter
    if vary and tasks:
        chosen = {m: dict(o.free_values) for e, m, o in results if e == tasks[0].episode}
        figure = execution_plots.search_space_figure(tasks[0].plan, setups[tasks[0].episode].predictors, vary, chosen)
        _log_figure(ctx, figure, f"figures/search_space_{vary}.png")


def _trajectory_figures(ctx: RunContext, s: ExecutionScenario, setups: Mapping[int, ExecutionSetup],
                        tasks: Sequence[EpisodeTask], jobs: Sequence[EpisodeJob], table: pd.DataFrame) -> None:
    """The first ``figures.trajectories`` episodes' executions (Fig. 12 for letters, else top
    down) and Fig. 11 for those of them with asserted subgoals."""
    modes = list(s.modes)
    n = s.figures.trajectories
    shown = [t.episode for t in tasks[:n]]
    recorded = _rerun(ctx, setups, [j for j in jobs if j.episode in shown])
    if s.task.letters is not None:
        figure = execution_plots.letters_figure(recorded, [t.plan for t in tasks[:n]], modes)
        _log_figure(ctx, figure, "figures/letters_joint_space.png")
        return
    _log_figure(ctx, execution_plots.top_down_figure(recorded, modes), "figures/trajectories_top_down.png")
    asserted = execution_plots.shown_asserted(table, n)
    if asserted:
        again = _rerun(ctx, setups, [j for j in jobs if j.episode in asserted])
        figure = execution_plots.top_down_figure(again, modes, "asserted subgoals (arrows: the pose the leg drives to), ball (orange)")
        _log_figure(ctx, figure, "figures/asserted_subgoals.png")


def _rerun(ctx: RunContext, setups: Mapping[int, ExecutionSetup], jobs: Sequence[EpisodeJob]):
    """The jobs executed again with their episodes' setups, recording trajectories (seeded:
    the same executions)."""
    return run_with_setups(setups, jobs, ctx.executor, "figures", False, record_trajectory=True)


def _log_figure(ctx: RunContext, figure, path: str) -> None:
    ctx.tracker.log_figure(figure, path)
    execution_plots.close(figure)
