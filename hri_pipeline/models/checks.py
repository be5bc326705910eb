"""Sanity checks on learner outputs."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def check_predictions(y_pred: ArrayLike, name: str) -> np.ndarray:
    """Return ``y_pred`` as a float array; raise ValueError naming the learner on NaN/inf."""
    values = np.asarray(y_pred, dtype=np.float64)
    bad = ~np.isfinite(values)
    if bad.any():
        raise ValueError(
            f"learner {name!r} returned {int(bad.sum())} non-finite prediction(s) (NaN/inf) "
            f"out of {values.size}; check its training data and hyperparameters"
        )
    return values
