"""Active collection: committee selection, determinism, resume, keys and settings."""

import dataclasses

import numpy as np
import pandas as pd
import pytest

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.pipeline.active_collection import (
    ActiveSettings,
    active_spec,
    candidate_entropy,
    collect_active,
    disagreement,
    fit_committee,
    select_by_disagreement,
)
from hri_pipeline.pipeline.collection import ChunkStore, collect
from hri_pipeline.pipeline.episodes import draw_contexts
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.runner import main
from hri_pipeline.pipeline.settings import load
from tests.conftest import compose_config
from tests.pipeline.test_collection import SPEC

LEARNER = {"_target_": "hri_pipeline.models.M5ModelTree"}
FEATURES = {"_target_": "hri_pipeline.features.PoseFeatures"}
SMALL = ActiveSettings(initial_episodes=6, batch_episodes=3, pool_size=12, committee_size=3)
ACTIVE = active_spec(SPEC, SMALL, LEARNER, FEATURES)  # chunks of 3: rounds 0 (2 chunks), 1, 2


class Fixed:
    """A hand-made committee member: fixed predictions per candidate."""

    def __init__(self, *values: float) -> None:
        self.values = np.asarray(values, dtype=float)

    def predict(self, X: np.ndarray) -> np.ndarray:
        return self.values[: len(X)]


def test_selection_picks_the_most_disagreed_candidate():
    committee = [Fixed(1.0, 2.0, 3.0, 4.0, 5.0), Fixed(1.0, 2.5, 6.0, 4.0, 5.0), Fixed(1.0, 1.5, 0.0, 4.0, 5.0)]
    X = np.zeros((5, 2))
    assert select_by_disagreement(committee, X, 1).tolist() == [2]
    assert select_by_disagreement(committee, X, 3).tolist() == [2, 1, 0]  # then the next; ties: lower index first
    assert disagreement(committee, X)[[0, 3, 4]].tolist() == [0.0, 0.0, 0.0]  # agreement: no disagreement
    with pytest.raises(ValueError, match="at least 2 members"):
        select_by_disagreement(committee[:1], X, 1)


def test_proportional_selection_draws_by_disagreement():
    committee = [Fixed(0.0, 1.0, 5.0, 2.0), Fixed(0.0, 3.0, 5.0, 8.0)]  # spreads 0, 1, 0, 3
    X = np.zeros((4, 1))
    picks = [select_by_disagreement(committee, X, 1, np.random.default_rng(i))[0] for i in range(2000)]
    assert set(picks) == {1, 3} and abs(np.mean(np.asarray(picks) == 3) - 0.75) < 0.05  # 3 : 1, never an agreed row
    drawn = select_by_disagreement(committee, X, 4, np.random.default_rng(5))
    assert sorted(drawn[:2]) == [1, 3] and drawn[2:].tolist() == [0, 2]  # agreed rows last, by index
    assert select_by_disagreement(committee, X, 1, np.random.default_rng(5)).tolist() == drawn[:1].tolist()  # a prefix


def test_committee_members_are_bootstrap_fits():
    class Mean:
        def fit(self, X, y):
            self.mean_ = float(np.mean(y))
            return self

        def predict(self, X):
            return np.full(len(X), self.mean_)

        def get_params(self, deep=False):
            return {}

    frame = pd.DataFrame({"x": np.arange(20.0), "duration_s": np.arange(20.0), "success": True})
    features = type("Raw", (), {"transform": staticmethod(lambda rows: rows[["x"]].to_numpy(float))})
    one = fit_committee(Mean(), features, frame, 4, np.random.default_rng(0))
    two = fit_committee(Mean(), features, frame, 4, np.random.default_rng(0))
    means = [m.mean_ for m in one]
    assert means == [m.mean_ for m in two] and len(set(means)) == 4  # seeded, and resampled per member


def test_active_collection_is_deterministic_starts_random_and_stays_in_the_pool(tmp_path):
    one = collect_active(ACTIVE, "train", 12, tmp_path / "a", LocalExecutor(1), show_progress=False)
    two = collect_active(ACTIVE, "train", 12, tmp_path / "b", LocalExecutor(2), show_progress=False)
    pd.testing.assert_frame_equal(one, two)
    assert one["episode"].tolist() == list(range(12)) and one["round"].tolist() == [0] * 6 + [1] * 3 + [2] * 3
    random = collect(SPEC, "train", 6, tmp_path / "r", LocalExecutor(1), show_progress=False)
    pd.testing.assert_frame_equal(one.iloc[:6][random.columns], random)  # round 0: the random episodes 0-5
    chosen = one[one["round"] == 1]
    pool = draw_contexts(SPEC, [candidate_entropy(SPEC.seed, "train", 1, j) for j in range(SMALL.pool_size)])
    assert chosen["candidate"].nunique() == 3
    for row in chosen.itertuples():  # each chosen episode ran its candidate's task context, drawn from the sampler
        assert (row.x, row.phi_g, row.v) == tuple(pool[row.candidate][k] for k in ("x", "phi_g", "v"))


def test_interrupted_active_collection_resumes_with_the_same_data(tmp_path):
    reference = collect_active(ACTIVE, "train", 12, tmp_path / "ref", LocalExecutor(1), show_progress=False)
    written = []

    def interrupt_after_round_one(chunk):
        written.append(chunk)
        if len(written) == 3:  # round 0's two chunks and round 1's one
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        collect_active(ACTIVE, "train", 12, tmp_path / "run", LocalExecutor(1), show_progress=False, on_chunk=interrupt_after_round_one)
    rerun = []
    resumed = collect_active(ACTIVE, "train", 12, tmp_path / "run", LocalExecutor(1), show_progress=False, on_chunk=rerun.append)
    assert len(rerun) == 1  # only round 2's chunk ran again
    pd.testing.assert_frame_equal(resumed, reference)
    assert ChunkStore(tmp_path / "run", ACTIVE, "train/round_0002").path(0).exists()


def test_a_smaller_collection_is_a_prefix_of_a_larger_one(tmp_path):
    small = collect_active(ACTIVE, "train", 10, tmp_path, LocalExecutor(1), show_progress=False)
    large = collect_active(ACTIVE, "train", 12, tmp_path, LocalExecutor(1), show_progress=False)
    pd.testing.assert_frame_equal(small, large.iloc[:10])


def test_keys_differ_by_strategy_and_settings():
    other = active_spec(SPEC, dataclasses.replace(SMALL, pool_size=13), LEARNER, FEATURES)
    assert len({SPEC.key(), ACTIVE.key(), other.key()}) == 3
    assert ACTIVE.key() == active_spec(SPEC, SMALL, LEARNER, FEATURES).key()
    assert "hri_pipeline.pipeline.active_collection" in ACTIVE.code() and "hri_pipeline.models.model_tree" in ACTIVE.code()
    assert "hri_pipeline.pipeline.active_collection" not in SPEC.code()


@pytest.mark.parametrize(
    ("settings", "named"),
    [({"pool_size": 0}, "collection.active.pool_size must be >= 1"),
     ({"committee_size": 1}, "collection.active.committee_size must be >= 2"),
     ({"pool_sise": 10}, "did you mean 'pool_size'"),
     ({"batch_episodes": 30, "pool_size": 20}, "pool_size (20) must be >= batch_episodes (30)")],
)
def test_bad_settings_name_the_field(settings, named):
    with pytest.raises(ConfigError) as error:
        load(ActiveSettings, settings, "collection.active")
    assert named in str(error.value)


def test_bad_settings_stop_the_run_with_exit_2(tracking_overrides, capsys):
    base = tracking_overrides + ["robot=powercube", "scenario=action_models", "collection.strategy=active"]
    assert main(compose_config(base + ["collection.active.batch_episodes=0"])) == 2
    assert "collection.active.batch_episodes must be >= 1" in capsys.readouterr().err
    assert main(compose_config(base + ["collection.strategy=clever"])) == 2  # the last override wins
    assert "collection.strategy must be one of ['random', 'active']" in capsys.readouterr().err
    assert main(compose_config(base + ["collection.until_stable=true"])) == 2
    assert "cannot be combined" in capsys.readouterr().err
