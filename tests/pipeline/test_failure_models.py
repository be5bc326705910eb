"""Failure prediction as refinement uses it: certainty thresholds, margins, Laplace estimates,
relaxation and the priced risk of ``SuccessPredictor``."""

import numpy as np
import pytest

def test_success_predictor_margins_keep_subgoals_off_the_border():
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    x = np.linspace(-2, 2, 401)[:, None]
    model = DecisionTreeClassifier().fit(x, x[:, 0] < 0.0)  # success left of 0
    plain = SuccessPredictor(model, RawFeatures(["x"]))
    robust = SuccessPredictor(model, RawFeatures(["x"]), margins={"x": 0.2})
    points = {"x": np.array([-1.0, -0.1, 0.1])}
    assert plain(points).tolist() == [True, True, False]
    assert robust(points).tolist() == [True, False, False]


def test_laplace_estimate_distrusts_small_pure_leaves():
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    # success on [0, 1) from 3 samples, on [2, 3) from 40; failure elsewhere
    x = np.concatenate([np.linspace(0, 0.9, 3), np.linspace(2, 2.9, 40), np.linspace(-2, -0.5, 20), np.linspace(1.2, 1.8, 20)])
    success = (x >= 0) & ((x < 1) | (x >= 2))
    model = DecisionTreeClassifier(random_state=0).fit(x[:, None], success)
    points = {"x": np.array([0.5, 2.5, -1.0])}
    assert SuccessPredictor(model, RawFeatures(["x"]), 0.9)(points).tolist() == [True, True, False]
    laplace = SuccessPredictor(model, RawFeatures(["x"]), 0.9, laplace=True)
    assert laplace(points).tolist() == [False, True, False]  # 4/5 < 0.9 <= 41/42


@pytest.mark.parametrize("learner", ["tree", "forest"])
@pytest.mark.parametrize("threshold", [0.5, 0.8])
def test_success_probability_threshold_matches_scikit_learn(learner, threshold):
    from sklearn.ensemble import RandomForestClassifier
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    rng = np.random.default_rng(0)
    X = rng.uniform(-2, 2, size=(400, 2))
    y = (X[:, 0] + 0.3 * rng.standard_normal(400)) < 0.0  # noisy border: leaves of mixed purity
    model = (DecisionTreeClassifier(min_samples_leaf=20, random_state=0) if learner == "tree"
             else RandomForestClassifier(n_estimators=5, random_state=0)).fit(X, y)
    points = {"a": rng.uniform(-2, 2, 300), "b": rng.uniform(-2, 2, 300)}
    sure = SuccessPredictor(model, RawFeatures(["a", "b"]), min_probability=threshold)(points)
    Xp = np.column_stack([points["a"], points["b"]])
    expected = model.predict(Xp) if threshold == 0.5 else model.predict_proba(Xp)[:, 1] >= threshold
    np.testing.assert_array_equal(sure, np.asarray(expected, dtype=bool))
    assert 0 < sure.sum() < len(sure)


def test_success_predictor_relaxes_margins_then_certainty():
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    model = DecisionTreeClassifier().fit(np.array([[0.0], [1.0]]), [False, True])
    strict = SuccessPredictor(model, RawFeatures(["x"]), 0.9, {"x": 0.1}, laplace=True)
    no_margins = strict.relaxed()
    assert no_margins.margins == {} and no_margins.min_probability == 0.9 and no_margins.laplace
    ladder = [no_margins]
    while (weaker := ladder[-1].relaxed()) is not None:
        ladder.append(weaker)
    assert [round(c.min_probability, 2) for c in ladder] == [0.9, 0.8, 0.7, 0.6, 0.5, 0.5]
    assert ladder[-2].laplace and not ladder[-1].laplace


def test_forest_laplace_averages_its_trees_corrected_leaf_shares():
    from sklearn.ensemble import RandomForestClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    rng = np.random.default_rng(0)
    X = rng.uniform(-2, 2, size=(300, 1))
    y = (X[:, 0] + 0.3 * rng.standard_normal(300)) < 0.0
    forest = RandomForestClassifier(n_estimators=7, min_samples_leaf=3, random_state=0).fit(X, y)
    points = rng.uniform(-2, 2, (200, 1)).astype(np.float32)
    expected = np.zeros(len(points))
    for tree in forest.estimators_:
        leaf = tree.apply(points)
        share = tree.predict_proba(points)[:, 1]
        n = tree.tree_.n_node_samples[leaf]
        expected += (share * n + 1) / (n + 2) / len(forest.estimators_)
    sure = SuccessPredictor(forest, RawFeatures(["x"]), 0.8, laplace=True)({"x": points[:, 0].astype(float)})
    np.testing.assert_array_equal(sure, expected >= 0.8)
    assert 0 < sure.sum() < len(sure)


def test_success_predictor_prices_failure_at_its_least_sure_margin():
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    x = np.concatenate([np.linspace(0, 0.9, 10), np.linspace(1.0, 1.9, 10)])
    success = np.concatenate([np.ones(10, bool), np.arange(10) % 4 != 0])  # 10/10, then 7/10
    model = DecisionTreeClassifier(max_depth=1).fit(x[:, None], success)
    check = SuccessPredictor(model, RawFeatures(["x"]), 0.6, {"x": 0.5}, failure_cost_s=20.0)
    ok, cost = check.assess({"x": np.array([0.2, 0.7])})
    assert ok.tolist() == [True, True]  # 0.7 >= 0.6 also at x + 0.5
    np.testing.assert_allclose(cost, [0.0, 20.0 * 0.3])  # x = 0.7 may start at 1.2: 3 in 10 fail there
    np.testing.assert_array_equal(check({"x": np.array([0.2, 0.7])}), ok)


def test_margins_are_asked_only_about_rows_that_pass_at_the_point():
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    class Counted(RawFeatures):
        asked: list = []

        def transform(self, columns):
            Counted.asked.append(np.asarray(columns["x"]).copy())
            return super().transform(columns)

    model = DecisionTreeClassifier().fit(np.array([[0.0], [1.0], [2.0], [3.0]]), [False, True, True, False])
    check = SuccessPredictor(model, Counted(["x"]), 0.6, {"x": 0.3}, failure_cost_s=10.0)
    ok, cost = check.assess({"x": np.array([0.0, 0.7, 1.5, 3.0])})  # success between 0.5 and 2.5
    assert ok.tolist() == [False, False, True, False]  # 0.7 passes, but not moved to 0.4
    np.testing.assert_allclose(Counted.asked[1], [0.4, 1.2, 1.0, 1.8])  # only 0.7 and 1.5 moved, in one call
    np.testing.assert_allclose(cost, [10.0, 10.0, 0.0, 10.0])  # 0.7 at its least sure margin (0.4)
