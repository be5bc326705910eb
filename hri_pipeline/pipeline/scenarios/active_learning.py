"""Scenario ``active_learning``: random vs active experience collection, as learning curves.

Per action: the random test split (the same as Table I's), ``episodes`` random and ``episodes``
active training episodes, the run's learner trained on growing prefixes of each and scored on
that test set; the smallest n at which each strategy reaches the paper's relative MAE, and the
ratio active / random.
"""

from __future__ import annotations

from typing import Sequence

import pandas as pd
from hydra.utils import instantiate

from hri_pipeline.pipeline import plots
from hri_pipeline.pipeline.action_models import obtain_dataset
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.learning_curves import curve_grid, first_reaching, strategy_curves

STRATEGIES = ("random", "active")


def selected_actions(ctx: RunContext) -> list[str]:
    """The actions the scenario names for this robot, else those with a paper row."""
    settings = ctx.scenario_settings
    names = settings.actions.get(ctx.robot) or tuple(settings.paper.get(ctx.robot, {}))
    if not names:
        raise ConfigError(f"scenario.actions names no action of robot={ctx.robot} and scenario.paper has no row for it")
    for name in names:
        ctx.action(name)  # unknown action -> ConfigError naming the robot's actions
    return list(names)


def run(ctx: RunContext, stages: Sequence[str]) -> None:
    rows = [_compare(ctx, name, "report" in stages) for name in selected_actions(ctx)]
    if "report" in stages:
        table = pd.DataFrame(rows)
        ctx.tracker.log_table(table, "tables/active_learning.csv")
        print(f"\nActive vs random collection ({ctx.robot}, {ctx.robot_label}, seed {ctx.seed}): "
              "smallest n reaching the paper's relative MAE on the same test set")
        print(table.to_string(index=False))


def _compare(ctx: RunContext, name: str, report: bool) -> dict[str, object]:
    """Collect (or reuse) the action's test set and both training sets; with ``report`` also
    score, log and summarise the learning curves."""
    spec = ctx.action(name)
    n = ctx.scenario_settings.episodes or spec.n_train
    test, _ = obtain_dataset(ctx, spec, "test", spec.n_test)
    trains = {s: obtain_dataset(ctx, spec, "train", n, active=s == "active")[0] for s in STRATEGIES}
    if not report:
        return {}
    learner = instantiate(dict(ctx.learner), _convert_="all")
    features = instantiate(dict(spec.features), _convert_="all")
    curves = strategy_curves(learner, features, trains, test, curve_grid(n, ctx.scenario_settings.curve_step))
    mean_s = float(curves["mean_duration_s"].iloc[0])
    paper = ctx.scenario_settings.paper.get(ctx.robot, {}).get(name)
    target = paper.relative_mae_pct / 100 if paper else None
    reached = first_reaching(curves, target) if target is not None else {s: None for s in STRATEGIES}
    _log_curves(ctx, name, curves, mean_s, target)
    final = curves.groupby("strategy").last()["relative_mae"]
    ratio = reached["active"] / reached["random"] if reached["active"] and reached["random"] else None
    summary = {
        "robot": ctx.robot, "action": name, "seed": ctx.seed, "n_test": len(test), "test_mean_s": round(mean_s, 2),
        "target_pct": paper.relative_mae_pct if paper else None,
        "n_random": reached["random"], "n_active": reached["active"], "ratio": round(ratio, 3) if ratio else None,
        f"random_pct_at_{n}": round(100 * final["random"], 2), f"active_pct_at_{n}": round(100 * final["active"], 2),
    }
    ctx.tracker.log_metrics({f"active/{name}.{k}": float(v) for k, v in summary.items() if k in ("n_random", "n_active", "ratio") and v is not None})
    return summary


def _log_curves(ctx: RunContext, name: str, curves: pd.DataFrame, mean_s: float, target: float | None) -> None:
    """The curves as a CSV table, a figure and step-wise metrics ``curve/<action>.<strategy>``."""
    ctx.tracker.log_table(curves, f"tables/{name}_learning_curves.csv")
    series = {s: (c["n"].tolist(), c["mae_s"].tolist()) for s, c in curves.groupby("strategy", sort=False)}
    figure = plots.learning_curves_plot(series, mean_s, f"{ctx.robot} {name}: random vs active collection (seed {ctx.seed})",
                                        None if target is None else target * mean_s, log_x=False)
    ctx.tracker.log_figure(figure, f"figures/{name}_learning_curves.png")
    plots.close(figure)
    for n, at_n in curves.groupby("n"):
        ctx.tracker.log_metrics({f"curve/{name}.{row.strategy}.relative_mae": row.relative_mae for row in at_n.itertuples()}, step=int(n))
