"""The tracking store is checked before any work: unreachable servers fail fast, a sqlite file
in a missing directory is refused, a fresh sqlite store survives concurrent first use, and runs
of killed processes are marked KILLED by the next run."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time

import mlflow
import pytest

from hri_pipeline.tracking import Tracker, TrackingConfigError, TrackingUnavailableError
from hri_pipeline.tracking import store
from hri_pipeline.tracking.store import sqlite_path
from tests.conftest import subprocess_env


def test_sqlite_paths():
    assert str(sqlite_path("sqlite:///mlflow.db")) == "mlflow.db"
    assert str(sqlite_path("sqlite:////abs/dir/x.db")) == "/abs/dir/x.db"
    assert sqlite_path("sqlite:///:memory:") is None and sqlite_path("http://host:5000") is None


def test_unreachable_server_fails_fast_naming_the_uri(tmp_path, monkeypatch):
    probes = []
    real_get = store.requests.get
    monkeypatch.setattr(store.requests, "get", lambda url, **kw: probes.append((url, kw)) or real_get(url, **kw))
    with pytest.raises(TrackingUnavailableError, match=r"tracking server http://127\.0\.0\.1:9 is not reachable"):
        Tracker("http://127.0.0.1:9", "test", str(tmp_path / "art"))
    # one bounded health probe, before MLflow (whose retries would take minutes) is touched
    assert probes == [("http://127.0.0.1:9/health", {"timeout": store.HEALTH_TIMEOUT_S})]


def test_sqlite_store_in_a_missing_directory_is_refused(tmp_path):
    missing = tmp_path / "nonexistent" / "dir"
    with pytest.raises(TrackingConfigError, match=f"directory {missing} does not exist"):
        Tracker(f"sqlite:///{missing / 'x.db'}", "test", str(tmp_path / "art"))
    assert not missing.parent.exists()


def test_experiment_is_typed_for_training_runs(tmp_path):
    tracker = Tracker(f"sqlite:///{tmp_path / 'mlflow.db'}", "typed", str(tmp_path / "art"))
    assert tracker.client.get_experiment_by_name("typed").tags["mlflow.experimentKind"] == "custom_model_development"


FIRST_USE = textwrap.dedent("""
    import sys
    from hri_pipeline.tracking import Tracker
    tracker = Tracker(sys.argv[1], "race", sys.argv[2])
    with tracker.run(f"run {sys.argv[3]}"):
        tracker.log_metrics({"m": float(sys.argv[3])}, step=1)
""")


def test_concurrent_first_use_of_a_fresh_sqlite_store(tmp_path):
    """MLflow migrates a fresh sqlite schema on first use; processes starting together must
    not race (alembic's 'Online migration expected to match one row', 'duplicate column')."""
    uri = f"sqlite:///{tmp_path / 'fresh.db'}"
    processes = [subprocess.Popen([sys.executable, "-c", FIRST_USE, uri, str(tmp_path / "art"), str(i)],
                                  stderr=subprocess.PIPE, text=True, env=subprocess_env()) for i in range(2)]
    errors = [p.communicate(timeout=180)[1] for p in processes]
    assert [p.returncode for p in processes] == [0] * 2, "\n".join(errors)
    client = mlflow.MlflowClient(uri)
    runs = client.search_runs([client.get_experiment_by_name("race").experiment_id])
    assert sorted(r.data.metrics["m"] for r in runs) == [0.0, 1.0]


HANGS_IN_A_RUN = textwrap.dedent("""
    import sys, time
    from hri_pipeline.tracking import Tracker
    tracker = Tracker(sys.argv[1], "stale", sys.argv[2])
    with tracker.run("doomed"):
        print("started", flush=True)
        time.sleep(600)
""")


def test_runs_of_killed_processes_are_marked_killed(tmp_path):
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    doomed = subprocess.Popen([sys.executable, "-c", HANGS_IN_A_RUN, uri, str(tmp_path / "art")],
                              stdout=subprocess.PIPE, text=True, env=subprocess_env())
    assert doomed.stdout.readline().strip() == "started"
    tracker = Tracker(uri, "stale", str(tmp_path / "art"))
    assert tracker.close_stale_runs() == []  # alive: left alone
    doomed.send_signal(signal.SIGKILL)
    doomed.wait(timeout=30)
    [run] = tracker.client.search_runs([tracker.client.get_experiment_by_name("stale").experiment_id])
    assert run.info.status == "RUNNING"
    assert tracker.close_stale_runs() == [run.info.run_id]
    assert tracker.client.get_run(run.info.run_id).info.status == "KILLED"
