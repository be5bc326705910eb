"""Scenario kind ``report``: the paper's tables over several seeds, in one report.

For every seed of ``report.seeds`` and every evaluation, the finished run of that
configuration and code is taken from MLflow, or the evaluation is run now
(``report.evaluations``). The rows are aggregated over the seeds (``report.table``) and
written, with the key figures of the first seed, to ``report.output_dir``/report.md; both are
logged as the report run's artifacts, and the table is printed. With ``report.readme`` the
report section of that Markdown file is replaced by the table.
"""

from __future__ import annotations

import re
import shutil
import tempfile
from pathlib import Path
from typing import Mapping, Sequence

import pandas as pd
from hydra.core.hydra_config import HydraConfig

from hri_pipeline.pipeline.code_fingerprint import package_hash
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.report.evaluations import EvaluationRun, inherited, obtain
from hri_pipeline.pipeline.report.markdown import report_markdown, splice_readme, table_markdown
from hri_pipeline.pipeline.report.table import RowFigures, report_rows
from hri_pipeline.pipeline.scenario_settings import ReportFigure, ReportScenario


def command_line_overrides() -> list[str]:
    """The overrides this process was started with, with its config search path (none outside
    a Hydra app)."""
    if not HydraConfig.initialized():
        return []
    overrides = HydraConfig.get().overrides
    return [o for o in overrides.hydra if o.startswith("hydra.searchpath=")] + list(overrides.task)


def collect_runs(ctx: RunContext, s: ReportScenario, inherit: Sequence[str]) -> dict[str, list[EvaluationRun]]:
    """Every evaluation's run for every seed, seed by seed (so a first complete seed comes early)."""
    runs: dict[str, list[EvaluationRun]] = {name: [] for name in s.evaluations}
    total = len(s.evaluations) * len(s.report.seeds)
    for i, (seed, name) in enumerate((seed, name) for seed in s.report.seeds for name in s.evaluations):
        print(f"report [{i + 1}/{total}]: {name}, seed {seed}", flush=True)
        run = obtain(ctx.tracker, name, s.evaluations[name], seed, inherit)
        print(f"report [{i + 1}/{total}]: {name}, seed {seed}: {'reused' if run.reused else 'ran'} run {run.run_id}", flush=True)
        runs[name].append(run)
    return runs


def copy_figures(ctx: RunContext, figures: Sequence[ReportFigure], runs: Mapping[str, Sequence[EvaluationRun]],
                 folder: Path) -> dict[str, str]:
    """Each figure from the first seed's run of its evaluation (or a run nested in it, or the run
    that trained a model one of them reused), copied into ``folder``; label -> file name."""
    out = {}
    for figure in figures:
        run_id = runs[figure.evaluation][0].run_id
        folder_of = figure.artifact.rpartition("/")[0]
        nested = [run_id, *(r.info.run_id for r in ctx.tracker.child_runs(run_id))]
        holders = nested + [r for h in nested for r in ctx.tracker.reused_model_runs(h) if r not in nested]
        holder = next((h for h in holders if figure.artifact in ctx.tracker.artifact_paths(h, folder_of)), None)
        if holder is None:
            raise ConfigError(f"report figure {figure.label!r}: no artifact {figure.artifact!r} in run {run_id} of "
                              f"{figure.evaluation}, its nested runs or the runs that trained the models they reused")
        name = re.sub(r"[^a-z0-9]+", "_", figure.label.lower()).strip("_") + Path(figure.artifact).suffix
        with tempfile.TemporaryDirectory() as scratch:
            shutil.copyfile(ctx.tracker.download_artifact(holder, figure.artifact, scratch), folder / name)
        out[figure.label] = name
    return out


def rows_frame(rows: Sequence[RowFigures]) -> pd.DataFrame:
    return pd.DataFrame([{
        "table": f.row.table, "row": f.row.label, "mean": f.mean, "low": f.interval[0], "high": f.interval[1],
        "values": list(f.values), "seeds": list(f.seeds), "n": list(f.n), "p": list(f.p), "paper": f.paper,
        "meets": f.meets,
    } for f in rows])


def run(ctx: RunContext, stages: Sequence[str]) -> None:
    s: ReportScenario = ctx.scenario_settings
    runs = collect_runs(ctx, s, inherited(command_line_overrides()))
    rows = report_rows(s.rows, runs)
    out = Path(s.report.output_dir)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    figures = copy_figures(ctx, s.figures, runs, out / "figures")
    (out / "report.md").write_text(report_markdown(rows, runs, s.report.seeds, package_hash(), figures))
    ctx.tracker.log_artifacts(out, "report")
    ctx.tracker.log_table(rows_frame(rows), "tables/report.csv")
    ctx.tracker.log_metrics({"report/n_rows": len(rows), "report/n_meeting_paper": sum(f.meets is True for f in rows),
                             "report/n_runs_reused": sum(r.reused for mine in runs.values() for r in mine)})
    table = table_markdown(rows)
    print(f"\nReport (seeds {list(s.report.seeds)}; {out / 'report.md'}):\n{table}")
    if s.report.readme:
        splice_readme(s.report.readme, table, s.report.seeds)
        print(f"replaced the report section of {s.report.readme}")
