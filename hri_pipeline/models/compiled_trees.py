"""Fitted scikit-learn classification trees and forests, read for one class's probability.

An optimiser asks a failure model about thousands of candidate rows per second, a hundred rows
at a time; scikit-learn's ``predict_proba`` then spends more on input validation, its forest's
thread pool and per-call normalisation than on the trees. ``CompiledTrees`` keeps each tree's
per-node share of the class (and its Laplace-corrected share, (s + 1) / (n + 2) of the node's
n training rows) precomputed, so a call is one leaf lookup (``Tree.apply``) per tree and one
gather. The shares are computed with the same float operations, and summed over the trees in
the same order, as ``predict_proba``: the probabilities are identical, not merely close.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from sklearn.ensemble import ExtraTreesClassifier, RandomForestClassifier
from sklearn.tree import DecisionTreeClassifier
from sklearn.utils import check_array


@dataclass(frozen=True, eq=False)
class CompiledTrees:
    """Per-tree node shares of one class; ``shares(X)`` is ``predict_proba(X)[:, class]``."""

    trees: tuple[Any, ...]
    """The fitted ``sklearn.tree._tree.Tree`` objects (their ``apply`` finds each row's leaf)."""
    share: tuple[np.ndarray, ...]
    """Per tree, per node: the share of the class among the node's training weight."""
    laplace_share: tuple[np.ndarray, ...]
    """Per tree, per node: (share * n + 1) / (n + 2) with n the node's training rows."""

    @classmethod
    def of(cls, model: Any, label: Any) -> "CompiledTrees | None":
        """The compiled trees of a fitted single-output tree or random / extra-trees forest
        for the class ``label``; None for any other model (or if it never saw ``label``)."""
        if isinstance(model, DecisionTreeClassifier) and model.n_outputs_ == 1:
            estimators = [model]
        elif isinstance(model, (RandomForestClassifier, ExtraTreesClassifier)) and model.n_outputs_ == 1:
            estimators = list(model.estimators_)
        else:
            return None
        classes = list(model.classes_)
        if label not in classes:
            return None
        column = classes.index(label)
        shares, laplace = [], []
        for estimator in estimators:
            tree = estimator.tree_
            weights = tree.value[:, 0, :]
            total = weights.sum(axis=1)
            share = weights[:, column] / np.where(total == 0.0, 1.0, total)  # predict_proba's normaliser
            n = tree.n_node_samples
            shares.append(share)
            laplace.append((share * n + 1.0) / (n + 2.0))
        return cls(tuple(e.tree_ for e in estimators), tuple(shares), tuple(laplace))

    def shares(self, X: np.ndarray, laplace: bool = False) -> np.ndarray:
        """The class's probability per row of ``X`` (as ``predict_proba``; with ``laplace``
        each tree's Laplace-corrected leaf share instead). Infinity raises and NaN is routed
        as scikit-learn does."""
        X = np.asarray(X)
        if not np.isfinite(X).all():
            check_array(X, ensure_all_finite="allow-nan")
        X32 = np.ascontiguousarray(X, dtype=np.float32)  # the trees split float32 inputs
        per_node = self.laplace_share if laplace else self.share
        out = np.zeros(len(X32))
        for tree, share in zip(self.trees, per_node):
            out += share[tree.apply(X32)]
        return out / len(self.trees)
