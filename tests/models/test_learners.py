"""Config-built learners, rules text, prediction checks."""

from __future__ import annotations

import re

import numpy as np
import pytest
from hydra.utils import instantiate
from sklearn.base import is_classifier, is_regressor

from hri_pipeline.models import M5ModelTree, check_predictions, rules_text
from hri_pipeline.models.learners import TARGETS

NAMES = ["dist", "angle_at", "v"]


@pytest.fixture(scope="module")
def xy():
    rng = np.random.default_rng(0)
    X = rng.uniform(-1, 1, (300, 3))
    return X, 2 * X[:, 0] + np.abs(X[:, 1]) + rng.normal(0, 0.05, 300)


@pytest.mark.parametrize("name", sorted(TARGETS))
def test_instantiate_from_config(name, xy) -> None:
    X, y = xy
    kwargs = {"failure_tree": {"max_depth": 3}, "model_tree": {"smoothing": False}}.get(name, {})
    learner = instantiate({"_target_": TARGETS[name], **kwargs})
    if name == "failure_tree":
        assert is_classifier(learner) and learner.max_depth == 3
        learner.fit(X, y > 1.0)
    else:
        assert is_regressor(learner)
        learner.fit(X, y)
    check_predictions(learner.predict(X), name)


def test_lgbm_defaults_use_linear_trees() -> None:
    learner = instantiate({"_target_": TARGETS["lgbm_linear_tree"], "n_estimators": 10})
    assert learner.get_params()["linear_tree"] is True and learner.n_estimators == 10


def test_rules_text_of_a_known_model_tree_names_its_split_and_leaf_models() -> None:
    rng = np.random.default_rng(0)
    X = rng.uniform(-1, 1, (200, 2))
    y = np.where(X[:, 0] <= 0.3, 1.0 + 2.0 * X[:, 1], 5.0 - 1.0 * X[:, 1])  # two linear pieces, split at dist = 0.3
    text = rules_text(M5ModelTree(smoothing=False).fit(X, y), ["dist", "v"])
    rules = re.findall(r"IF dist (<=|>) (-?[\d.]+) THEN y = (-?[\d.]+)\*v \+ (-?[\d.]+)  \[n=(\d+)\]", text)
    assert [r[0] for r in rules] == ["<=", ">"], text
    threshold = float(rules[0][1])
    assert rules[1][1] == rules[0][1] and 0.25 < threshold < 0.35
    assert [(float(r[2]), float(r[3])) for r in rules] == [(2.0, 1.0), (-1.0, 5.0)]
    assert [int(r[4]) for r in rules] == [int(np.sum(X[:, 0] <= threshold)), int(np.sum(X[:, 0] > threshold))]


def test_rules_text_for_decision_trees_and_learners_without_rules(xy) -> None:
    X, y = xy
    failure = instantiate({"_target_": TARGETS["failure_tree"], "max_depth": 2}).fit(X, np.where(X[:, 1] > 0.2, "Fail", "Success"))
    text = rules_text(failure, NAMES)
    assert "angle_at <=" in text and "class: Fail" in text
    regression = instantiate({"_target_": TARGETS["decision_tree_regressor"], "max_depth": 2}).fit(X, y)
    assert "dist" in rules_text(regression, NAMES)
    boosted = instantiate({"_target_": TARGETS["hist_gradient_boosting"], "max_iter": 5}).fit(X, y)
    assert "no rule" in rules_text(boosted, NAMES)


def test_check_predictions_names_the_learner() -> None:
    np.testing.assert_array_equal(check_predictions([1, 2], "ok"), [1.0, 2.0])
    with pytest.raises(ValueError, match=r"'lgbm_linear_tree'.*1 non-finite"):
        check_predictions(np.array([1.0, np.nan, 3.0]), "lgbm_linear_tree")
    with pytest.raises(ValueError, match="m5"):
        check_predictions([np.inf], "m5")


def test_learner_returning_nan_is_caught(xy) -> None:
    class BrokenRegressor:
        def predict(self, X):
            return np.full(len(X), np.nan)

    X, _ = xy
    with pytest.raises(ValueError, match="broken"):
        check_predictions(BrokenRegressor().predict(X), "broken")


def test_models_package_has_no_forbidden_imports() -> None:
    import pathlib
    import re

    package = pathlib.Path(__file__).parents[2] / "hri_pipeline" / "models"
    forbidden = re.compile(r"^\s*(import|from)\s+(pybullet|mlflow|hydra|omegaconf|hri_pipeline)\b", re.M)
    for source in package.glob("*.py"):
        assert not forbidden.search(source.read_text()), source.name
