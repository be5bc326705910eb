"""Collection on the real pybullet soccer world: determinism across workers, resume."""

import subprocess
import sys

import pandas as pd
import pytest

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.pipeline.collection import ChunkStore, collect
from hri_pipeline.pipeline.episodes import CollectionSpec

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
    assert sum(store.has(c, store.episodes(c, 9)) for c in range(3)) == 1  # the finished chunk was kept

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


def test_swapped_and_truncated_chunks_are_collected_again(tmp_path, capsys):
    clean = collect(SPEC, "train", 9, tmp_path, executor=LocalExecutor(1), show_progress=False)
    store = ChunkStore(tmp_path, SPEC, "train")
    for suffix in (".parquet", ".json"):  # two valid chunks, each with its own manifest, swapped
        first, second = store.path(0).with_suffix(suffix), store.path(1).with_suffix(suffix)
        first_bytes = first.read_bytes()
        first.write_bytes(second.read_bytes())
        second.write_bytes(first_bytes)
    truncated = store.path(2).read_bytes()
    store.path(2).write_bytes(truncated[: len(truncated) // 2])
    capsys.readouterr()

    rerun = []
    again = collect(SPEC, "train", 9, tmp_path, executor=LocalExecutor(1), show_progress=False, on_chunk=rerun.append)
    assert sorted(rerun) == [0, 1, 2]
    pd.testing.assert_frame_equal(again, clean)
    err = capsys.readouterr().err
    assert f"chunk {store.path(0)}: it holds episodes 3-5, expected 0-2; collecting it again" in err
    assert f"chunk {store.path(1)}: it holds episodes 0-2, expected 3-5" in err
    assert f"chunk {store.path(2)}: its content does not match the hash recorded when it was written" in err


def frame_of(episodes):
    return pd.DataFrame({"episode": list(episodes), "x": [0.5 * e for e in episodes], "duration_s": 1.0, "success": True, "failure": ""})


def test_a_chunk_is_accepted_only_with_its_ids_and_recorded_hash(tmp_path):
    store = ChunkStore(tmp_path, SPEC, "train")
    for chunk in range(3):
        store.write(chunk, frame_of(store.episodes(chunk, 9)))
    assert all(store.has(c, store.episodes(c, 9)) for c in range(3))
    store.path(1).write_bytes(store.path(0).read_bytes())  # the case: a valid chunk copied over another
    assert "does not match the hash" in store.problem(1, store.episodes(1, 9))
    store.manifest_path(2).unlink()
    assert store.problem(2, store.episodes(2, 9)) == "no readable manifest"
    assert store.problem(3, range(9, 12)) == "missing"
    store.write(3, frame_of([9]))  # the last chunk of a 10-episode dataset, asked for in one of 12
    assert store.problem(3, range(9, 12)).startswith("partial")
    assert store.has(3, range(9, 10))


def test_a_collection_worker_imports_no_pandas():
    """What a worker process runs starts without pandas (a third of its imports)."""
    code = "import sys, hri_pipeline.pipeline.episodes; assert 'pandas' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)
