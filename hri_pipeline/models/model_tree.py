"""M5 / M5' model tree regressor (Quinlan 1992; Wang & Witten 1997), scikit-learn compatible.

Growing splits nodes by standard-deviation reduction. Each node gets a ridge linear model
(over all features, or as in Quinlan's M5 over the features tested or modelled in its
subtree), simplified by greedy attribute elimination with M5's adjusted error
``(n + v) / (n - v) * MAE``. Pruning replaces a subtree by
its node's model when that is no worse by the same estimate. Smoothing (M5, constant k) is
folded into one linear model per leaf, so ``predict`` is a vectorised traversal plus a dot
product.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, RegressorMixin
from sklearn.utils.validation import check_is_fitted, validate_data

from ._flat_tree import FlatTree
from ._growth import grow_tree
from ._m5 import ModelOptions, fold_smoothing, install_models
from ._rules import tree_rules

_MODEL_FEATURES = ("subtree", "all")
_SPLIT_CRITERIA = ("sdr", "residual_sdr", "best_linear")
_OUTSIDE_LEAF_BOX = ("leaf", "ancestor", "pessimistic")


class M5ModelTree(RegressorMixin, BaseEstimator):
    """Model tree with linear models at the leaves (M5').

    Parameters
    ----------
    min_samples_split : a node with fewer rows becomes a leaf.
    min_samples_leaf : each side of a split keeps at least this many rows.
    min_sd_fraction : a node whose target SD is below this fraction of the root's is a leaf.
    split_criterion : ``"sdr"`` (M5: SD reduction of the target), ``"residual_sdr"`` (SD and
        its reduction of the residuals of the node's least-squares fit: splits go where a line
        does not fit; poor when a split flips a slope) or ``"best_linear"`` (of those two SDR
        splits, the one whose two sides are fitted better by least squares; ~2x fit time).
        The last two are extensions, not M5.
    max_depth : optional depth limit (None: unlimited).
    pruning : prune bottom-up by M5's adjusted error.
    smoothing : M5 smoothing along the root-to-leaf path, constant ``smoothing_k``.
    smoothing_k : the smoothing constant k (M5: 15).
    model_features : ``"all"`` (every node, leaves included, regresses on all features, then
        attribute elimination) or ``"subtree"`` (Quinlan's M5: a node's model uses the features
        tested or modelled in its subtree, so grown leaves start as constants; with large
        leaves this is little better than a constant-leaf tree).
    attribute_elimination : greedily drop model attributes while the adjusted error does not rise.
    pruning_penalty : ``c`` in the estimate ``(n + c v) / (n - v) * MAE`` (M5: 1, Weka: 2).
    ridge_alpha : ridge penalty ``alpha * n`` on standardised features (numerical safety).
    clip_to_leaf_range : keep each prediction within the training targets of the leaf it
        reaches. A leaf's linear model, fitted on few rows, can run far off between and beyond
        them (a goto_pose leaf predicted -1.7 s for a 5 s drive), and an optimiser finds exactly
        such points. Not M5; Cubist bounds its rules' predictions likewise.
    outside_leaf_box : how a row is predicted that lies outside the box of training inputs of
        the leaf it reaches (by more than ``box_margin`` times a feature's training range).
        A leaf split off by one feature spans the whole range of the others, and its few rows
        may cover a small part of it: a goto_pose leaf fitted on drives of 3-3.8 m predicted
        4.7 s for 6 m drives that took 8 s. ``"leaf"``: by its leaf (M5); ``"ancestor"``: by
        the nearest ancestor whose box holds it (the root at last); ``"pessimistic"``: by the
        larger of the two, for costs an optimiser minimises, which must not find a faster
        execution where no leaf has seen one (neither extrapolation is reliable: the
        ancestor's averages over other inputs). Features constant in training never leave
        the box. Not M5.
    box_margin : the tolerance of the box test, as a fraction of each feature's training range.

    Attributes
    ----------
    tree_ : FlatTree with the flat node arrays and leaf models.
    n_features_in_, feature_names_in_ (when fitted on a DataFrame), n_leaves_, depth_, n_nodes_.
    """

    def __init__(
        self,
        min_samples_split: int = 8,
        min_samples_leaf: int = 4,
        min_sd_fraction: float = 0.05,
        split_criterion: str = "sdr",
        max_depth: int | None = None,
        pruning: bool = True,
        smoothing: bool = True,
        smoothing_k: float = 15.0,
        model_features: str = "all",
        attribute_elimination: bool = True,
        pruning_penalty: float = 1.0,
        ridge_alpha: float = 1e-6,
        clip_to_leaf_range: bool = True,
        outside_leaf_box: str = "pessimistic",
        box_margin: float = 0.05,
    ) -> None:
        self.min_samples_split = min_samples_split
        self.min_samples_leaf = min_samples_leaf
        self.min_sd_fraction = min_sd_fraction
        self.split_criterion = split_criterion
        self.max_depth = max_depth
        self.pruning = pruning
        self.smoothing = smoothing
        self.smoothing_k = smoothing_k
        self.model_features = model_features
        self.attribute_elimination = attribute_elimination
        self.pruning_penalty = pruning_penalty
        self.ridge_alpha = ridge_alpha
        self.clip_to_leaf_range = clip_to_leaf_range
        self.outside_leaf_box = outside_leaf_box
        self.box_margin = box_margin

    def _check_params(self) -> None:
        def need(ok: bool, what: str) -> None:
            if not ok:
                raise ValueError(f"M5ModelTree: {what}")

        need(isinstance(self.min_samples_split, Integral) and self.min_samples_split >= 2,
             f"min_samples_split must be an int >= 2, got {self.min_samples_split!r}")
        need(isinstance(self.min_samples_leaf, Integral) and self.min_samples_leaf >= 1,
             f"min_samples_leaf must be an int >= 1, got {self.min_samples_leaf!r}")
        need(self.max_depth is None or (isinstance(self.max_depth, Integral) and self.max_depth >= 0),
             f"max_depth must be None or an int >= 0, got {self.max_depth!r}")
        for name in ("min_sd_fraction", "smoothing_k", "pruning_penalty", "ridge_alpha", "box_margin"):
            value = getattr(self, name)
            need(isinstance(value, Real) and not isinstance(value, bool) and np.isfinite(value) and value >= 0,
                 f"{name} must be a finite number >= 0, got {value!r}")
        need(isinstance(self.clip_to_leaf_range, bool), f"clip_to_leaf_range must be a bool, got {self.clip_to_leaf_range!r}")
        need(self.outside_leaf_box in _OUTSIDE_LEAF_BOX,
             f"outside_leaf_box must be one of {_OUTSIDE_LEAF_BOX}, got {self.outside_leaf_box!r}")
        need(self.split_criterion in _SPLIT_CRITERIA,
             f"split_criterion must be one of {_SPLIT_CRITERIA}, got {self.split_criterion!r}")
        need(self.model_features in _MODEL_FEATURES,
             f"model_features must be one of {_MODEL_FEATURES}, got {self.model_features!r}")

    def fit(self, X, y) -> M5ModelTree:
        """Grow, (optionally) prune and smooth the tree on ``X`` (n, d) and ``y`` (n,)."""
        self._check_params()
        X, y = validate_data(self, X, y, dtype=np.float64, y_numeric=True)
        y = np.asarray(y, dtype=np.float64)
        grown = grow_tree(
            X, y,
            min_samples_split=int(self.min_samples_split),
            min_samples_leaf=int(self.min_samples_leaf),
            min_sd_fraction=float(self.min_sd_fraction),
            max_depth=None if self.max_depth is None else int(self.max_depth),
            criterion=self.split_criterion,
            ridge_alpha=float(self.ridge_alpha),
        )
        opts = ModelOptions(
            model_features=self.model_features,
            pruning=bool(self.pruning),
            need_internal_models=bool(self.pruning or self.smoothing or self.outside_leaf_box != "leaf"),
            ridge_alpha=float(self.ridge_alpha),
            attribute_elimination=bool(self.attribute_elimination),
            pruning_penalty=float(self.pruning_penalty),
        )
        tree = install_models(grown, X, y, opts)
        if self.smoothing:
            tree = fold_smoothing(tree, float(self.smoothing_k))
        if not self.clip_to_leaf_range:
            tree = replace(tree, y_low=None, y_high=None)
        if self.outside_leaf_box == "leaf":
            tree = replace(tree, x_low=None, x_high=None)
        else:
            width = tree.x_high[0] - tree.x_low[0]
            tolerance = np.where(width > 0, float(self.box_margin) * width, np.inf)
            tree = replace(tree, x_tolerance=tolerance, outside_box=self.outside_leaf_box)
        self.tree_: FlatTree = tree
        self.n_nodes_ = tree.n_nodes
        self.n_leaves_ = int(tree.is_leaf.sum())
        self.depth_ = tree.max_depth
        return self

    def predict(self, X) -> np.ndarray:
        """Predicted targets, shape (n,).

        A plain, finite float64 array of the fitted width (the optimiser's hot path) skips
        scikit-learn's input validation, which costs more than the prediction itself."""
        check_is_fitted(self)
        if not self._is_clean_array(X):
            X = validate_data(self, X, dtype=np.float64, reset=False)
        return self.tree_.predict(X)

    def _is_clean_array(self, X) -> bool:
        return (
            type(X) is np.ndarray
            and X.dtype == np.float64
            and X.ndim == 2
            and X.shape[0] > 0
            and X.shape[1] == self.n_features_in_
            and not hasattr(self, "feature_names_in_")
            and bool(np.isfinite(X).all())
        )

    def apply(self, X) -> np.ndarray:
        """Index (into ``tree_`` arrays) of the leaf each row reaches."""
        check_is_fitted(self)
        X = validate_data(self, X, dtype=np.float64, reset=False)
        return self.tree_.apply(X)

    def export_text(
        self,
        feature_names: Sequence[str] | None = None,
        precision: int = 3,
        target_name: str = "y",
    ) -> str:
        """One rule per leaf, e.g. ``IF angle_at > 0.52 AND dist <= 2.1 THEN time = 0.91*dist
        + 0.43*angle_at - 0.02*v + 1.20  [n=41]``; terms that round to 0 are omitted."""
        check_is_fitted(self)
        if feature_names is None:
            feature_names = getattr(self, "feature_names_in_", None)
        if feature_names is None:
            feature_names = [f"x{i}" for i in range(self.n_features_in_)]
        names = [str(name) for name in feature_names]
        if len(names) != self.n_features_in_:
            raise ValueError(f"feature_names has {len(names)} names, the model has {self.n_features_in_} features")
        return tree_rules(self.tree_, names, target_name, int(precision))
