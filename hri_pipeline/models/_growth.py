"""Growing an M5 tree: splits by standard-deviation reduction (SDR), vectorised per node."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._linear import fit_linear


@dataclass(frozen=True)
class Split:
    """The best split of one node: ``X[:, feature] <= threshold`` goes left."""

    feature: int
    threshold: float
    sdr: float


@dataclass(frozen=True)
class GrownTree:
    """The unpruned tree: structure arrays plus the training rows that reach each node."""

    feature: np.ndarray
    threshold: np.ndarray
    left: np.ndarray
    right: np.ndarray
    parent: np.ndarray
    rows: list[np.ndarray]


def best_split(X: np.ndarray, y: np.ndarray, min_samples_leaf: int) -> Split | None:
    """The split maximising SDR = sd(T) - sum_i |T_i|/|T| sd(T_i), over all features at once.

    Candidate thresholds lie between consecutive distinct sorted values, leaving at least
    ``min_samples_leaf`` rows on each side. Returns None when no split reduces the SD.
    """
    n = X.shape[0]
    m = max(int(min_samples_leaf), 1)
    if n < 2 * m:
        return None
    order = np.argsort(X, axis=0, kind="stable")
    xs = np.take_along_axis(X, order, axis=0)
    yc = y - y.mean()  # centring keeps the running variances accurate
    ys = yc[order]
    total1, total2 = float(yc.sum()), float(yc @ yc)
    s1 = np.cumsum(ys, axis=0)[m - 1 : n - m]  # left part holds the first m..n-m rows
    s2 = np.cumsum(ys * ys, axis=0)[m - 1 : n - m]
    n_left = np.arange(m, n - m + 1, dtype=np.float64)[:, None]
    n_right = n - n_left
    var_left = np.maximum(s2 / n_left - (s1 / n_left) ** 2, 0.0)
    var_right = np.maximum((total2 - s2) / n_right - ((total1 - s1) / n_right) ** 2, 0.0)
    weighted_sd = (n_left * np.sqrt(var_left) + n_right * np.sqrt(var_right)) / n
    distinct = xs[m - 1 : n - m] < xs[m : n - m + 1]
    weighted_sd = np.where(distinct, weighted_sd, np.inf)
    flat = int(np.argmin(weighted_sd))
    pos, feature = divmod(flat, X.shape[1])
    sdr = float(np.sqrt(max(total2 / n, 0.0)) - weighted_sd[pos, feature])
    if not np.isfinite(sdr) or sdr <= 1e-12 * (np.abs(y).max() + 1e-300):
        return None
    lo, hi = xs[m - 1 + pos, feature], xs[m + pos, feature]
    threshold = lo + (hi - lo) / 2.0
    if not threshold < hi:  # adjacent floats: the midpoint rounds up to hi
        threshold = lo
    return Split(feature=feature, threshold=float(threshold), sdr=sdr)


def _linear_split_error(X: np.ndarray, y: np.ndarray, split: Split, ridge_alpha: float) -> float:
    """Summed absolute residuals of least-squares fits on both sides of ``split``."""
    goes_left = X[:, split.feature] <= split.threshold
    every = np.ones(X.shape[1], dtype=bool)
    return sum(
        fit_linear(X[side], y[side], every, ridge_alpha=ridge_alpha, eliminate=False, penalty=1.0).abs_error
        for side in (goes_left, ~goes_left)
    )


def grow_tree(
    X: np.ndarray,
    y: np.ndarray,
    *,
    min_samples_split: int,
    min_samples_leaf: int,
    min_sd_fraction: float,
    max_depth: int | None,
    criterion: str = "sdr",
    ridge_alpha: float = 1e-6,
) -> GrownTree:
    """Split depth-first until a node has < ``min_samples_split`` rows, its SD is below
    ``min_sd_fraction`` of the root's, ``max_depth`` is reached, or no split helps.

    ``criterion``: ``"sdr"`` (M5) splits on the target; ``"residual_sdr"`` takes SD and SDR of
    the residuals of a least-squares fit of the node's rows; ``"best_linear"`` keeps whichever
    of those two splits leaves the smaller summed |residual| of linear fits on its two sides.
    """
    root_sd = float(y.std())
    all_features = np.ones(X.shape[1], dtype=bool)
    features: list[int] = []
    thresholds: list[float] = []
    lefts: list[int] = []
    rights: list[int] = []
    parents: list[int] = []
    rows: list[np.ndarray] = []
    depths: list[int] = []

    def new_node(node_rows: np.ndarray, parent: int, depth: int) -> int:
        for lst, value in ((features, -1), (thresholds, np.nan), (lefts, -1), (rights, -1)):
            lst.append(value)
        parents.append(parent)
        rows.append(node_rows)
        depths.append(depth)
        return len(rows) - 1

    stack = [new_node(np.arange(X.shape[0]), -1, 0)]
    while stack:
        node = stack.pop()
        idx = rows[node]
        node_y = y[idx]
        residuals = None
        if criterion != "sdr":
            fit = fit_linear(X[idx], node_y, all_features, ridge_alpha=ridge_alpha, eliminate=False, penalty=1.0)
            residuals = node_y - X[idx] @ fit.coef - fit.intercept
        sd = float((residuals if criterion == "residual_sdr" else node_y).std())
        if (
            idx.shape[0] < min_samples_split
            or sd <= 0.0
            or sd < min_sd_fraction * root_sd
            or (max_depth is not None and depths[node] >= max_depth)
        ):
            continue
        if criterion == "sdr":
            split = best_split(X[idx], node_y, min_samples_leaf)
        elif criterion == "residual_sdr":
            split = best_split(X[idx], residuals, min_samples_leaf)
        else:
            candidates = [best_split(X[idx], node_y, min_samples_leaf), best_split(X[idx], residuals, min_samples_leaf)]
            candidates = [c for c in candidates if c is not None]
            split = min(candidates, key=lambda c: _linear_split_error(X[idx], node_y, c, ridge_alpha), default=None)
        if split is None:
            continue
        goes_left = X[idx, split.feature] <= split.threshold
        features[node], thresholds[node] = split.feature, split.threshold
        lefts[node] = new_node(idx[goes_left], node, depths[node] + 1)
        rights[node] = new_node(idx[~goes_left], node, depths[node] + 1)
        stack.extend((rights[node], lefts[node]))  # left popped first: depth-first order
    return GrownTree(
        feature=np.asarray(features, dtype=np.intp),
        threshold=np.asarray(thresholds, dtype=np.float64),
        left=np.asarray(lefts, dtype=np.intp),
        right=np.asarray(rights, dtype=np.intp),
        parent=np.asarray(parents, dtype=np.intp),
        rows=rows,
    )
