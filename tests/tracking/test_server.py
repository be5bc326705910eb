"""The pipeline against an MLflow tracking server over HTTP (started here on a loopback port):
runs, datasets, models, the registry and proxied artifacts live on the server, and a second
user with an empty data_dir reuses them."""

from __future__ import annotations

import socket
import subprocess
import sys
import time

import mlflow
import pytest
import requests

from hri_pipeline.pipeline.runner import main
from tests.conftest import compose_config, subprocess_env

pytestmark = pytest.mark.server


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    root = tmp_path_factory.mktemp("server")
    port = free_port()
    process = subprocess.Popen(
        [sys.executable, "-m", "mlflow", "server", "--host", "127.0.0.1", "--port", str(port), "--workers", "1",
         "--backend-store-uri", f"sqlite:///{root / 'server.db'}", "--serve-artifacts",
         "--artifacts-destination", str(root / "artifacts")],
        cwd=root, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=subprocess_env(),
    )
    uri = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail(f"mlflow server exited: {process.stderr.read()}")
        try:
            if requests.get(f"{uri}/health", timeout=2).status_code == 200:
                break
        except requests.RequestException:
            time.sleep(0.5)
    else:
        process.kill()
        pytest.fail("mlflow server did not answer /health within 120 s")
    yield uri, root
    process.terminate()
    try:
        process.wait(timeout=30)
    except subprocess.TimeoutExpired:
        process.kill()


def user_run(uri: str, home, capsys) -> list[str]:
    """A small Table I run of one user (own working files under ``home``) against ``uri``."""
    overrides = [f"tracking.tracking_uri={uri}", f"tracking.artifact_root={home / 'mlartifacts'}",
                 f"data_dir={home / 'data'}", "show_progress=false", "robot=powercube", "scenario=action_models",
                 "robot.actions.reach.n_train=12", "collection.chunk_size=6", "workers=1"]
    assert main(compose_config(overrides)) == 0
    out = capsys.readouterr().out
    return next(line for line in out.splitlines() if line.strip().startswith("powercube")).split()


def test_runs_models_and_artifacts_live_on_the_server_and_are_reused(server, tmp_path, capsys):
    uri, root = server
    first = user_run(uri, tmp_path / "alice", capsys)
    client = mlflow.MlflowClient(uri)
    experiment = client.get_experiment_by_name("hri_pipeline")
    assert experiment.artifact_location.startswith("mlflow-artifacts:")  # proxied by the server
    [version] = client.search_model_versions("name = 'powercube-reach-duration'")
    assert version.tags["hri.model_key"]
    assert list((root / "artifacts").rglob("model_rules.txt")) and list((root / "artifacts").rglob("reach_train.parquet"))
    assert not (tmp_path / "alice" / "mlartifacts").exists()  # nothing of it stored on the client

    second = user_run(uri, tmp_path / "bob", capsys)  # another user: an empty data_dir
    assert first[-1] == "False" and second[-1] == "True"  # trained once, then reused over HTTP
    assert first[:-1] == second[:-1]
    assert not list((tmp_path / "bob" / "data").rglob("*.parquet"))  # nothing collected again
    runs = client.search_runs([experiment.experiment_id], filter_string="tags.scenario = 'action_models'")
    assert len(runs) == 2 and {r.data.tags["robot"] for r in runs} == {"powercube"}
