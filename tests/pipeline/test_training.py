import numpy as np
import pandas as pd
import pytest
from sklearn.tree import DecisionTreeRegressor

from hri_pipeline.features import RawFeatures
from hri_pipeline.pipeline.training import (
    curve_sizes,
    fit_duration_model,
    has_stabilised,
    learning_curve,
    score_duration_model,
)


def frame(n, seed):
    rng = np.random.default_rng(seed)
    a = rng.uniform(0, 4, n)
    return pd.DataFrame({"a": a, "duration_s": 1 + 2 * a, "success": rng.uniform(size=n) > 0.1})


def test_failed_episodes_are_not_used_for_duration():
    train = frame(300, 0)
    train.loc[~train.success, "duration_s"] = 1000.0  # a failure's duration is meaningless
    model = fit_duration_model(DecisionTreeRegressor(min_samples_leaf=3), RawFeatures(["a"]), train)
    score = score_duration_model(model, RawFeatures(["a"]), frame(100, 1), n_train=300)
    assert score.mae_s < 0.2
    assert score.relative_mae == pytest.approx(score.mae_s / score.mean_duration_s)


def test_learning_curve_improves_with_data():
    train, test = frame(800, 2), frame(200, 3)
    curve = learning_curve(DecisionTreeRegressor(min_samples_leaf=2), RawFeatures(["a"]), train, test, [20, 800])
    assert curve[-1].mae_s < curve[0].mae_s


def test_curve_sizes_end_at_n():
    sizes = curve_sizes(750)
    assert sizes[-1] == 750 and sizes == sorted(set(sizes)) and sizes[0] == 25


def test_stabilisation_criterion():
    assert not has_stabilised([1.0, 0.6, 0.4], tolerance=0.05, patience=2)
    assert has_stabilised([1.0, 0.6, 0.59, 0.588], tolerance=0.05, patience=2)


def test_nan_from_a_learner_is_reported_with_its_name():
    class NaNLearner(DecisionTreeRegressor):
        def predict(self, X, check_input=True):
            out = super().predict(X, check_input)
            out[0] = np.nan
            return out

    model = fit_duration_model(NaNLearner(), RawFeatures(["a"]), frame(50, 4))
    with pytest.raises(ValueError, match="NaNLearner"):
        score_duration_model(model, RawFeatures(["a"]), frame(20, 5), n_train=50)
