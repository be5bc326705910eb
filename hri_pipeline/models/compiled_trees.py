"""Fitted scikit-learn classification trees and forests, read for one class's probability.

An optimiser asks a failure model about thousands of candidate rows per second, a hundred rows
at a time; scikit-learn's ``predict_proba`` then spends more on input validation, its forest's
thread pool and per-call normalisation than on the trees. ``CompiledTrees`` keeps each tree's
per-node share of the class (and its Laplace-corrected share, (s + 1) / (n + 2) of the node's
n training rows) precomputed, with every tree's nodes in one flat table, so a call is one
compiled pass (numba) that walks each row down each tree as ``Tree.apply`` does (float32 inputs
against the float64 thresholds, NaN where the tree learned to send it) and sums the leaves'
shares. The shares are computed with the same float operations, and summed over the trees in
the same order, as ``predict_proba``: the probabilities are identical, not merely close.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
from sklearn.ensemble import ExtraTreesClassifier, RandomForestClassifier
from sklearn.tree import DecisionTreeClassifier
from sklearn.utils import check_array


_KEPT: "weakref.WeakKeyDictionary[Any, dict[Any, tuple[tuple[Any, ...], CompiledTrees]]]" = weakref.WeakKeyDictionary()
"""Per fitted model and label: the trees compiled and the compilation, reused while the model
holds the same tree objects (a refit builds new ones, which are compiled anew); a refinement
makes new checks of one model many times (each relaxation is one)."""


@dataclass(frozen=True, eq=False)
class CompiledTrees:
    """Every tree's nodes in flat arrays, with per-node shares of one class; ``shares(X)`` is
    ``predict_proba(X)[:, class]``."""

    roots: np.ndarray
    """Per tree, the index of its root node in the flat arrays."""
    left: np.ndarray
    """Per node, its left child's flat index (-1: a leaf); ``right`` likewise."""
    right: np.ndarray
    feature: np.ndarray
    threshold: np.ndarray
    missing_left: np.ndarray
    """Per node, whether a NaN input goes left (as the tree learned)."""
    share: np.ndarray
    """Per node: the share of the class among the node's training weight."""
    laplace_share: np.ndarray
    """Per node: (share * n + 1) / (n + 2) with n the node's training rows."""

    @classmethod
    def of(cls, model: Any, label: Any) -> "CompiledTrees | None":
        """The compiled trees of a fitted single-output tree or random / extra-trees forest
        for the class ``label`` (compiled once per model and label while its trees are the
        same); None for any other model (or if it never saw ``label``)."""
        if isinstance(model, DecisionTreeClassifier) and model.n_outputs_ == 1:
            estimators = [model]
        elif isinstance(model, (RandomForestClassifier, ExtraTreesClassifier)) and model.n_outputs_ == 1:
            estimators = list(model.estimators_)
        else:
            return None
        classes = list(model.classes_)
        if label not in classes:
            return None
        trees = tuple(e.tree_ for e in estimators)
        kept = _KEPT.get(model, {}).get(label)
        if kept is not None and len(kept[0]) == len(trees) and all(a is b for a, b in zip(kept[0], trees)):
            return kept[1]
        compiled = cls._compile(estimators, classes.index(label))
        _KEPT.setdefault(model, {})[label] = (trees, compiled)
        return compiled

    @classmethod
    def _compile(cls, estimators: list[Any], column: int) -> "CompiledTrees":
        parts: dict[str, list[np.ndarray]] = {k: [] for k in ("left", "right", "feature", "threshold", "missing_left", "share", "laplace")}
        roots, offset = [], 0
        for estimator in estimators:
            tree = estimator.tree_
            nodes = tree.__getstate__()["nodes"]
            weights = tree.value[:, 0, :]
            total = weights.sum(axis=1)
            share = weights[:, column] / np.where(total == 0.0, 1.0, total)  # predict_proba's normaliser
            n = tree.n_node_samples
            roots.append(offset)
            for side in ("left", "right"):
                child = nodes[f"{side}_child"]
                parts[side].append(np.where(child < 0, -1, child + offset))
            parts["feature"].append(nodes["feature"])
            parts["threshold"].append(nodes["threshold"])
            parts["missing_left"].append(nodes["missing_go_to_left"].astype(bool))
            parts["share"].append(share)
            parts["laplace"].append((share * n + 1.0) / (n + 2.0))
            offset += tree.node_count
        flat = {k: np.ascontiguousarray(np.concatenate(v)) for k, v in parts.items()}
        return cls(np.array(roots, dtype=np.int64), flat["left"].astype(np.int64), flat["right"].astype(np.int64),
                   flat["feature"].astype(np.int64), flat["threshold"].astype(np.float64), flat["missing_left"],
                   flat["share"].astype(np.float64), flat["laplace"].astype(np.float64))

    def shares(self, X: np.ndarray, laplace: bool = False) -> np.ndarray:
        """The class's probability per row of ``X`` (as ``predict_proba``; with ``laplace``
        each tree's Laplace-corrected leaf share instead). Infinity raises and NaN is routed
        as scikit-learn does."""
        X = np.asarray(X)
        if not np.isfinite(X).all():
            check_array(X, ensure_all_finite="allow-nan")
        X32 = np.ascontiguousarray(X, dtype=np.float32)  # the trees split float32 inputs
        return _forest_shares(X32, self.roots, self.left, self.right, self.feature, self.threshold, self.missing_left,
                              self.laplace_share if laplace else self.share)


@numba.njit(cache=True, nogil=True)
def _forest_shares(X, roots, left, right, feature, threshold, missing_left, share):
    """Per row: the mean over the trees of its leaf's share, the trees summed in order."""
    out = np.empty(X.shape[0])
    for i in range(X.shape[0]):
        total = 0.0
        for root in roots:
            node = root
            while left[node] != -1:
                x = X[i, feature[node]]
                if np.isnan(x):
                    node = left[node] if missing_left[node] else right[node]
                elif x <= threshold[node]:
                    node = left[node]
                else:
                    node = right[node]
            total += share[node]
        out[i] = total / roots.shape[0]
    return out
