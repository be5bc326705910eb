"""Learning curves of collection strategies: MAE(n) of one learner on one held-out test set.

Each strategy's training data is a sequence of episodes whose first n are what that strategy
had collected after n episodes (random: episodes 0..n-1; active: its rounds so far), so the
curve at n scores the learner trained on that prefix. Every curve is scored on the same test
set, hence the same mean duration: relative MAE (MAE / mean test duration, the paper's Table I
figure) compares across strategies as MAE does.
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import pandas as pd

from hri_pipeline.pipeline.training import learning_curve

CURVE_COLUMNS = ("strategy", "n", "mae_s", "relative_mae", "mean_duration_s")


def strategy_curves(
    learner: Any, features: Any, trains: Mapping[str, pd.DataFrame], test: pd.DataFrame, sizes: Sequence[int]
) -> pd.DataFrame:
    """One row per strategy and training-set size n (those a strategy's data has): the test
    MAE of ``learner`` fitted on the strategy's first n episodes."""
    rows = [
        {"strategy": strategy, "n": s.n_train, "mae_s": s.mae_s, "relative_mae": s.relative_mae, "mean_duration_s": s.mean_duration_s}
        for strategy, train in trains.items()
        for s in learning_curve(learner, features, train, test, sizes)
    ]
    return pd.DataFrame(rows, columns=list(CURVE_COLUMNS))


def first_reaching(curves: pd.DataFrame, target_relative_mae: float) -> dict[str, int | None]:
    """Per strategy: the smallest n whose relative MAE is at most the target (None: never)."""
    out: dict[str, int | None] = {}
    for strategy, curve in curves.groupby("strategy", sort=False):
        reached = curve.loc[curve["relative_mae"] <= target_relative_mae, "n"]
        out[str(strategy)] = int(reached.min()) if len(reached) else None
    return out


def curve_grid(n_max: int, step: int) -> list[int]:
    """Training-set sizes step, 2 step, ... up to ``n_max`` (``n_max`` included)."""
    if step < 1 or n_max < 1:
        raise ValueError(f"curve sizes need step >= 1 and n >= 1, got step={step}, n={n_max}")
    sizes = list(range(step, n_max + 1, step))
    return sizes if sizes and sizes[-1] == n_max else sizes + [n_max]
