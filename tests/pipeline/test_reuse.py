"""Caches that know the code: a changed controller means fresh data, and the run says why;
``collection.reuse`` (auto | never | any) decides what a run may reuse."""

import mlflow
import pandas as pd
import pytest

from hri_pipeline.pipeline import code_fingerprint
from hri_pipeline.pipeline.runner import main
from tests.conftest import compose_config

CONTROLLER = "hri_pipeline.skills.pose_control"
SMALL_GOTO_POSE = [
    "robot=pioneer",
    "scenario=action_models",
    "scenario.actions=[goto_pose]",
    "scenario.failure_models=false",
    "robot.actions.goto_pose.n_train=8",
    "collection.chunk_size=4",
    "workers=1",
]


@pytest.fixture
def edit_controller(monkeypatch):
    """Pretend ``pose_control.py`` was edited: its source hash changes, nothing else does."""
    real = code_fingerprint.source_hash

    def edited(on: bool) -> None:
        fake = (lambda module: "edited" + real(module)[6:] if module == CONTROLLER else real(module)) if on else real
        monkeypatch.setattr(code_fingerprint, "source_hash", fake)

    return edited


def table_rows(tmp_path):
    """Table I of every action_models run in the test's store, oldest first."""
    client = mlflow.MlflowClient(f"sqlite:///{tmp_path / 'mlflow.db'}")
    runs = client.search_runs([client.get_experiment_by_name("hri_pipeline").experiment_id],
                              filter_string="tags.scenario = 'action_models'", order_by=["attributes.start_time ASC"])
    return [pd.read_csv(client.download_artifacts(r.info.run_id, "tables/table_I.csv", str(tmp_path / f"t{i}"))).iloc[0]
            for i, r in enumerate(runs)]


def run_and_capture(overrides, capsys):
    assert main(compose_config(overrides)) == 0
    return capsys.readouterr().err


def chunk_dirs(tmp_path):
    return sorted(p.name for p in (tmp_path / "data" / "goto_pose").iterdir())


def test_a_changed_controller_recollects_and_says_why_and_the_old_code_reuses(tmp_path, tracking_overrides, capsys, edit_controller):
    overrides = tracking_overrides + SMALL_GOTO_POSE
    first = run_and_capture(overrides, capsys)
    assert "code changed" not in first

    edit_controller(True)
    edited = run_and_capture(overrides, capsys)
    assert f"model pioneer-goto_pose-duration: code changed ({CONTROLLER}), training anew" in edited
    assert f"dataset goto_pose_train: code changed ({CONTROLLER}), collecting anew" in edited
    assert f"dataset goto_pose_test: code changed ({CONTROLLER}), collecting anew" in edited
    assert len(chunk_dirs(tmp_path)) == 2  # the new code's chunks are kept apart from the old

    edit_controller(False)
    unedited = run_and_capture(overrides, capsys)
    assert "code changed" not in unedited
    rows = table_rows(tmp_path)
    assert [bool(r["reused"]) for r in rows] == [False, False, True]
    assert rows[2]["model_version"] == rows[0]["model_version"] != rows[1]["model_version"]


def test_reuse_any_takes_other_code_with_a_warning_and_never_starts_afresh(tmp_path, tracking_overrides, capsys, edit_controller):
    overrides = tracking_overrides + SMALL_GOTO_POSE
    run_and_capture(overrides, capsys)

    edit_controller(True)
    anything = run_and_capture(overrides + ["collection.reuse=any"], capsys)
    assert (f"warning: model pioneer-goto_pose-duration: reusing it although its code differs ({CONTROLLER}), "
            "as collection.reuse=any") in anything
    assert len(chunk_dirs(tmp_path)) == 1  # nothing was collected

    edit_controller(False)
    never = run_and_capture(overrides + ["collection.reuse=never"], capsys)
    assert "model pioneer-goto_pose-duration: collection.reuse=never, training anew" in never
    assert "dataset goto_pose_train: collection.reuse=never, collecting anew" in never
    rows = table_rows(tmp_path)
    assert [bool(r["reused"]) for r in rows] == [False, True, False]
    assert rows[1]["model_version"] == rows[0]["model_version"] != rows[2]["model_version"]
    assert rows[2]["mae_s"] == rows[0]["mae_s"]  # the same code, collected again: the same data and model


@pytest.mark.parametrize("value", ["sometimes", "true"])
def test_a_bad_reuse_value_is_named_before_any_work(tracking_overrides, capsys, value):
    code = main(compose_config(tracking_overrides + SMALL_GOTO_POSE + [f"collection.reuse={value}"]))
    assert code == 2
    err = capsys.readouterr().err
    assert "collection.reuse must be one of ['auto', 'never', 'any']" in err and value in err.lower()
