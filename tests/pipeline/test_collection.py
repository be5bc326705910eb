"""Collection on the real pybullet soccer world: determinism across workers, resume."""

import pandas as pd
import pytest

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.pipeline.collection import ChunkStore, CollectionSpec, collect

SAMPLER = {
    "x": {"low": -2.0, "high": 2.0},
    "y": {"low": -1.5, "high": 1.5},
    "phi": {"low": -3.14, "high": 3.14},
    "v": {"low": 0.0, "high": 0.4},
    "x_g": {"like": "x"},
    "y_g": {"like": "y"},
    "phi_g": {"like": "phi"},
    "v_g": {"low": 0.0, "high": 0.3},
}
SPEC = CollectionSpec(
    action="goto_pose",
    world={"_target_": "hri_pipeline.sim.soccer.SoccerWorld"},
    skill={"_target_": "hri_pipeline.skills.goto_pose.GotoPose", "timeout_s": 20.0},
    sampler=SAMPLER,
    seed=11,
    chunk_size=3,
)


def test_same_dataset_for_any_number_of_workers(tmp_path):
    one = collect(SPEC, "train", 9, tmp_path / "a", executor=LocalExecutor(1), show_progress=False)
    two = collect(SPEC, "train", 9, tmp_path / "b", executor=LocalExecutor(2), show_progress=False)
    assert len(one) == 9 and one["episode"].tolist() == list(range(9))
    pd.testing.assert_frame_equal(one, two)
    assert one["success"].mean() > 0.5 and (one["duration_s"] > 0).all()


def test_interrupted_collection_resumes_where_it_stopped(tmp_path):
    reference = collect(SPEC, "train", 9, tmp_path / "ref", executor=LocalExecutor(1), show_progress=False)

    def interrupt(chunk):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        collect(SPEC, "train", 9, tmp_path / "run", executor=LocalExecutor(1), show_progress=False, on_chunk=interrupt)
    store = ChunkStore(tmp_path / "run", SPEC, "train")
    assert sum(store.has(c, 3) for c in range(3)) == 1  # the finished chunk was kept

    rerun = []
    resumed = collect(SPEC, "train", 9, tmp_path / "run", executor=LocalExecutor(1), show_progress=False, on_chunk=rerun.append)
    assert len(rerun) == 2  # only the missing chunks ran again
    pd.testing.assert_frame_equal(resumed, reference)


def test_splits_and_seeds_give_different_episodes(tmp_path):
    train = collect(SPEC, "train", 3, tmp_path, executor=LocalExecutor(1), show_progress=False)
    test = collect(SPEC, "test", 3, tmp_path, executor=LocalExecutor(1), show_progress=False)
    assert not train["x"].equals(test["x"])


def test_spec_key_changes_with_the_configuration():
    other = CollectionSpec(**{**SPEC.__dict__, "seed": 12})
    assert SPEC.key() != other.key()
    assert SPEC.key() == CollectionSpec(**SPEC.__dict__).key()


def test_bad_counts_are_rejected(tmp_path):
    with pytest.raises(ValueError, match="n_episodes"):
        collect(SPEC, "train", 0, tmp_path, LocalExecutor(1))
    with pytest.raises(ValueError, match="workers"):
        LocalExecutor(0)
