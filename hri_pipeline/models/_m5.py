"""M5 post-processing of a grown tree: node models, bottom-up pruning, smoothing folded into leaves."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ._flat_tree import FlatTree
from ._growth import GrownTree
from ._linear import LinearFit, adjusted_error, fit_linear


@dataclass(frozen=True)
class ModelOptions:
    """How node models are built and whether subtrees are pruned."""

    model_features: str  # "subtree" (M5: features tested or modelled below) or "all"
    pruning: bool
    need_internal_models: bool  # smoothing or pruning uses models at internal nodes
    ridge_alpha: float
    attribute_elimination: bool
    pruning_penalty: float


def install_models(tree: GrownTree, X: np.ndarray, y: np.ndarray, opts: ModelOptions) -> FlatTree:
    """Fit node models bottom-up; with pruning, replace a subtree by its node's model when
    the model's adjusted error is no worse than the subtree's; return the compacted tree."""
    n_nodes, p = tree.feature.shape[0], X.shape[1]
    is_leaf = tree.left < 0
    fits: list[LinearFit | None] = [None] * n_nodes
    referenced = np.zeros((n_nodes, p), dtype=bool)  # features in tests/models of the subtree
    abs_error = np.zeros(n_nodes)  # training |residual| sum of the (pruned) subtree
    n_params = np.zeros(n_nodes, dtype=np.intp)
    negligible = 1e-5 * float(y.std())
    for node in range(n_nodes - 1, -1, -1):  # children have larger ids than parents
        rows = tree.rows[node]
        left, right = tree.left[node], tree.right[node]
        if is_leaf[node]:
            candidates = np.full(p, opts.model_features == "all")
        elif not opts.need_internal_models:
            referenced[node] = referenced[left] | referenced[right]
            referenced[node, tree.feature[node]] = True
            continue
        else:
            candidates = referenced[left] | referenced[right]
            candidates[tree.feature[node]] = True
            if opts.model_features == "all":
                candidates[:] = True
        fit = fit_linear(
            X[rows], y[rows], candidates,
            ridge_alpha=opts.ridge_alpha,
            eliminate=opts.attribute_elimination,
            penalty=opts.pruning_penalty,
        )
        fits[node] = fit
        if is_leaf[node]:
            referenced[node] = fit.used
            abs_error[node], n_params[node] = fit.abs_error, fit.n_params
            continue
        sub_error = abs_error[left] + abs_error[right]
        sub_params = n_params[left] + n_params[right] + 1
        n = rows.shape[0]
        model_error = adjusted_error(fit.abs_error, n, fit.n_params, opts.pruning_penalty)
        if opts.pruning and (
            model_error <= adjusted_error(sub_error, n, sub_params, opts.pruning_penalty)
            or model_error < negligible  # exact fit: rounding noise must not keep the subtree
        ):
            is_leaf[node] = True
            referenced[node] = fit.used
            abs_error[node], n_params[node] = fit.abs_error, fit.n_params
        else:
            referenced[node] = candidates | fit.used
            abs_error[node], n_params[node] = sub_error, sub_params
    return _compact(tree, is_leaf, fits, X, y)


def _compact(tree: GrownTree, is_leaf: np.ndarray, fits: list[LinearFit | None], X: np.ndarray, y: np.ndarray) -> FlatTree:
    """Keep the nodes reachable through non-leaves, renumbered in depth-first preorder, with
    each node's training-target range and training-input box."""
    p = X.shape[1]
    order: list[int] = []
    stack = [0]
    while stack:
        node = stack.pop()
        order.append(node)
        if not is_leaf[node]:
            stack.extend((int(tree.right[node]), int(tree.left[node])))
    old = np.asarray(order, dtype=np.intp)
    new_id = np.full(tree.feature.shape[0], -1, dtype=np.intp)
    new_id[old] = np.arange(old.size)
    leaf = is_leaf[old]
    node_coef = np.zeros((old.size, p))
    node_intercept = np.zeros(old.size)
    for i, node in enumerate(old):
        fit = fits[node]
        if fit is not None:
            node_coef[i], node_intercept[i] = fit.coef, fit.intercept
    parent = np.where(old == 0, -1, new_id[np.maximum(tree.parent[old], 0)])
    return FlatTree(
        feature=np.where(leaf, -1, tree.feature[old]),
        threshold=np.where(leaf, np.nan, tree.threshold[old]),
        left=np.where(leaf, -1, new_id[tree.left[old]]),
        right=np.where(leaf, -1, new_id[tree.right[old]]),
        parent=parent,
        n_samples=np.asarray([tree.rows[node].shape[0] for node in old], dtype=np.intp),
        node_coef=node_coef,
        node_intercept=node_intercept,
        coef=node_coef.copy(),
        intercept=node_intercept.copy(),
        y_low=np.asarray([y[tree.rows[node]].min() for node in old]),
        y_high=np.asarray([y[tree.rows[node]].max() for node in old]),
        x_low=np.stack([X[tree.rows[node]].min(axis=0) for node in old]),
        x_high=np.stack([X[tree.rows[node]].max(axis=0) for node in old]),
    )


def fold_smoothing(tree: FlatTree, k: float) -> FlatTree:
    """Fold M5 smoothing into one linear model per node (leaves predict; an inner node
    predicts for rows outside its children's boxes, see ``FlatTree.predict``).

    M5 smooths a prediction on its way up: at each step p <- (n p + k q) / (n + k), with n
    the training rows of the node below and q the model of the node above. Every step is
    linear in (coef, intercept), so applying it to the node's model gives the same result.
    """
    coef, intercept = tree.coef.copy(), tree.intercept.copy()
    for start in range(tree.n_nodes):
        c, b = tree.node_coef[start].copy(), float(tree.node_intercept[start])
        node = start
        while tree.parent[node] >= 0:
            up, n = int(tree.parent[node]), float(tree.n_samples[node])
            c = (n * c + k * tree.node_coef[up]) / (n + k)
            b = (n * b + k * tree.node_intercept[up]) / (n + k)
            node = up
        coef[start], intercept[start] = c, b
    return replace(tree, coef=coef, intercept=intercept)
