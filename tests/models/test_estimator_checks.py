"""scikit-learn's estimator checks for the model tree (default and non-default settings)."""

from __future__ import annotations

from sklearn.utils.estimator_checks import parametrize_with_checks

from hri_pipeline.models import M5ModelTree


@parametrize_with_checks(
    [
        M5ModelTree(),
        M5ModelTree(split_criterion="best_linear", model_features="subtree", smoothing=False),
    ]
)
def test_sklearn_compatible(estimator, check) -> None:
    check(estimator)
