"""The measured Pareto front of a weight sweep: non-dominated points, which runs and modes it is
drawn from, and the sweep summary that logs it (hand-made runs, no simulation)."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from hri_pipeline.pipeline import pareto
from hri_pipeline.pipeline.run_identity import OVERRIDES_TAG, SWEEP_JOB_TAG, SWEEP_TAG
from hri_pipeline.pipeline.sweep_summary import SUMMARY_TAG, SweepSummary, log_front

SCENARIO_PARAMS = {
    "scenario.baseline": "refined",
    "scenario.modes.baseline.objective.duration_s": "1.0",
    "scenario.modes.baseline.parameters": "fixed",
    "scenario.modes.refined.objective.duration_s": "1.0",
    "scenario.modes.refined.parameters": "refined",
    "scenario.modes.refined_energy.parameters": "refined",
    "scenario.objective.duration_s": "1.0",
}
# (weight, refined_energy: duration s, energy J, improvement, energy saving); refined: 4.0 s, 10 J
SWEEP = [("0", 4.0, 10.0, 0.0, 0.0), ("1", 4.05, 8.5, -0.0125, 0.15), ("5", 4.3, 8.6, -0.075, 0.14)]


def make_run(job: int, overrides: list[str], params: dict[str, str], metrics: dict[str, float], status: str = "FINISHED"):
    """An MLflow run as the sweep summary sees it."""
    tags = {OVERRIDES_TAG: json.dumps(overrides), SWEEP_TAG: "/sweep", SWEEP_JOB_TAG: str(job),
            "robot": "powercube", "scenario": "letters_energy", "seed": "0"}
    return SimpleNamespace(info=SimpleNamespace(status=status), data=SimpleNamespace(tags=tags, params=params, metrics=metrics))


def sweep_runs() -> list:
    runs = []
    for job, (weight, t, e, improvement, saving) in enumerate(SWEEP):
        metrics = {"eval/n_episodes": 26.0, "eval/refined.success_rate": 1.0, "eval/refined.mean_duration_s": 4.0,
                   "eval/refined.mean_energy_j": 10.0, "eval/baseline.mean_duration_s": 4.4,
                   "eval/baseline.mean_energy_j": 9.0, "eval/refined_energy.success_rate": 1.0,
                   "eval/refined_energy.mean_duration_s": t, "eval/refined_energy.mean_energy_j": e,
                   "compare/refined_energy.n_paired": 26.0, "compare/refined_energy.improvement": improvement,
                   "compare/refined_energy.p_value": 0.5, "compare/refined_energy.energy_saving": saving,
                   "compare/refined_energy.energy_p_value": 0.001}
        params = {**SCENARIO_PARAMS, "scenario.objective.energy_j": weight}
        runs.append(make_run(job, ["robot=powercube", f"scenario.objective.energy_j={weight}"], params, metrics))
    return runs


def test_non_dominated_points_of_a_hand_made_table():
    duration = [1.0, 2.0, 3.0, 4.0, 2.5, 1.0, 5.0]
    energy = [5.0, 3.0, 3.0, 1.0, 4.0, 5.0, 1.0]
    # (3, 3) is beaten by (2, 3); (2.5, 4) by (2, 3); (5, 1) by (4, 1); the two (1, 5) tie and stay
    assert pareto.non_dominated(duration, energy).tolist() == [True, True, False, True, False, True, False]


def test_the_weights_and_other_overrides_that_differ_are_swept():
    overrides = [{"seed": "0", "scenario.objective.energy_j": "0", "scenario.objective.duration_s": "1"},
                 {"seed": "1", "scenario.objective.energy_j": "2", "scenario.objective.duration_s": "1"}]
    assert pareto.swept(overrides) == (["scenario.objective.energy_j"], ["seed"])
    assert pareto.swept([{"seed": "0"}, {"seed": "1"}]) == ([], ["seed"])
    assert pareto.swept([{"+scenario.modes.e.objective.energy_j": "1"},
                         {"+scenario.modes.e.objective.energy_j": "2"}]) == (["scenario.modes.e.objective.energy_j"], [])


def test_a_scenario_weight_sweeps_the_modes_without_an_objective_of_their_own():
    assert pareto.swept_modes(SCENARIO_PARAMS, ["scenario.objective.energy_j"]) == ["refined_energy"]
    assert pareto.swept_modes(SCENARIO_PARAMS, ["scenario.modes.refined.objective.energy_j"]) == ["refined"]


def test_front_table_from_hand_made_runs():
    runs = sweep_runs() + [make_run(9, ["scenario.objective.energy_j=9"], {**SCENARIO_PARAMS}, {}, status="FAILED")]
    table = pareto.front_table(runs)
    assert list(table.columns) == list(pareto.COLUMNS)
    assert table["weights"].tolist() == ["duration only", "energy_j=0", "energy_j=1", "energy_j=5"]
    assert table["mode"].tolist() == ["refined", "refined_energy", "refined_energy", "refined_energy"]
    assert table["mean_duration_s"].tolist() == [4.0, 4.0, 4.05, 4.3]
    assert table["mean_energy_j"].tolist() == [10.0, 10.0, 8.5, 8.6]
    # the baseline and weight 0 tie (both on the front); weight 5 is slower and costlier than weight 1
    assert table["non_dominated"].tolist() == [True, True, True, False]
    assert table["time_cost_pct"].tolist() == pytest.approx([0.0, 0.0, 1.25, 7.5])
    assert table["energy_saving_pct"].tolist() == pytest.approx([0.0, 0.0, 15.0, 14.0])
    assert np.isnan(table["energy_p"][0]) and table["energy_p"][2] == 0.001


def test_no_front_when_the_sweep_varies_no_weight():
    runs = [make_run(j, [f"seed={j}"], dict(SCENARIO_PARAMS), {"eval/refined.mean_duration_s": 4.0}) for j in range(2)]
    assert pareto.front_table(runs) is None


def test_front_figure_marks_the_baseline_and_the_front():
    table = pareto.front_table(sweep_runs())
    figure = pareto.front_figure(table, "letters")
    [axis] = figure.axes
    points = [c.get_offsets()[0].tolist() for c in axis.collections]
    assert points == table[["mean_duration_s", "mean_energy_j"]].values.tolist()
    assert [t.get_text() for t in axis.texts] == ["refined (duration only)", "energy_j=0", "energy_j=1", "energy_j=5"]
    [front] = axis.lines
    assert front.get_xdata().tolist() == [4.0, 4.0, 4.05]  # the non-dominated points, by duration
    assert axis.get_xlabel() == "mean executed duration (s)" and axis.get_ylabel() == "mean executed energy (J)"
    pareto.close(figure)


class FakeTracker:
    """Records what a sweep summary logs."""

    def __init__(self) -> None:
        self.logged: dict[str, object] = {}
        self.tags: dict[str, str] = {}

    def run(self, name, tags=None, nested=False):
        self.name, self.tags = name, dict(tags or {})
        from contextlib import nullcontext

        return nullcontext("run-1")

    def log_table(self, table: pd.DataFrame, path: str) -> None:
        self.logged[path] = table

    def log_figure(self, figure, path: str) -> None:
        self.logged[path] = figure


def test_log_front_logs_table_and_figure_to_a_summary_run_tagged_with_the_sweep(capsys):
    runs = sweep_runs()
    tracker = FakeTracker()
    front = pareto.front_table(runs)
    assert log_front(tracker, runs, "/sweep", pd.DataFrame({"job": [0, 1, 2]}), front) == "run-1"
    assert tracker.name == "sweep summary"
    assert tracker.tags == {SUMMARY_TAG: "/sweep", "robot": "powercube", "scenario": "letters_energy", "seed": "0"}
    assert sorted(tracker.logged) == ["figures/pareto_front.png", "tables/pareto_front.csv", "tables/sweep.csv"]
    assert tracker.logged["tables/pareto_front.csv"] is front
    assert "run-1" in capsys.readouterr().out


def test_sweep_summary_prints_and_logs_the_front_of_tracked_runs(tmp_path, monkeypatch, capsys):
    """End to end through a real store: three weight jobs logged as a sweep's parent runs."""
    from hri_pipeline.tracking import Tracker

    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    uri, art = f"sqlite:///{tmp_path / 'mlflow.db'}", str(tmp_path / "art")
    tracker = Tracker(uri, "hri_pipeline", art)
    for run in sweep_runs():
        with tracker.run("powercube/letters_energy", tags={**run.data.tags, SWEEP_TAG: str(tmp_path / "sweep")}):
            tracker.log_params(run.data.params)
            tracker.log_metrics(run.data.metrics)
    config = OmegaConf.create({"hydra": {"sweep": {"dir": str(tmp_path / "sweep")}},
                               "tracking": {"tracking_uri": uri, "experiment": "hri_pipeline", "artifact_root": art}})
    SweepSummary().on_multirun_end(config)
    out = capsys.readouterr().out
    assert "Measured Pareto front" in out and "energy_j=5" in out
    [summary] = tracker.parent_runs({SUMMARY_TAG: str(tmp_path / "sweep")})
    assert sorted(tracker.artifact_paths(summary.info.run_id, "figures")) == ["figures/pareto_front.png"]
    assert "tables/pareto_front.csv" in tracker.artifact_paths(summary.info.run_id, "tables")
    assert len(tracker.parent_runs({SWEEP_TAG: str(tmp_path / "sweep")})) == 3  # the summary is no job of the sweep


def test_each_mode_logs_its_executed_mean_duration_and_energy_over_all_its_episodes():
    """What the front is drawn from (``eval/<mode>.mean_duration_s``, ``.mean_energy_j``)."""
    from hri_pipeline.pipeline.scenarios.execution import _mode_summary

    table = pd.DataFrame({"episode": [0, 1, 0, 1], "mode": ["refined", "refined", "refined_energy", "refined_energy"],
                          "duration_s": [4.0, 6.0, 5.0, 2.0], "energy_j": [1.0, 3.0, 0.5, 0.7],
                          "success": [True, True, True, False], "failure": ["", "", "", "timeout"],
                          "subgoals": [0, 0, 0, 0], "relaxations": [0, 0, 0, 0]})
    summary = _mode_summary(table, ["refined", "refined_energy"]).set_index("mode")
    assert summary["mean_duration_s"].tolist() == [5.0, 3.5]
    assert summary["mean_energy_j"].tolist() == pytest.approx([2.0, 0.6])
    assert summary["success_rate"].tolist() == [1.0, 0.5]


def test_no_front_when_the_sweep_varies_more_than_the_weights():
    runs = [make_run(j, [f"seed={j}", f"scenario.objective.energy_j={w}"], {**SCENARIO_PARAMS, "scenario.objective.energy_j": w},
                     {}) for j, w in enumerate(["0", "1"])]
    assert pareto.front_table(runs) is None
    assert "varies seed besides the weights scenario.objective.energy_j" in pareto.why_no_front(runs)
    assert pareto.why_no_front(sweep_runs()) == ""
