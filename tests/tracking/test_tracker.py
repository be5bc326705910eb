import numpy as np
import pandas as pd
from sklearn.tree import DecisionTreeRegressor

from hri_pipeline.tracking import Tracker, resolve_tracking_uri


def make_tracker(tmp_path):
    return Tracker(f"sqlite:///{tmp_path / 'mlflow.db'}", "test", str(tmp_path / "artifacts"))


def test_environment_uri_takes_precedence(monkeypatch):
    monkeypatch.setenv("MLFLOW_TRACKING_URI", "sqlite:///elsewhere.db")
    assert resolve_tracking_uri("sqlite:///mlflow.db") == "sqlite:///elsewhere.db"
    monkeypatch.delenv("MLFLOW_TRACKING_URI")
    assert resolve_tracking_uri("sqlite:///mlflow.db") == "sqlite:///mlflow.db"


def test_dataset_and_model_are_found_again_by_key(tmp_path):
    tracker = make_tracker(tmp_path)
    frame = pd.DataFrame({"a": np.arange(20.0), "duration_s": np.arange(20.0) * 2})
    model = DecisionTreeRegressor().fit(frame[["a"]], frame["duration_s"])
    with tracker.run("parent"):
        with tracker.run("child", nested=True):
            tracker.log_dataset(frame, "goto_pose_train", "key1", context="training", target="duration_s")
            tracker.log_metrics({"train/mae_s": 0.5})
            version = tracker.log_model(model, "robot-goto_pose-duration", "mkey", ["a"], "IF a > 1 THEN ...")
    pd.testing.assert_frame_equal(tracker.find_dataset("goto_pose_train", "key1"), frame)
    assert tracker.find_dataset("goto_pose_train", "other") is None
    loaded, found_version, metrics = tracker.find_model("robot-goto_pose-duration", "mkey")
    assert found_version == version and metrics["train/mae_s"] == 0.5
    np.testing.assert_allclose(loaded.predict(frame[["a"]]), model.predict(frame[["a"]]))
    assert tracker.find_model("robot-goto_pose-duration", "other") is None
    assert tracker.find_model("no-such-model", "mkey") is None
    assert not (tmp_path / "mlruns").exists()
    trainer = tracker.client.get_model_version("robot-goto_pose-duration", version).run_id
    with tracker.run("reuser") as reuser:  # a later run that reuses the model knows where it was trained
        tracker.find_model("robot-goto_pose-duration", "mkey")
    assert tracker.reused_model_runs(reuser) == [trainer]


def test_second_tracker_in_one_process_uses_its_own_uri(tmp_path):
    """MLflow exports the URI it was given as MLFLOW_TRACKING_URI; that must not leak into the
    next tracker of the same process (tests, multirun)."""
    first = Tracker(f"sqlite:///{tmp_path / 'a.db'}", "one", str(tmp_path / "art"))
    second = Tracker(f"sqlite:///{tmp_path / 'b.db'}", "two", str(tmp_path / "art"))
    assert first.tracking_uri.endswith("a.db") and second.tracking_uri.endswith("b.db")
