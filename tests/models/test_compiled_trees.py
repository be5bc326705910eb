"""Compiled trees give exactly scikit-learn's class probabilities (not merely close ones)."""

import numpy as np
import pytest
from sklearn.ensemble import ExtraTreesClassifier, RandomForestClassifier
from sklearn.linear_model import LogisticRegression
from sklearn.tree import DecisionTreeClassifier

from hri_pipeline.models import CompiledTrees


def noisy_border(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    X = rng.uniform(-2, 2, size=(n, 3))
    y = (X[:, 0] + 0.5 * X[:, 1] ** 2 + 0.4 * rng.standard_normal(n)) < 0.5  # leaves of mixed purity
    return X, y


MODELS = {
    "tree": lambda: DecisionTreeClassifier(min_samples_leaf=5, random_state=0),
    "forest": lambda: RandomForestClassifier(n_estimators=20, min_samples_leaf=3, random_state=0),
    "extra_trees": lambda: ExtraTreesClassifier(n_estimators=30, min_samples_leaf=2, random_state=0),
}


@pytest.mark.parametrize("kind", sorted(MODELS))
def test_probabilities_equal_scikit_learns_on_held_out_rows(kind):
    X, y = noisy_border(600, 0)
    model = MODELS[kind]().fit(X, y)
    held_out, _ = noisy_border(2000, 1)
    compiled = CompiledTrees.of(model, True)
    for label in (True, False):
        column = list(model.classes_).index(label)
        np.testing.assert_array_equal(CompiledTrees.of(model, label).shares(held_out), model.predict_proba(held_out)[:, column])
    assert 0.0 < compiled.shares(held_out).mean() < 1.0


@pytest.mark.parametrize("kind", sorted(MODELS))
def test_laplace_shares_correct_each_trees_leaf(kind):
    X, y = noisy_border(400, 2)
    model = MODELS[kind]().fit(X, y)
    rows, _ = noisy_border(300, 3)
    trees = [model] if kind == "tree" else model.estimators_
    expected = np.zeros(len(rows))
    for tree in trees:
        share = tree.predict_proba(rows)[:, list(tree.classes_).index(True)]
        n = tree.tree_.n_node_samples[tree.apply(rows)]
        expected += (share * n + 1.0) / (n + 2.0)
    np.testing.assert_array_equal(CompiledTrees.of(model, True).shares(rows, laplace=True), expected / len(trees))


def test_missing_values_are_routed_and_infinity_raises_as_in_scikit_learn():
    X, y = noisy_border(400, 4)
    X[::7, 1] = np.nan  # trained with missing values: scikit-learn learns where they go
    model = RandomForestClassifier(n_estimators=5, random_state=0).fit(X, y)
    rows, _ = noisy_border(200, 5)
    rows[::3, 1] = np.nan
    np.testing.assert_array_equal(CompiledTrees.of(model, True).shares(rows), model.predict_proba(rows)[:, 1])
    rows[0, 0] = np.inf
    with pytest.raises(ValueError):
        CompiledTrees.of(model, True).shares(rows)


def test_other_models_and_unseen_classes_are_not_compiled():
    X, y = noisy_border(100, 6)
    assert CompiledTrees.of(LogisticRegression().fit(X, y), True) is None
    assert CompiledTrees.of(DecisionTreeClassifier().fit(X, np.ones(len(X), dtype=bool)), False) is None


def test_a_model_is_compiled_once_until_it_is_refit():
    X, y = noisy_border(300, 7)
    model = RandomForestClassifier(n_estimators=5, random_state=0).fit(X, y)
    first = CompiledTrees.of(model, True)
    assert CompiledTrees.of(model, True) is first and CompiledTrees.of(model, False) is not first
    model.set_params(random_state=1).fit(*noisy_border(300, 8))  # refit in place: new trees
    rows, _ = noisy_border(100, 9)
    again = CompiledTrees.of(model, True)
    assert again is not first
    np.testing.assert_array_equal(again.shares(rows), model.predict_proba(rows)[:, list(model.classes_).index(True)])
