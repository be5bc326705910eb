"""Behaviour of the M5 model tree: accuracy, pruning, smoothing, traversal, rules, edge cases."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from sklearn.tree import DecisionTreeRegressor

from hri_pipeline.models import M5ModelTree


def piecewise_linear(rng: np.random.Generator, n: int, noise: float, n_features: int = 4):
    """y = 2 x0 + 1 (x1 < 0) or -x0 + 3 (x1 >= 0), plus a kink 1.5 max(x2, 0); x3.. are noise."""
    X = rng.uniform(-1.0, 1.0, (n, n_features))
    f = np.where(X[:, 1] < 0, 2.0 * X[:, 0] + 1.0, -X[:, 0] + 3.0) + 1.5 * np.maximum(X[:, 2], 0.0)
    return X, f + rng.normal(0.0, noise, n)


def reference_traversal(tree, X: np.ndarray) -> np.ndarray:
    """Per-row loop over the flat arrays (slow, obviously right)."""
    out = np.empty(X.shape[0])
    for i, x in enumerate(X):
        node = 0
        while tree.left[node] >= 0:
            node = tree.left[node] if x[tree.feature[node]] <= tree.threshold[node] else tree.right[node]
        out[i] = x @ tree.coef[node] + tree.intercept[node]
    return out


def reference_smoothed(tree, X: np.ndarray, k: float) -> np.ndarray:
    """M5 smoothing done explicitly per row: leaf model, then p <- (n p + k q) / (n + k) upwards."""
    out = np.empty(X.shape[0])
    for i, x in enumerate(X):
        path = [0]
        while tree.left[path[-1]] >= 0:
            node = path[-1]
            path.append(tree.left[node] if x[tree.feature[node]] <= tree.threshold[node] else tree.right[node])
        p = x @ tree.node_coef[path[-1]] + tree.node_intercept[path[-1]]
        for below, above in zip(path[:0:-1], path[-2::-1]):
            n = tree.n_samples[below]
            p = (n * p + k * (x @ tree.node_coef[above] + tree.node_intercept[above])) / (n + k)
        out[i] = p
    return out


@pytest.fixture(scope="module")
def data():
    rng = np.random.default_rng(1)
    return piecewise_linear(rng, 2000, 0.05), piecewise_linear(rng, 3000, 0.05)


def test_recovers_piecewise_linear_function(data) -> None:
    (X, y), (X_test, y_test) = data
    noise_floor = 0.05 * np.sqrt(2.0 / np.pi)  # E|N(0, 0.05)|
    leaf = 40
    tree = DecisionTreeRegressor(min_samples_leaf=leaf, random_state=0).fit(X, y)
    mae_tree = np.abs(tree.predict(X_test) - y_test).mean()
    m5 = M5ModelTree(min_samples_leaf=leaf, min_samples_split=2 * leaf, smoothing=False).fit(X, y)
    mae_m5 = np.abs(m5.predict(X_test) - y_test).mean()
    # measured: 0.053 vs 0.160, floor 0.040 (SDR places the x2 split only near the kink)
    assert mae_m5 < 0.4 * mae_tree
    assert mae_m5 < 1.5 * noise_floor
    smoothed = M5ModelTree(min_samples_leaf=leaf, min_samples_split=2 * leaf).fit(X, y)
    assert np.abs(smoothed.predict(X_test) - y_test).mean() < 0.5 * mae_tree


@pytest.mark.parametrize("criterion", ["best_linear", "residual_sdr"])
def test_linear_aware_splits(data, criterion) -> None:
    """best_linear finds the kink and the slope flip (measured 0.041 vs DTR 0.160, floor
    0.040); residual_sdr alone cannot see the slope flip in x1, so it only has to beat DTR."""
    (X, y), (X_test, y_test) = data
    leaf = 40
    mae_tree = np.abs(DecisionTreeRegressor(min_samples_leaf=leaf).fit(X, y).predict(X_test) - y_test).mean()
    m5 = M5ModelTree(split_criterion=criterion, min_samples_leaf=leaf, min_samples_split=2 * leaf, smoothing=False)
    mae_m5 = np.abs(m5.fit(X, y).predict(X_test) - y_test).mean()
    if criterion == "best_linear":
        assert mae_m5 < mae_tree / 3 and mae_m5 < 1.1 * 0.05 * np.sqrt(2.0 / np.pi)
    else:
        assert mae_m5 < mae_tree


def test_pruning_shrinks_tree_on_pure_noise() -> None:
    rng = np.random.default_rng(2)
    X, y = rng.uniform(-1, 1, (600, 3)), rng.normal(0, 1, 600)
    unpruned = M5ModelTree(pruning=False).fit(X, y)
    pruned = M5ModelTree(pruning=True).fit(X, y)
    assert unpruned.n_leaves_ >= 30
    assert pruned.n_leaves_ <= max(3, unpruned.n_leaves_ // 10)


def test_linear_data_gives_one_leaf() -> None:
    rng = np.random.default_rng(3)
    X = rng.uniform(-1, 1, (500, 3))
    y = 2 * X[:, 0] - X[:, 2] + 0.5 + rng.normal(0, 0.01, 500)
    model = M5ModelTree().fit(X, y)
    assert model.n_leaves_ == 1
    np.testing.assert_allclose(model.tree_.coef[0], [2, 0, -1], atol=0.01)


@pytest.mark.parametrize("model_features", ["all", "subtree"])
def test_folded_smoothing_equals_path_smoothing(data, model_features) -> None:
    (X, y), (X_test, _) = data
    model = M5ModelTree(smoothing=True, smoothing_k=15.0, model_features=model_features, clip_to_leaf_range=False, outside_leaf_box="leaf").fit(X[:800], y[:800])
    assert model.depth_ >= 3
    rows = X_test[:300]
    np.testing.assert_allclose(model.predict(rows), reference_smoothed(model.tree_, rows, 15.0), rtol=1e-10, atol=1e-10)


def test_unsmoothed_leaves_keep_their_own_models(data) -> None:
    (X, y), _ = data
    tree = M5ModelTree(smoothing=False).fit(X, y).tree_
    np.testing.assert_array_equal(tree.coef[tree.is_leaf], tree.node_coef[tree.is_leaf])


def test_vectorised_predict_equals_reference_traversal(data) -> None:
    (X, y), (X_test, _) = data
    model = M5ModelTree(pruning=False, clip_to_leaf_range=False, outside_leaf_box="leaf").fit(X, y)
    assert model.depth_ >= 8
    np.testing.assert_allclose(model.predict(X_test), reference_traversal(model.tree_, X_test), rtol=1e-12)
    # rows exactly on thresholds go left
    tree = model.tree_
    internal = np.flatnonzero(~tree.is_leaf)[:50]
    on_threshold = np.repeat(X_test[:1], internal.size, axis=0)
    on_threshold[np.arange(internal.size), tree.feature[internal]] = tree.threshold[internal]
    np.testing.assert_allclose(model.predict(on_threshold), reference_traversal(tree, on_threshold), rtol=1e-12)


def test_export_text_has_one_rule_per_leaf_with_feature_names(data) -> None:
    (X, y), _ = data
    names = ["dist", "angle_at", "v", "v_g"]
    model = M5ModelTree().fit(pd.DataFrame(X, columns=names), y)
    assert list(model.feature_names_in_) == names
    text = model.export_text(target_name="time", precision=2)
    rules = text.splitlines()
    assert len(rules) == model.n_leaves_
    assert all(r.startswith("IF ") and " THEN time = " in r and "[n=" in r for r in rules)
    assert "dist" in text and "angle_at" in text and "x0" not in text
    assert sum(int(r.rsplit("[n=", 1)[1].rstrip("]")) for r in rules) == len(y)
    plain = M5ModelTree().fit(X, y).export_text(feature_names=["a", "b", "c", "d"])
    assert " a " in plain or "*a" in plain
    with pytest.raises(ValueError, match="feature_names"):
        model.export_text(feature_names=["too", "few"])


def test_single_leaf_rule_text() -> None:
    X = np.linspace(0, 1, 20)[:, None]
    text = M5ModelTree().fit(X, 3 * X[:, 0] + 1).export_text(feature_names=["dist"], target_name="time")
    assert text == "IF TRUE THEN time = 3.000*dist + 1.000  [n=20]"


@pytest.mark.parametrize(
    "X, y",
    [
        (np.array([[1.0, 2.0]]), np.array([5.0])),  # one sample
        (np.arange(40.0).reshape(20, 2), np.full(20, 7.0)),  # constant target
        (np.ones((30, 3)), np.arange(30.0)),  # constant features
    ],
    ids=["one-sample", "constant-y", "constant-X"],
)
def test_degenerate_inputs(X, y) -> None:
    model = M5ModelTree().fit(X, y)
    assert model.n_leaves_ == 1
    np.testing.assert_allclose(model.predict(X), np.full(len(y), y.mean()), atol=1e-9)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_inputs_raise(bad) -> None:
    X, y = np.ones((10, 2)), np.arange(10.0)
    X_bad = X.copy()
    X_bad[3, 1] = bad
    with pytest.raises(ValueError):
        M5ModelTree().fit(X_bad, y)
    y_bad = y.copy()
    y_bad[2] = bad
    with pytest.raises(ValueError):
        M5ModelTree().fit(X, y_bad)
    with pytest.raises(ValueError):
        M5ModelTree().fit(X, y).predict(X_bad)


@pytest.mark.parametrize(
    "params", [{"min_samples_split": 1}, {"model_features": "some"}, {"smoothing_k": -1.0}, {"split_criterion": "mse"},
               {"box_margin": -0.1}, {"box_margin": True}, {"outside_leaf_box": "parent"}]
)
def test_invalid_parameters_raise(params) -> None:
    with pytest.raises(ValueError, match="M5ModelTree"):
        M5ModelTree(**params).fit(np.ones((5, 1)), np.arange(5.0))


def test_pickled_tree_keeps_predictions_but_not_its_traversal_cache():
    import pickle

    rng = np.random.default_rng(0)
    X = rng.uniform(-1, 1, size=(200, 2))
    model = M5ModelTree().fit(X, np.where(X[:, 0] > 0, 2 * X[:, 1], -X[:, 1]))
    before = model.predict(X)  # fills the cache
    assert "_traversal_arrays" in vars(model.tree_)
    state = model.tree_.__getstate__()
    assert "_traversal_arrays" not in state and "max_depth" not in state
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(model)).predict(X), before)


def test_leaf_predictions_stay_within_the_leafs_training_targets() -> None:
    # two clusters of a steep line, far apart: one leaf per cluster, whose linear models
    # would run far beyond their targets between and outside the clusters
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(0.0, 1.0, 60), rng.uniform(9.0, 10.0, 60)])
    y = np.where(x < 5, 10.0 - 8.0 * x, 2.0 + 8.0 * (x - 9.0)) + 0.01 * rng.standard_normal(x.size)
    X, queries = x[:, None], np.array([[-3.0], [4.0], [13.0]])
    free = M5ModelTree(clip_to_leaf_range=False, smoothing=False, outside_leaf_box="leaf").fit(X, y)
    clipped = M5ModelTree(smoothing=False, outside_leaf_box="leaf").fit(X, y)
    assert free.predict(queries).max() > y.max() + 5.0  # unclipped: far beyond every target
    tree = clipped.tree_
    leaves = tree.apply(queries)
    predicted = clipped.predict(queries)
    assert np.all(predicted >= tree.y_low[leaves]) and np.all(predicted <= tree.y_high[leaves])
    assert y.min() - 1e-9 <= predicted.min() and predicted.max() <= y.max() + 1e-9
    np.testing.assert_allclose(clipped.predict(X), free.predict(X), atol=0.05)  # inside the data: the same fit


def test_rows_outside_their_leafs_inputs_are_predicted_by_the_ancestor_holding_them() -> None:
    # dense drives of 0.5-6 m at small angles, a few 3-3.8 m drives at large angles: the
    # large-angle leaf (3-4.75 m by its splits) has seen no drive above 3.7 m, so a 4.5 m
    # query there must not use it
    rng = np.random.default_rng(4)
    dense = np.column_stack([rng.uniform(0.5, 6.0, 300), rng.uniform(0.0, 0.5, 300)])
    sparse = np.column_stack([rng.uniform(3.0, 3.8, 12), rng.uniform(0.5, 1.0, 12)])
    X = np.vstack([dense, sparse])
    y = X[:, 0] + 2.0 * (X[:, 1] > 0.5) + rng.normal(0.0, 0.05, X.shape[0])
    model = M5ModelTree(outside_leaf_box="ancestor").fit(X, y)
    tree = model.tree_
    inside, outside = np.array([[3.4, 0.75]]), np.array([[4.5, 0.75]])
    leaf = int(tree.apply(outside)[0])
    assert leaf == int(tree.apply(inside)[0]) and tree.x_high[leaf, 0] < 3.8
    assert int(tree.predicting_node(inside, tree.apply(inside))[0]) == leaf

    holder = leaf  # the reference: climb until the box (with its tolerance) holds the row
    while holder > 0 and not np.all((outside[0] >= tree.x_low[holder] - tree.x_tolerance)
                                    & (outside[0] <= tree.x_high[holder] + tree.x_tolerance)):
        holder = int(tree.parent[holder])
    assert holder != leaf
    expected = np.clip(outside[0] @ tree.coef[holder] + tree.intercept[holder], tree.y_low[holder], tree.y_high[holder])
    np.testing.assert_allclose(model.predict(outside), [expected])
    capped = tree.y_high[leaf]  # the leaf's own prediction: held at its short drives' longest time
    np.testing.assert_allclose(M5ModelTree(outside_leaf_box="leaf").fit(X, y).predict(outside), [capped])
    # the ancestor averages over the small angles and misses the offset: neither is reliable,
    # and the pessimistic tree, for costs an optimiser minimises, takes the larger
    np.testing.assert_allclose(M5ModelTree(outside_leaf_box="pessimistic").fit(X, y).predict(outside), [max(expected, capped)])
    np.testing.assert_array_equal(model.predict(X), M5ModelTree(outside_leaf_box="leaf").fit(X, y).predict(X))  # training rows: unchanged


def test_features_constant_in_training_never_leave_the_box() -> None:
    rng = np.random.default_rng(5)
    X = np.column_stack([rng.uniform(0, 4, 400), np.zeros(400)])
    y = np.where(X[:, 0] < 2, X[:, 0], 6 - 2 * X[:, 0]) + rng.normal(0, 0.01, 400)
    model = M5ModelTree().fit(X, y)
    shifted = X[:50].copy()
    shifted[:, 1] = 3.0
    np.testing.assert_array_equal(model.predict(shifted), model.predict(X[:50]))
