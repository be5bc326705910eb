"""Training action models: fit a learner on n episodes, score it on a separate test set.

Learners are fitted on plain feature arrays (columns in the feature space's ``names`` order),
so prediction inside the optimiser's loop needs no DataFrame.

Duration models learn from successful episodes only (a failed execution has no meaningful
duration); failure models learn the success flag from all episodes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
import pandas as pd
from sklearn.base import clone

from hri_pipeline.features.base import FeatureSpace
from hri_pipeline.models import check_predictions


@dataclass(frozen=True)
class DurationScore:
    """Held-out accuracy of a duration model (the paper's Table I columns)."""

    n_train: int
    n_test: int
    mean_duration_s: float
    mae_s: float

    @property
    def relative_mae(self) -> float:
        return self.mae_s / self.mean_duration_s


def successful(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[frame["success"].astype(bool)]


def fit_duration_model(learner: Any, features: FeatureSpace, train: pd.DataFrame, target: str = "duration_s") -> Any:
    """A fitted clone of ``learner`` on the successful episodes of ``train``."""
    rows = successful(train)
    if len(rows) < 2:
        raise ValueError(f"only {len(rows)} successful training episodes: cannot fit a duration model")
    return clone(learner).fit(features.transform(rows), rows[target].to_numpy(float))


def score_duration_model(model: Any, features: FeatureSpace, test: pd.DataFrame, n_train: int, target: str = "duration_s") -> DurationScore:
    rows = successful(test)
    if len(rows) == 0:
        raise ValueError("no successful test episodes: cannot score a duration model")
    predicted = check_predictions(model.predict(features.transform(rows)), type(model).__name__)
    observed = rows[target].to_numpy(float)
    return DurationScore(n_train, len(rows), float(observed.mean()), float(np.mean(np.abs(predicted - observed))))


def learning_curve(
    learner: Any, features: FeatureSpace, train: pd.DataFrame, test: pd.DataFrame, sizes: Sequence[int]
) -> list[DurationScore]:
    """MAE(n) for models fitted on the first n training episodes."""
    return [
        score_duration_model(fit_duration_model(learner, features, train.iloc[:n]), features, test, n)
        for n in sizes
        if 2 <= n <= len(train)
    ]


def curve_sizes(n: int, n_points: int = 8, smallest: int = 25) -> list[int]:
    """Geometrically spaced training-set sizes up to n (n included)."""
    if n <= smallest:
        return [n]
    sizes = np.unique(np.geomspace(smallest, n, n_points).round().astype(int))
    return [int(s) for s in sizes]


def has_stabilised(maes: Sequence[float], tolerance: float, patience: int) -> bool:
    """The paper's criterion: the test error changed by < ``tolerance`` (relative) for
    ``patience`` consecutive additions of data."""
    if len(maes) <= patience:
        return False
    recent = np.asarray(maes[-(patience + 1) :], dtype=float)
    changes = np.abs(np.diff(recent)) / np.maximum(recent[:-1], 1e-12)
    return bool(np.all(changes < tolerance))
