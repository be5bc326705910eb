"""Runs as a lab runs them: concurrent runs on one store and one data_dir, a joblib sweep from an
empty store, and a user's own scenario joined through hydra.searchpath."""

from __future__ import annotations

import subprocess
import sys

import mlflow
import pandas as pd

from tests.conftest import subprocess_env

SMALL_REACH = ["robot=powercube", "scenario=action_models", "robot.actions.reach.n_train=12",
               "collection.chunk_size=3", "workers=1", "show_progress=false"]


def cli(*args: str, cwd) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "hri_pipeline", *args], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=subprocess_env())


def finish(*processes: subprocess.Popen, timeout: float = 400) -> list[str]:
    outputs = [p.communicate(timeout=timeout) for p in processes]
    for process, (out, err) in zip(processes, outputs):
        assert process.returncode == 0, f"exit {process.returncode}\n{out}\n{err}"
    return [out for out, _ in outputs]


def parent_runs(client: mlflow.MlflowClient) -> list:
    experiment = client.get_experiment_by_name("hri_pipeline")
    runs = client.search_runs([experiment.experiment_id], order_by=["attributes.start_time ASC"])
    return [r for r in runs if "mlflow.parentRunId" not in r.data.tags]


def test_two_concurrent_runs_share_one_store_and_data_dir(tmp_path):
    """Both collect the same chunks at once (written atomically), then both need the same model:
    it is trained and registered once, the other run reuses it."""
    collect_only = [*SMALL_REACH, "stages=[collect]"]
    finish(cli(*collect_only, cwd=tmp_path), cli(*collect_only, cwd=tmp_path))
    client = mlflow.MlflowClient(f"sqlite:///{tmp_path / 'mlflow.db'}")
    datasets = []
    for run in parent_runs(client):
        path = client.download_artifacts(run.info.run_id, "datasets/reach_train.parquet", str(tmp_path / run.info.run_id))
        datasets.append(pd.read_parquet(path))
    assert len(datasets) == 2 and datasets[0]["episode"].tolist() == list(range(12))
    pd.testing.assert_frame_equal(datasets[0], datasets[1])
    chunks = sorted((tmp_path / "data" / "reach").rglob("train/chunk_*.parquet"))
    assert len(chunks) == 4 and all(len(pd.read_parquet(c)) == 3 for c in chunks)
    assert not list((tmp_path / "data").rglob("*.tmp*"))  # no half-written chunk left behind

    first, second = finish(cli(*SMALL_REACH, cwd=tmp_path), cli(*SMALL_REACH, cwd=tmp_path))
    assert len(client.search_model_versions("name = 'powercube-reach-duration'")) == 1
    rows = [next(line for line in out.splitlines() if line.strip().startswith("powercube")).split() for out in (first, second)]
    assert rows[0][:6] == rows[1][:6]  # the same model's Table I row
    assert sorted(row[-1] for row in rows) == ["False", "True"]  # trained once, reused once


def test_joblib_sweep_from_an_empty_store(tmp_path):
    """Both jobs of a joblib --multirun start on a fresh sqlite store at once; both finish, log
    their runs with the sweep's tag, and the summary shows them side by side."""
    [out] = finish(cli("--multirun", "hydra/launcher=joblib", *SMALL_REACH, "seed=0,1",
                       f"hydra.sweep.dir={tmp_path / 'sweep'}", cwd=tmp_path))
    client = mlflow.MlflowClient(f"sqlite:///{tmp_path / 'mlflow.db'}")
    runs = parent_runs(client)
    assert sorted(r.data.tags["seed"] for r in runs) == ["0", "1"]
    assert {r.info.status for r in runs} == {"FINISHED"}
    assert {r.data.tags["hri.sweep"] for r in runs} == {str(tmp_path / "sweep")}
    summary = out[out.index("Sweep "):].splitlines()
    assert "2 runs" in summary[0]
    header = summary[1].split()
    assert header[:3] == ["job", "seed", "status"] and "train/reach.mae_s" in header
    assert [line.split()[:3] for line in summary[2:4]] == [["0", "0", "FINISHED"], ["1", "1", "FINISHED"]]


USER_SCENARIO = """# a user's own scenario: the soccer plan, with the user's own PDDL problem
defaults:
  - soccer_approach_dribble
  - _self_
name: my_soccer
task:
  pddl:
    problem: {problem}
"""

def test_user_scenario_outside_the_repo_joins_through_the_searchpath(tmp_path):
    from hri_pipeline.pipeline.planning_stage import project_path

    shipped = project_path("pddl/soccer/approach_dribble.pddl").read_text()
    problem = tmp_path / "my_problem.pddl"
    problem.write_text(shipped.replace("(problem approach-dribble)", "(problem my-dribble)"))
    (tmp_path / "my_conf" / "scenario").mkdir(parents=True)
    (tmp_path / "my_conf" / "scenario" / "my_soccer.yaml").write_text(USER_SCENARIO.format(problem=problem))
    [out] = finish(cli("robot=pioneer", "scenario=my_soccer", "stages=[plan]",
                       f"hydra.searchpath=[file://{tmp_path / 'my_conf'}]", cwd=tmp_path))
    assert "Causal links" in out and "(dribbleball pos2 pos3)" in out
    [run] = parent_runs(mlflow.MlflowClient(f"sqlite:///{tmp_path / 'mlflow.db'}"))
    assert run.data.tags["scenario"] == "my_soccer" and run.data.params["scenario.task.pddl.problem"] == str(problem)
