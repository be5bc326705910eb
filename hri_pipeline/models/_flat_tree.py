"""A binary tree with a linear model per node, stored as flat numpy arrays.

Node ``i`` is a leaf when ``left[i] == -1``. Rows go left when ``X[:, feature[i]] <=
threshold[i]``. ``node_coef``/``node_intercept`` hold each node's own (unsmoothed) linear
model; ``coef``/``intercept`` hold the model that predicts at each leaf (smoothed or not), and
``y_low``/``y_high`` (optional) the range of training targets reaching each node, within which
a leaf's prediction is kept, and ``x_low``/``x_high`` (optional) the box of training inputs
reaching each node: a row farther than ``x_tolerance`` outside its leaf's box is predicted by
the nearest ancestor whose box holds it (``outside_box="ancestor"``) or by the larger of that
ancestor's and its leaf's predictions (``"pessimistic"``), so that no leaf extrapolates its
linear model far beyond the rows it was fitted on.
Traversal is vectorised: all rows advance one level per step, leaves point to themselves.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

_CHUNK_ROWS = 1 << 16  # rows per traversal chunk (keeps the working set in cache)
_CACHED = ("_traversal_arrays", "max_depth")  # computed on first use, never pickled


@dataclass(frozen=True, eq=False)
class FlatTree:
    """Flat arrays of a fitted model tree; node 0 is the root, parents precede children."""

    feature: np.ndarray  # (n_nodes,) int, split feature (-1 at leaves)
    threshold: np.ndarray  # (n_nodes,) float, split threshold (nan at leaves)
    left: np.ndarray  # (n_nodes,) int, left child (-1 at leaves)
    right: np.ndarray  # (n_nodes,) int, right child (-1 at leaves)
    parent: np.ndarray  # (n_nodes,) int, parent (-1 at the root)
    n_samples: np.ndarray  # (n_nodes,) int, training rows reaching the node
    node_coef: np.ndarray  # (n_nodes, n_features) each node's own linear model
    node_intercept: np.ndarray  # (n_nodes,)
    coef: np.ndarray  # (n_nodes, n_features) prediction model (used at leaves)
    intercept: np.ndarray  # (n_nodes,)
    y_low: np.ndarray | None = None  # (n_nodes,) smallest training target at the node (None: no clipping)
    y_high: np.ndarray | None = None  # (n_nodes,) largest
    x_low: np.ndarray | None = None  # (n_nodes, n_features) smallest training input (None: leaves always predict)
    x_high: np.ndarray | None = None  # (n_nodes, n_features) largest
    x_tolerance: np.ndarray | None = None  # (n_features,) how far outside a box a row may lie
    outside_box: str = "ancestor"  # "ancestor" or "pessimistic" (see the module docstring)

    def __getstate__(self) -> dict:
        """Pickle the arrays only, not the traversal caches (models stay loadable by code
        that has no such caches)."""
        return {k: v for k, v in self.__dict__.items() if k not in _CACHED}

    @property
    def n_nodes(self) -> int:
        return int(self.feature.shape[0])

    @property
    def is_leaf(self) -> np.ndarray:
        return self.left < 0

    def leaves(self) -> np.ndarray:
        """Leaf node ids in depth-first (left before right) order."""
        return np.flatnonzero(self.is_leaf)

    def depths(self) -> np.ndarray:
        """Depth of every node (root = 0)."""
        depth = np.zeros(self.n_nodes, dtype=np.intp)
        for i in range(1, self.n_nodes):  # parents precede children
            depth[i] = depth[self.parent[i]] + 1
        return depth

    @cached_property
    def max_depth(self) -> int:
        return int(self.depths().max())

    def path(self, node: int) -> list[tuple[int, bool]]:
        """``(ancestor, went_left)`` pairs from the root down to ``node``."""
        steps: list[tuple[int, bool]] = []
        while self.parent[node] >= 0:
            up = int(self.parent[node])
            steps.append((up, bool(self.left[up] == node)))
            node = up
        return steps[::-1]

    @cached_property
    def _traversal_arrays(self) -> tuple[np.ndarray, ...]:
        """Arrays in which leaves send every row to themselves (threshold +inf, own id);
        computed once (the tree is immutable), as is ``max_depth``."""
        leaf = self.is_leaf
        own = np.arange(self.n_nodes, dtype=np.intp)
        feature = np.where(leaf, 0, self.feature).astype(np.intp)
        threshold = np.where(leaf, np.inf, self.threshold)
        left = np.where(leaf, own, self.left).astype(np.intp)
        right = np.where(leaf, own, self.right).astype(np.intp)
        return feature, threshold, left, right

    def apply(self, X: np.ndarray) -> np.ndarray:
        """Leaf id reached by each row of ``X`` (shape (n, n_features))."""
        X = np.ascontiguousarray(X, dtype=np.float64)
        out = np.empty(X.shape[0], dtype=np.intp)
        arrays = self._traversal_arrays
        depth = self.max_depth
        for start in range(0, X.shape[0], _CHUNK_ROWS):
            out[start : start + _CHUNK_ROWS] = _descend(X[start : start + _CHUNK_ROWS], arrays, depth)
        return out

    def predicting_node(self, rows: np.ndarray, node: np.ndarray) -> np.ndarray:
        """The node whose model predicts each row: its leaf ``node``, or (with boxes) the
        nearest ancestor whose training-input box holds the row within ``x_tolerance``."""
        if self.x_low is None:
            return node
        for _ in range(self.max_depth):
            outside = ((rows < self.x_low[node] - self.x_tolerance) | (rows > self.x_high[node] + self.x_tolerance)).any(axis=1)
            climb = outside & (node > 0)
            if not climb.any():
                break
            node = np.where(climb, self.parent[node], node)
        return node

    def predict(self, X: np.ndarray) -> np.ndarray:
        """Tree traversal plus one dot product with the predicting node's model (see
        ``predicting_node`` and ``outside_box``), clipped into its training-target range when
        the tree has one."""
        X = np.ascontiguousarray(X, dtype=np.float64)
        out = np.empty(X.shape[0], dtype=np.float64)
        arrays = self._traversal_arrays
        depth = self.max_depth
        for start in range(0, X.shape[0], _CHUNK_ROWS):
            rows = X[start : start + _CHUNK_ROWS]
            leaf = _descend(rows, arrays, depth)
            node = self.predicting_node(rows, leaf)
            predicted = self._node_predictions(rows, node)
            if self.outside_box == "pessimistic" and (node != leaf).any():
                predicted = np.maximum(predicted, self._node_predictions(rows, leaf))
            out[start : start + _CHUNK_ROWS] = predicted
        return out

    def _node_predictions(self, rows: np.ndarray, node: np.ndarray) -> np.ndarray:
        """Each row by the linear model of its ``node``, clipped into the node's target range."""
        predicted = np.einsum("ij,ij->i", rows, self.coef[node]) + self.intercept[node]
        if self.y_low is not None:
            predicted = np.clip(predicted, self.y_low[node], self.y_high[node])
        return predicted


def _descend(rows: np.ndarray, arrays: tuple[np.ndarray, ...], depth: int) -> np.ndarray:
    """Move all ``rows`` (C-contiguous) down ``depth`` levels at once; return the leaf ids."""
    feature, threshold, left, right = arrays
    flat = rows.ravel()
    offsets = np.arange(0, flat.shape[0], rows.shape[1], dtype=np.intp)
    node = np.zeros(rows.shape[0], dtype=np.intp)
    for _ in range(depth):
        go_left = flat[offsets + feature[node]] <= threshold[node]
        node = np.where(go_left, left[node], right[node])
    return node
