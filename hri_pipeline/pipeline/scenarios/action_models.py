"""Scenario ``action_models``: collect experience, train duration models, report Table I."""

from __future__ import annotations

from typing import Sequence

import pandas as pd

from hri_pipeline.pipeline.action_models import TrainedModel, ensure_duration_model, is_active, obtain_dataset
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.failure_models import ensure_failure_model


def _selected_actions(ctx: RunContext) -> list[str]:
    names = ctx.scenario_settings.actions or [n for n, a in ctx.actions.items() if a.duration_model]
    for name in names:
        ctx.action(name)  # unknown action -> KeyError naming the robot's actions
    return list(names)


def _hours_minutes(seconds: float) -> str:
    minutes = int(round(seconds / 60.0))
    return f"{minutes // 60}:{minutes % 60:02d}"


def table_one(ctx: RunContext, models: Sequence[TrainedModel]) -> pd.DataFrame:
    """The paper's Table I rows for this robot, with the paper's figures beside ours."""
    paper = ctx.scenario_settings.paper.get(ctx.robot, {})
    rows = []
    for trained in models:
        m = trained.metrics
        reference = paper.get(trained.action)
        rows.append(
            {
                "robot": ctx.robot,
                "action": trained.action,
                "n": int(m["collect/n_train"]),
                "mean_duration_s": round(m["train/mean_duration_s"], 2),
                "collection_time_h_mm": _hours_minutes(m["collect/sim_time_s"]),
                "mae_s": round(m["train/mae_s"], 3),
                "relative_mae_pct": round(100 * m["train/relative_mae"], 2),
                "paper_n": reference.n if reference else None,
                "paper_mae_s": reference.mae_s if reference else None,
                "paper_relative_mae_pct": reference.relative_mae_pct if reference else None,
                "model_version": trained.version,
                "reused": trained.reused,
            }
        )
    return pd.DataFrame(rows)


def run(ctx: RunContext, stages: Sequence[str]) -> None:
    actions = _selected_actions(ctx)
    if "collect" in stages and "train" not in stages:
        for name in actions:
            spec = ctx.action(name)
            obtain_dataset(ctx, spec, "train", spec.n_train, active=is_active(ctx))
            obtain_dataset(ctx, spec, "test", spec.n_test)
    if "train" in stages or "report" in stages:
        models = [ensure_duration_model(ctx, ctx.action(name)) for name in actions]
        for trained in models:
            ctx.tracker.log_metrics(
                {f"train/{trained.action}.mae_s": trained.metrics["train/mae_s"],
                 f"train/{trained.action}.relative_mae": trained.metrics["train/relative_mae"]}
            )
        if "report" in stages:
            table = table_one(ctx, models)
            ctx.tracker.log_table(table, "tables/table_I.csv")
            print(f"\nTable I ({ctx.robot}, {ctx.robot_label}):")
            print(table.to_string(index=False))
        if ctx.scenario_settings.failure_models:
            _failure_models(ctx)


def _failure_models(ctx: RunContext) -> None:
    """Failure models of the robot's actions that have one (Table II style accuracy)."""
    rows = []
    for name, spec in ctx.actions.items():
        if spec.failure_model:
            trained = ensure_failure_model(ctx, spec)
            m = trained.metrics
            rows.append({"robot": ctx.robot, "action": name, "n_train": int(m["collect/n_train"]), "n_test": int(m["collect/n_test"]),
                         "observed_fail_pct": round(100 * m["failure/observed_fail_rate"], 1),
                         "accuracy_pct": round(100 * m["failure/accuracy"], 1),
                         "precision_fail": round(m["failure/precision_fail"], 3), "recall_fail": round(m["failure/recall_fail"], 3),
                         "model_version": trained.version, "reused": trained.reused})
    if rows:
        table = pd.DataFrame(rows)
        ctx.tracker.log_table(table, "tables/failure_models.csv")
        print(f"\nFailure models ({ctx.robot}, {ctx.robot_label}):\n{table.to_string(index=False)}")
