"""Scenario of subgoal assertion (paper Sec. V, Fig. 11): random ball approaches executed
with and without assertion on the same episodes; the failure model decides when a subgoal is
asserted, subgoal refinement where it lies."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np
import pandas as pd
from hydra.utils import get_class, instantiate

from hri_pipeline.pipeline import assertion_plots
from hri_pipeline.pipeline.assertion import LegAssertion, SubgoalSpec, assert_subgoals
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.evaluation import EpisodeJob, ExecutionSetup, outcomes_table, run_parallel
from hri_pipeline.pipeline.failure_models import TrainedClassifier, ensure_failure_model
from hri_pipeline.pipeline.collection import draw_episodes
from hri_pipeline.pipeline.refinement import AllChecks, has_valid_choice
from hri_pipeline.pipeline.scenarios.refinement import predictors_for
from hri_pipeline.planning import InstantiatedPlan, InstantiatedStep, StepParameter


def bound_plan(skill: str, params: dict[str, float], order: Sequence[str]) -> InstantiatedPlan:
    """A one-step plan with every parameter bound."""
    step = InstantiatedStep(0, skill, skill, ("start", "goal"), tuple(StepParameter(p, value=params[p]) for p in order))
    return InstantiatedPlan((step,), ())


def subgoal_spec(s: dict) -> SubgoalSpec:
    """A ``SubgoalSpec`` from a scenario's ``subgoal`` (or ``leg_subgoal``) settings."""
    return SubgoalSpec(str(s["skill"]), tuple(s["goal_parameters"]), tuple(s["start_parameters"]),
                       {k: tuple(map(float, v)) for k, v in s["ranges"].items()}, dict(s.get("context") or {}),
                       dict(s.get("aligned") or {}),
                       {k: (str(v[0]), float(v[1])) for k, v in (s.get("near") or {}).items()})


def run(ctx: RunContext, stages: Sequence[str]) -> None:
    s = ctx.scenario_settings
    action = ctx.action(str(s["action"]))
    failure = _trained_failure_model(ctx, action.name, "failure")
    leg_name = s["subgoal"].get("failure_model")  # the leg to the subgoal must succeed too
    leg = _trained_failure_model(ctx, str(leg_name), "leg_failure") if leg_name else None
    practised = s.get("approach_from_subgoal")  # a model of the approach learned at subgoal-like starts
    at_subgoal = _trained_failure_model(ctx, str(practised["failure_model"]), "subgoal_approach_failure") if practised else None
    if "evaluate" not in stages:
        return
    spec = subgoal_spec(s["subgoal"])
    skill_class = get_class(action.collection.skill["_target_"])
    subgoal_params = get_class(ctx.action(spec.skill).collection.skill["_target_"]).parameter_names
    first = int(s.get("first_episode", 0))  # another block of episodes: a validation set
    ids = range(first, first + int(s["n_episodes"]))
    episodes = draw_episodes(action.collection, "eval", ids)
    decision = {action.name: failure.guard(s)}  # whether to assert: the random approaches' tree (Table II)
    validity = dict(decision)  # where the subgoal may lie: also the model learned at such starts
    if at_subgoal is not None:
        validity[action.name] = AllChecks((decision[action.name], at_subgoal.guard(practised)))
    if leg is not None:
        validity[spec.skill] = leg.guard({"laplace": s.get("laplace", False), **s["subgoal"]})
    predictors = predictors_for(ctx, sorted({action.name, spec.skill}))
    leg_assertion = _leg_assertions(ctx, predictors, validity)
    jobs, asserted, n_subgoals = [], {}, {}
    for i, params in zip(ids, episodes):
        plain = bound_plan(action.name, params, skill_class.parameter_names)
        plan, failing = assert_subgoals(plain, decision, spec, subgoal_params, leg=leg_assertion(i))
        asserted[i] = bool(failing)
        n_subgoals[i] = len(plan.steps) - len(plain.steps)
        setup = (action.name, params)
        jobs.append(EpisodeJob(i, plain, "baseline", {}, setup))  # the plain approach, no free parameters
        jobs.append(EpisodeJob(i, plan, "refined", None, setup))  # asserted subgoals refined
    skills = sorted({action.name, spec.skill})
    execution = ExecutionSetup(
        world=ctx.world,
        skills={name: ctx.action(name).collection.skill for name in skills},
        optimizer=ctx.optimizer,
        predictors=predictors,
        validity=validity,
        seed=ctx.seed,
    )
    results = run_parallel(execution, jobs, ctx.executor, f"evaluate {ctx.scenario}", ctx.show_progress)
    names = {"baseline": "without_assertion", "refined": "with_assertion"}
    results = [(e, names[m], o) for e, m, o in results]
    table = outcomes_table(results)
    table["asserted"] = table["episode"].map(asserted)
    table["subgoals"] = table["episode"].map(n_subgoals).where(table["mode"] == "with_assertion", 0)
    wide = table.pivot(index="episode", columns="mode", values="success").astype(bool)
    durations = table.pivot(index="episode", columns="mode", values="duration_s")
    both = wide["without_assertion"] & wide["with_assertion"]
    summary = {
        "assertion/n_episodes": len(episodes),
        "assertion/predicted_fail_rate": float(np.mean(list(asserted.values()))),
        "assertion/success_without": float(wide["without_assertion"].mean()),
        "assertion/success_with": float(wide["with_assertion"].mean()),
        "assertion/two_subgoals_rate": float(np.mean([n >= 2 for n in n_subgoals.values()])),
        "assertion/relaxed_rate": float(table.loc[table["mode"] == "with_assertion", "relaxations"].gt(0).mean()),
        "assertion/success_with_when_asserted": float(wide["with_assertion"][wide.index.map(asserted).to_numpy(bool)].mean())
        if any(asserted.values()) else float("nan"),
        "assertion/mean_duration_without_s": float(durations["without_assertion"][wide["without_assertion"]].mean()),
        "assertion/mean_duration_with_s": float(durations["with_assertion"][wide["with_assertion"]].mean()),
        "assertion/mean_duration_both_succeeded_without_s": float(durations["without_assertion"][both].mean()),
        "assertion/mean_duration_both_succeeded_with_s": float(durations["with_assertion"][both].mean()),
    }
    ctx.tracker.log_metrics(summary)
    ctx.tracker.log_table(table, "tables/approaches.csv")
    report = pd.DataFrame([{"n": len(episodes), "predicted_fail_pct": round(100 * summary["assertion/predicted_fail_rate"], 1),
                            "success_without_pct": round(100 * summary["assertion/success_without"], 1),
                            "success_with_pct": round(100 * summary["assertion/success_with"], 1),
                            "failure_model_accuracy_pct": round(100 * failure.metrics["failure/accuracy"], 1),
                            "paper": s.get("paper", "")}])
    ctx.tracker.log_table(report, "tables/assertion.csv")
    print(f"\nSubgoal assertion ({ctx.scenario}, simulated):\n{report.to_string(index=False)}")
    shown = _shown_episodes(asserted, n_subgoals, int(s.get("figures", {}).get("n_approaches", 3)))
    shown_jobs = [j for j in jobs if j.mode == "refined" and j.episode in shown]
    recorded = run_parallel(execution, shown_jobs, ctx.executor, "figure rollouts", ctx.show_progress, record_trajectory=True)
    figure = assertion_plots.approaches_figure(recorded, shown_jobs, ctx.world)
    ctx.tracker.log_figure(figure, "figures/asserted_approaches.png")
    assertion_plots.close(figure)


def _shown_episodes(asserted: dict[int, bool], n_subgoals: dict[int, int], n: int) -> list[int]:
    """The first ``n`` asserted episodes, one of them with two subgoals if there is one."""
    first = [i for i, a in asserted.items() if a][:n]
    nested = [i for i, k in n_subgoals.items() if k >= 2]
    if nested and n > 0 and not set(nested) & set(first):
        first = first[: n - 1] + nested[:1]
    return first


def _leg_assertions(ctx: RunContext, predictors: dict, validity: dict) -> Callable[[int], LegAssertion | None]:
    """Episode -> the scenario's ``leg_subgoal``: one more subgoal where no subgoal lets the
    leg pass (its feasibility check draws from the episode's own generator); None without one."""
    s = ctx.scenario_settings.get("leg_subgoal")
    if not s:
        return lambda episode: None
    spec = subgoal_spec(s)
    parameters = get_class(ctx.action(spec.skill).collection.skill["_target_"]).parameter_names
    optimizer = instantiate(dict(ctx.optimizer), _convert_="all")  # stateless between minimisations

    def for_episode(episode: int) -> LegAssertion:
        rng = np.random.default_rng([ctx.seed, 9, episode])

        def feasible(plan: InstantiatedPlan, step: int) -> bool:
            return has_valid_choice(plan, predictors, step, optimizer, rng, validity)

        return LegAssertion(spec, parameters, feasible, int(s.get("max_extra", 1)))

    return for_episode


def _trained_failure_model(ctx: RunContext, action: str, prefix: str) -> TrainedClassifier:
    """The action's tracked (or newly trained) failure model, its held-out scores logged."""
    trained = ensure_failure_model(ctx, ctx.action(action))
    scores = {k: v for k, v in trained.metrics.items() if k.startswith("failure/")}
    ctx.tracker.log_metrics({k.replace("failure/", f"{prefix}/", 1): v for k, v in scores.items()})
    print(f"\nfailure model of {action}: {100 * scores['failure/accuracy']:.1f} % of "
          f"{int(trained.metrics['collect/n_test'])} held-out episodes correct "
          f"(observed fail rate {100 * scores['failure/observed_fail_rate']:.0f} %)")
    return trained
