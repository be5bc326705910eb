"""The report over seeds: aggregation, Markdown, the README section, and a small report run
end to end (its second run reuses every evaluation)."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap

import pytest
from scipy import stats

from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.report.evaluations import EvaluationRun, inherited
from hri_pipeline.pipeline.report.markdown import (
    BEGIN, END, TABLE_HEADER, readme_table, splice_readme, table_markdown,
)
from hri_pipeline.pipeline.report.table import report_rows, row_figures
from hri_pipeline.pipeline.scenario_settings import ReportRow, load_scenario
from tests.conftest import subprocess_env


def runs(values, params=None, **more):
    return [EvaluationRun("ev", seed, f"run{seed}", False, {"m": v, **{k: x[seed] for k, x in more.items()}},
                          dict(params or {})) for seed, v in enumerate(values)]


def row(**kw):
    return ReportRow(**{"table": "III", "label": "r", "evaluation": "ev", "metric": "m", **kw})


def test_a_row_is_the_mean_over_seeds_with_its_t_interval():
    f = row_figures(row(scale=100.0), runs([0.06, 0.07, 0.08]))
    assert f.values == pytest.approx((6.0, 7.0, 8.0))
    assert f.mean == pytest.approx(7.0)
    half = stats.t.ppf(0.975, 2) * 1.0 / math.sqrt(3)
    assert f.interval == pytest.approx((7.0 - half, 7.0 + half))
    assert math.isnan(row_figures(row(), runs([0.5])).interval[0])


def test_meeting_the_paper_depends_on_which_side_is_better():
    params = {"scenario.paper.improvement_pct": "6.6"}
    higher = row_figures(row(scale=100.0, paper="scenario.paper.improvement_pct"), runs([0.06, 0.08], params))
    assert higher.paper == 6.6 and higher.meets is True
    assert row_figures(row(scale=100.0, paper=7.5), runs([0.06, 0.08])).meets is False
    assert row_figures(row(paper=0.05, better="lower"), runs([0.04, 0.05])).meets is True
    assert row_figures(row(paper=0.05, better="none"), runs([0.04, 0.05])).meets is None


def test_n_and_p_come_from_metrics_or_params():
    f = row_figures(row(n="robot.actions.reach.n_train", p="pv"), runs([1.0, 2.0], {"robot.actions.reach.n_train": "1100"},
                                                                        pv=[0.01, 0.02]))
    assert f.n == (1100, 1100) and f.p == (0.01, 0.02)


def test_a_row_divided_by_another_evaluation_is_the_per_seed_ratio():
    from hri_pipeline.pipeline.scenario_settings import ReportDivisor

    proxy, simulated = runs([0.9, 1.2]), runs([0.3, 0.4])
    f = row_figures(row(divide_by=ReportDivisor("sim", "m")), proxy, simulated)
    assert f.values == pytest.approx((3.0, 3.0))


def test_a_missing_metric_or_param_is_an_error_naming_it():
    with pytest.raises(ConfigError, match="no metric 'nope'.*it has: m"):
        row_figures(row(metric="nope"), runs([1.0]))
    with pytest.raises(ConfigError, match="no param 'scenario.paper.x'"):
        row_figures(row(paper="scenario.paper.x"), runs([1.0]))


def test_the_table_has_the_report_header_and_marks_what_misses_the_paper():
    rows = report_rows([row(label="good", paper=1.0), row(label="bad", paper=9.0)], {"ev": runs([2.0, 3.0])})
    text = table_markdown(rows)
    assert text.splitlines()[0] == "| " + " | ".join(TABLE_HEADER) + " |"
    assert "| good |" in text and "| yes |" in text and "| **no** |" in text


def test_splicing_replaces_only_the_report_section(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{BEGIN}\nold table\n{END}\nafter\n")
    splice_readme(readme, table_markdown(report_rows([row()], {"ev": runs([1.0, 2.0])})), (0, 1))
    text = readme.read_text()
    assert text.startswith("intro\n") and text.endswith(f"{END}\nafter\n") and "old table" not in text
    assert readme_table(readme)[0] == TABLE_HEADER and readme_table(readme)[1][:2] == ("III", "r")
    readme.write_text("no markers")
    with pytest.raises(ConfigError, match="needs one"):
        splice_readme(readme, "t", (0,))


def test_the_readme_results_are_the_paper_report_table():
    """README.md's report section holds what ``scenario=paper_report scenario.report.readme=README.md``
    writes: the report's header and one line per row of ``scenarios/paper_report.yaml``, in
    order, each with every cell (so a changed report must be regenerated into the README)."""
    from pathlib import Path

    from omegaconf import OmegaConf

    from tests.conftest import compose_config

    table = readme_table(Path(__file__).resolve().parents[2] / "README.md")
    s = load_scenario(OmegaConf.to_container(compose_config(["scenario=paper_report"]).scenario, resolve=True))
    assert table[0] == TABLE_HEADER
    assert [line[:2] for line in table[1:]] == [(r.table, r.label) for r in s.rows]
    assert all(len(line) == len(TABLE_HEADER) for line in table[1:])
    assert all(line[2] and line[3] for line in table[1:])  # every row has its figures


def test_evaluations_inherit_where_results_go_but_not_what_the_report_chooses():
    given = ["scenario=paper_report", "scenario.report.seeds=[0]", "seed=3", "robot=b21", "workers=1",
             "tracking.tracking_uri=sqlite:///x.db", "hydra.searchpath=[file:///l]", "+stages=[report]"]
    assert inherited(given) == ["workers=1", "tracking.tracking_uri=sqlite:///x.db", "hydra.searchpath=[file:///l]"]


def test_the_paper_report_names_known_evaluations_and_rejects_unknown_ones():
    from tests.conftest import compose_config
    from omegaconf import OmegaConf

    node = OmegaConf.to_container(compose_config(["scenario=paper_report"]).scenario, resolve=True)
    s = load_scenario(node)
    assert s.report.seeds == (0, 1, 2) and {r.table for r in s.rows} == {"I", "II", "III", "Sec. V"}
    node["rows"][0]["evaluation"] = "nowhere"
    with pytest.raises(ConfigError, match="rows\\[0\\].evaluation 'nowhere'"):
        load_scenario(node)


TINY = """\
name: tiny_report
kind: report
stages: [report]
report: {{seeds: [0, 1], output_dir: {out}}}
evaluations:
  reach: {{robot: powercube, scenario: action_models, overrides: [robot.actions.reach.n_train=40, ++robot.actions.reach.n_test=20]}}
rows:
  - {{table: I, label: reach MAE, evaluation: reach, metric: train/reach.relative_mae, scale: 100, unit: " %", paper: scenario.paper.powercube.reach.relative_mae_pct, better: lower, n: robot.actions.reach.n_train}}
figures:
  - {{label: "Fig. 5", evaluation: reach, artifact: figures/reach_learning_curve.png}}
"""


def test_a_report_runs_its_evaluations_once_and_reuses_them_the_second_time(tmp_path, tracking_overrides):
    (tmp_path / "sp" / "scenario").mkdir(parents=True)
    (tmp_path / "sp" / "scenario" / "tiny_report.yaml").write_text(TINY.format(out=tmp_path / "out"))
    command = [sys.executable, "-m", "hri_pipeline", "scenario=tiny_report", f"hydra.searchpath=[file://{tmp_path / 'sp'}]",
               "workers=1", *tracking_overrides]
    first = subprocess.run(command, capture_output=True, text=True, env=subprocess_env(), cwd=tmp_path, timeout=900)
    assert first.returncode == 0, first.stderr[-3000:]
    assert first.stdout.count(": ran run ") == 2 and ": reused run " not in first.stdout
    report = (tmp_path / "out" / "report.md").read_text()
    assert "| I | reach MAE |" in report and "| 40 / 40 |" in report
    runs_section = report.split("## Runs")[1]
    assert runs_section.count(" | run now | ") == 2 and runs_section.count(" min |") == 2  # each run's wall time
    assert (tmp_path / "out" / "figures" / "fig_5.png").stat().st_size > 1000
    second = subprocess.run(command, capture_output=True, text=True, env=subprocess_env(), cwd=tmp_path, timeout=900)
    assert second.returncode == 0, second.stderr[-3000:]
    assert second.stdout.count(": reused run ") == 2 and "report: running" not in second.stdout
    assert (tmp_path / "out" / "report.md").read_text().split("## Runs")[0] == report.split("## Runs")[0]


def test_every_paper_report_evaluation_composes_and_has_the_params_its_rows_name():
    from omegaconf import OmegaConf

    from hri_pipeline.pipeline.context_builder import flatten
    from hri_pipeline.pipeline.report.evaluations import compose_config, evaluation_overrides
    from tests.conftest import compose_config as compose_report

    s = load_scenario(OmegaConf.to_container(compose_report(["scenario=paper_report"]).scenario, resolve=True))
    params = {name: flatten(compose_config(name, evaluation_overrides(e, 0, []))) for name, e in s.evaluations.items()}
    for name, e in s.evaluations.items():
        if e.scenario != "action_models" and e.scenario != "letters":
            assert params[name]["scenario.first_episode"] == 2000, name  # a block no development run used
    for r in s.rows:
        if isinstance(r.paper, str):
            assert r.paper in params[r.evaluation], (r.label, r.paper)
        if r.n and not r.n.startswith(("compare/", "oracle/", "eval/")):
            assert r.n in params[r.evaluation], (r.label, r.n)


def test_an_evaluation_override_that_does_not_apply_is_an_error_naming_the_evaluation():
    from hri_pipeline.pipeline.report.evaluations import compose_config

    with pytest.raises(ConfigError, match="report evaluation 'kitchen'.*scenario.no_such_key"):
        compose_config("kitchen", ["robot=b21", "scenario=kitchen_two_cups", "scenario.no_such_key=1"])
