"""After a ``--multirun``: one table of its jobs' headline metrics, with the overrides that
differ between them, read from MLflow (so it works for any launcher: basic, joblib, Ray).
A sweep over an objective weight also gets its measured Pareto front (``pareto``), printed and
logged with the table to a small "sweep summary" run tagged with the sweep."""

from __future__ import annotations

import sys
from typing import Any

import pandas as pd
from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from hri_pipeline.pipeline.run_identity import SWEEP_JOB_TAG, SWEEP_TAG, overrides_of

SUMMARY_TAG = "hri.sweep_summary"
"""Tags the summary run of a sweep (its directory), which is not one of the sweep's jobs."""
SHARED_TAGS = ("robot", "scenario", "seed")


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
        from hri_pipeline.pipeline import pareto  # imported here: matplotlib is slow to import in every job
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
            table = sweep_table(runs)
            print(table.to_string(index=False))
            front = pareto.front_table(runs)
            no_front = pareto.why_no_front(runs) if front is None else ""
            if no_front:
                print(f"\n{no_front}")
            elif front is not None:
                print(f"\nMeasured Pareto front (executed means per mode; time cost and energy saving paired "
                      f"with the baseline over the episodes both succeeded):\n{front.to_string(index=False)}")
        if front is not None:
            log_front(tracker, runs, sweep, table, front)


def log_front(tracker: Any, runs: list[Any], sweep: str, table: pd.DataFrame, front: pd.DataFrame) -> str:
    """Log the sweep's table, its Pareto table and figure to a new "sweep summary" run tagged
    with the sweep (and the robot, scenario and seed its jobs share); returns the run's id."""
    from hri_pipeline.pipeline import pareto

    shared = {k: v.pop() for k in SHARED_TAGS if len(v := {r.data.tags.get(k) for r in runs}) == 1 and None not in v}
    title = f"measured Pareto front: {shared.get('scenario', '')} ({shared.get('robot', '')}, seed {shared.get('seed', '-')})"
    with tracker.run("sweep summary", tags={SUMMARY_TAG: sweep, **shared}) as run_id:
        tracker.log_table(table, "tables/sweep.csv")
        tracker.log_table(front, "tables/pareto_front.csv")
        figure = pareto.front_figure(front, title)
        tracker.log_figure(figure, "figures/pareto_front.png")
        pareto.close(figure)
    print(f"Pareto front logged to run {run_id} (figures/pareto_front.png, tables/pareto_front.csv)")
    return run_id
