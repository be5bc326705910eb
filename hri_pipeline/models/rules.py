"""Human-readable rules of a fitted learner (model trees, sklearn decision trees)."""

from __future__ import annotations

from collections.abc import Sequence

from sklearn.tree import BaseDecisionTree, export_text

from .model_tree import M5ModelTree


def rules_text(model: object, feature_names: Sequence[str] | None = None, precision: int = 3) -> str:
    """The model's rules as text; a one-line note for learners that have no rules."""
    if isinstance(model, M5ModelTree):
        return model.export_text(feature_names=feature_names, precision=precision)
    if isinstance(model, BaseDecisionTree):
        names = None if feature_names is None else [str(name) for name in feature_names]
        return export_text(model, feature_names=names, decimals=precision)
    return f"{type(model).__name__}: no rule representation (an ensemble or non-tree learner)"
