"""After a ``--multirun``: one table of its jobs' headline metrics, with the overrides that
differ between them, read from MLflow (so it works for any launcher: basic, joblib, Ray)."""

from __future__ import annotations

import sys
from typing import Any

import pandas as pd
from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from hri_pipeline.pipeline.run_identity import SWEEP_JOB_TAG, SWEEP_TAG, overrides_of


def sweep_table(runs: list[Any]) -> pd.DataFrame:
    """One row per job's parent run: job number, status, the differing overrides, headline metrics."""
    from hri_pipeline.tracking import headline_metrics

    overrides = [overrides_of(r.data.tags) for r in runs]
    keys = sorted({k for o in overrides for k in o})
    differing = [k for k in keys if len({o.get(k) for o in overrides}) > 1]
    rows = []
    for run, given in zip(runs, overrides):
        rows.append({
            "job": int(run.data.tags.get(SWEEP_JOB_TAG, -1)),
            **{k: given.get(k, "") for k in differing},
            "status": run.info.status,
            **headline_metrics(run.data.metrics),
        })
    table = pd.DataFrame(rows)
    return table.sort_values("job", ignore_index=True) if len(table) else table


class SweepSummary(Callback):
    """Hydra callback: prints the sweep's table when all its jobs have ended."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        from hri_pipeline.tracking import Tracker, TrackingError

        sweep = str(config.hydra.sweep.dir)
        tracking = config.tracking
        try:
            tracker = Tracker(str(tracking.tracking_uri), str(tracking.experiment), str(tracking.artifact_root))
            runs = tracker.parent_runs({SWEEP_TAG: sweep})
        except TrackingError as error:
            print(f"sweep summary unavailable: {error}", file=sys.stderr)
            return
        if not runs:
            print(f"\nSweep {sweep}: no job logged a run to {tracker.tracking_uri}")
            return
        with pd.option_context("display.width", 200, "display.max_columns", 50, "display.precision", 4):
            print(f"\nSweep {sweep} ({len(runs)} runs in {tracker.tracking_uri}, experiment {tracker.experiment!r}):")
            print(sweep_table(runs).to_string(index=False))
