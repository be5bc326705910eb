"""Learners selectable by config: ``_target_`` + scalar kwargs, built by ``hydra.utils.instantiate``.

* duration: ``hri_pipeline.models.M5ModelTree`` (the paper's model tree);
* failure: ``hri_pipeline.models.learners.failure_tree`` (a sklearn DecisionTreeClassifier);
* comparison: ``lgbm_linear_tree``, ``hist_gradient_boosting``, ``decision_tree_regressor``.

The factories only set defaults; every kwarg is passed through to the estimator.
Third-party imports are deferred so importing this module stays cheap.
"""

from __future__ import annotations

from typing import Any

#: config name -> ``_target_`` path
TARGETS: dict[str, str] = {
    "model_tree": "hri_pipeline.models.M5ModelTree",
    "failure_tree": "hri_pipeline.models.learners.failure_tree",
    "lgbm_linear_tree": "hri_pipeline.models.learners.lgbm_linear_tree",
    "hist_gradient_boosting": "hri_pipeline.models.learners.hist_gradient_boosting",
    "decision_tree_regressor": "hri_pipeline.models.learners.decision_tree_regressor",
}


def failure_tree(
    max_depth: int | None = 8,
    min_samples_leaf: int = 5,
    criterion: str = "entropy",
    random_state: int = 0,
    **kwargs: Any,
):
    """Decision tree classifier for failure prediction (C4.5-like: entropy criterion)."""
    from sklearn.tree import DecisionTreeClassifier

    return DecisionTreeClassifier(
        max_depth=max_depth, min_samples_leaf=min_samples_leaf, criterion=criterion,
        random_state=random_state, **kwargs,
    )


def lgbm_linear_tree(
    n_estimators: int = 200,
    learning_rate: float = 0.05,
    num_leaves: int = 15,
    min_child_samples: int = 10,
    n_jobs: int = 1,
    random_state: int = 0,
    **kwargs: Any,
):
    """LightGBM gradient boosting with linear models in the leaves."""
    from lightgbm import LGBMRegressor

    kwargs = {"linear_tree": True, "verbose": -1} | kwargs
    return LGBMRegressor(
        n_estimators=n_estimators, learning_rate=learning_rate, num_leaves=num_leaves,
        min_child_samples=min_child_samples, n_jobs=n_jobs, random_state=random_state, **kwargs,
    )


def hist_gradient_boosting(max_iter: int = 200, learning_rate: float = 0.1, random_state: int = 0, **kwargs: Any):
    """scikit-learn's histogram gradient boosting (constant leaves)."""
    from sklearn.ensemble import HistGradientBoostingRegressor

    return HistGradientBoostingRegressor(
        max_iter=max_iter, learning_rate=learning_rate, random_state=random_state, **kwargs
    )


def decision_tree_regressor(min_samples_leaf: int = 4, random_state: int = 0, **kwargs: Any):
    """Constant-leaf regression tree: the baseline a model tree should beat."""
    from sklearn.tree import DecisionTreeRegressor

    return DecisionTreeRegressor(min_samples_leaf=min_samples_leaf, random_state=random_state, **kwargs)
