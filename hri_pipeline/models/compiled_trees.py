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
    """Per tree, the index of its root node in the flat table."""
    depths: np.ndarray
    """Per tree, its depth: the steps from the root to its deepest leaf."""
    nodes: np.ndarray
    """Per node, one 16-byte record (``NODE``): its threshold rounded down to float32 (for a
    float32 input x, x <= it exactly where x <= the float64 threshold), its children's flat
    indices (a leaf's are its own), the feature it splits and whether a NaN goes left."""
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
        nodes, shares, laplace, roots, depths, offset = [], [], [], [], [], 0
        for estimator in estimators:
            tree = estimator.tree_
            state = tree.__getstate__()["nodes"]
            weights = tree.value[:, 0, :]
            total = weights.sum(axis=1)
            share = weights[:, column] / np.where(total == 0.0, 1.0, total)  # predict_proba's normaliser
            n = tree.n_node_samples
            leaf = state["left_child"] < 0
            here = offset + np.arange(tree.node_count)
            record = np.zeros(tree.node_count, dtype=NODE)
            record["threshold"] = np.where(leaf, np.float32(np.inf), _round_down_to_float32(state["threshold"]))
            record["left"] = np.where(leaf, here, state["left_child"] + offset)
            record["right"] = np.where(leaf, here, state["right_child"] + offset)
            record["feature"] = np.where(leaf, 0, state["feature"])
            record["missing_left"] = state["missing_go_to_left"]
            roots.append(offset)
            depths.append(tree.max_depth)
            nodes.append(record)
            shares.append(share)
            laplace.append((share * n + 1.0) / (n + 2.0))
            offset += tree.node_count
        if offset >= np.iinfo(np.int32).max or estimators[0].n_features_in_ > np.iinfo(np.int16).max:
            raise ValueError(f"{offset} tree nodes or {estimators[0].n_features_in_} features do not fit the compiled table's "
                             "32-bit node and 16-bit feature indices")
        return cls(np.array(roots, dtype=np.int64), np.array(depths, dtype=np.int64), np.concatenate(nodes),
                   np.concatenate(shares).astype(np.float64), np.concatenate(laplace).astype(np.float64))

    def shares(self, X: np.ndarray, laplace: bool = False) -> np.ndarray:
        """The class's probability per row of ``X`` (as ``predict_proba``; with ``laplace``
        each tree's Laplace-corrected leaf share instead). Infinity raises and NaN is routed
        as scikit-learn does."""
        X = np.asarray(X)
        if not np.isfinite(X).all():
            check_array(X, ensure_all_finite="allow-nan")
        X32 = np.ascontiguousarray(X, dtype=np.float32)  # the trees split float32 inputs
        return _forest_shares(X32, self.roots, self.depths, self.nodes, self.laplace_share if laplace else self.share)


NODE = np.dtype([("threshold", np.float32), ("left", np.int32), ("right", np.int32), ("feature", np.int16),
                 ("missing_left", np.uint8), ("pad", np.uint8)])


def _round_down_to_float32(threshold: np.ndarray) -> np.ndarray:
    """The largest float32 at most each float64 threshold."""
    rounded = threshold.astype(np.float32)
    above = rounded.astype(np.float64) > threshold
    rounded[above] = np.nextafter(rounded[above], np.float32(-np.inf))
    return rounded


@numba.njit(cache=True, nogil=True)
def _forest_shares(X, roots, depths, nodes, share):
    """Per row: the mean over the trees of its leaf's share, each row's trees summed in order.
    Tree by tree, all rows a level at a time without branches (a leaf is its own child), so that
    the rows' independent steps overlap and a tree's upper nodes stay in the cache."""
    n = X.shape[0]
    total = np.zeros(n)
    node = np.empty(n, dtype=np.int64)
    for t in range(roots.shape[0]):
        node[:] = roots[t]
        for _ in range(depths[t]):
            for i in range(n):
                here = nodes[node[i]]
                x = X[i, here.feature]
                right = (x > here.threshold) | ((x != x) & (here.missing_left == 0))
                node[i] = here.left + np.int64(right) * (here.right - here.left)
        for i in range(n):
            total[i] += share[node[i]]
    return total / roots.shape[0]
