"""A report row's figure over the seeds: the mean with its 95 % t-interval, each seed's value,
n and p, the paper's figure and whether the mean meets it."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
from scipy import stats

from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.report.evaluations import EvaluationRun
from hri_pipeline.pipeline.scenario_settings import ReportRow


@dataclass(frozen=True)
class RowFigures:
    """One row of the report over its seeds."""

    row: ReportRow
    seeds: tuple[int, ...]
    values: tuple[float, ...]
    n: tuple[int, ...]
    p: tuple[float, ...]
    paper: float | None

    @property
    def mean(self) -> float:
        return float(np.mean(self.values))

    @property
    def interval(self) -> tuple[float, float]:
        """The 95 % t-interval of the mean over the seeds (nan with one seed)."""
        if len(self.values) < 2:
            return math.nan, math.nan
        half = stats.t.ppf(0.975, len(self.values) - 1) * np.std(self.values, ddof=1) / math.sqrt(len(self.values))
        return self.mean - half, self.mean + half

    @property
    def meets(self) -> bool | None:
        """Whether the mean over the seeds is on the ``better`` side of the paper's figure
        (None: the paper has none)."""
        if self.paper is None or self.row.better == "none":
            return None
        return self.mean >= self.paper if self.row.better == "higher" else self.mean <= self.paper


def metric(run: EvaluationRun, name: str, row: ReportRow) -> float:
    if name not in run.metrics:
        known = ", ".join(sorted(run.metrics)) or "none"
        raise ConfigError(f"report row {row.label!r}: run {run.run_id} of {run.evaluation} (seed {run.seed}) has no "
                          f"metric {name!r} (it has: {known})")
    return float(run.metrics[name])


def count(run: EvaluationRun, name: str, row: ReportRow) -> float:
    """A row's n: a metric of the run, else one of its params."""
    if name in run.metrics or name not in run.params:
        return metric(run, name, row)
    return float(run.params[name])


def paper_figure(row: ReportRow, run: EvaluationRun) -> float | None:
    """The paper's figure: the row's number, or the named param of the evaluation's run."""
    if row.paper is None or isinstance(row.paper, float):
        return row.paper
    if row.paper not in run.params:
        raise ConfigError(f"report row {row.label!r}: run {run.run_id} of {run.evaluation} has no param {row.paper!r}")
    return float(run.params[row.paper])


def row_figures(row: ReportRow, runs: Sequence[EvaluationRun], divisors: Sequence[EvaluationRun] = ()) -> RowFigures:
    """The row over ``runs`` (one per seed, all of the row's evaluation), divided by the
    ``divisors`` (the same seeds' runs of ``row.divide_by``'s evaluation) if it has one."""
    values = [row.scale * metric(r, row.metric, row) for r in runs]
    if row.divide_by is not None:
        values = [v / metric(d, row.divide_by.metric, row) for v, d in zip(values, divisors, strict=True)]
    return RowFigures(
        row=row,
        seeds=tuple(r.seed for r in runs),
        values=tuple(values),
        n=tuple(int(count(r, row.n, row)) for r in runs) if row.n else (),
        p=tuple(metric(r, row.p, row) for r in runs) if row.p else (),
        paper=paper_figure(row, runs[0]),
    )


def report_rows(rows: Sequence[ReportRow], runs: Mapping[str, Sequence[EvaluationRun]]) -> list[RowFigures]:
    """Every row, over the runs of its evaluation."""
    return [row_figures(row, runs[row.evaluation], runs[row.divide_by.evaluation] if row.divide_by else ()) for row in rows]
