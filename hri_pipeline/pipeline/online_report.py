"""Reporting online learning (``online``): one row per block of episodes (the duration models'
MAE on the steps the block executed, per skill, beside the initial models' on the same steps;
each mode's success rate; each mode's improvement over the baseline), as MLflow metrics over
the blocks (``online/<figure>`` with step = block), ``tables/online_blocks.csv``, the figure
``figures/online_error.png`` and a printed table."""

from __future__ import annotations

from typing import Sequence

import pandas as pd

from hri_pipeline.pipeline import execution_plots
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.online import BlockRecord
from hri_pipeline.pipeline.scenario_settings import ExecutionScenario


def block_row(record: BlockRecord) -> dict[str, object]:
    """One block's figures, flat (``mae_s.<skill>``, ``success.<mode>``, ``improvement.<mode>``, ...)."""
    row: dict[str, object] = {"block": record.block, "episodes": f"{record.episodes[0]}-{record.episodes[-1]}"}
    for skill, e in record.errors.items():
        row.update({f"n_steps.{skill}": e.n, f"mean_s.{skill}": e.mean_s, f"mae_s.{skill}": e.mae_s,
                    f"initial_mae_s.{skill}": e.initial_mae_s})
    row.update({f"success.{mode}": rate for mode, rate in record.success.items()})
    for c in record.comparisons:
        row.update({f"improvement.{c.mode}": c.improvement, f"n_paired.{c.mode}": c.n_paired,
                    f"all_improvement.{c.mode}": c.all_improvement})
    row.update({f"version.{action}": version for action, version in record.versions.items()})
    row.update({f"n_train_after.{action}": n for action, n in record.n_train.items()})
    return row


def blocks_table(records: Sequence[BlockRecord]) -> pd.DataFrame:
    return pd.DataFrame([block_row(r) for r in records])


def report_online(ctx: RunContext, s: ExecutionScenario, records: Sequence[BlockRecord]) -> pd.DataFrame:
    """Log the blocks' metrics, table and figure; print the table; return it."""
    table = blocks_table(records)
    for row in table.to_dict("records"):
        ctx.tracker.log_metrics({f"online/{k}": float(v) for k, v in row.items()
                                 if k not in ("block", "episodes") and not k.startswith("version.")}, step=int(row["block"]))
    ctx.tracker.log_table(table, "tables/online_blocks.csv")
    figure = execution_plots.online_error_figure(table, s.baseline, f"{ctx.robot} {ctx.scenario}: online refit after every block")
    ctx.tracker.log_figure(figure, "figures/online_error.png")
    execution_plots.close(figure)
    shown = table.copy()
    for column in shown.columns:
        if column.startswith(("improvement.", "all_improvement.", "success.")):
            shown[column] = (100 * shown[column]).round(1)
        elif column.startswith(("mae_s.", "initial_mae_s.", "mean_s.")):
            shown[column] = shown[column].round(3)
    shown = shown.rename(columns=lambda c: c.replace("improvement.", "improvement_pct.").replace("success.", "success_pct."))
    with pd.option_context("display.width", 250, "display.max_columns", 60):
        print(f"\nOnline learning ({ctx.scenario}, simulated, {len(records)} blocks of {s.online_settings.block_episodes} "
              f"episodes; the duration models refitted on the executed steps after every block; mae_s: the models the "
              f"block ran with, initial_mae_s: the first models, on the same steps):\n"
              f"{shown.drop(columns=[c for c in shown.columns if c.startswith('version.')]).T.to_string(header=False)}")
    return table
