"""Learning curves of collection strategies on one test set, and the n at which each reaches a target."""

import numpy as np
import pandas as pd
import pytest
from sklearn.linear_model import LinearRegression

from hri_pipeline.features.base import RawFeatures
from hri_pipeline.pipeline.learning_curves import curve_grid, first_reaching, strategy_curves


def episodes(x: np.ndarray, noise: np.ndarray) -> pd.DataFrame:
    """Tiny synthetic episodes: duration 1 + 2 x plus noise, all successful."""
    return pd.DataFrame({"x": x, "duration_s": 1.0 + 2.0 * x + noise, "success": True})


def test_curves_score_prefixes_on_the_same_test_set():
    rng = np.random.default_rng(0)
    test = episodes(rng.uniform(0, 1, 40), np.zeros(40))
    noisy = episodes(rng.uniform(0, 1, 30), rng.normal(0, 0.5, 30))
    clean = episodes(rng.uniform(0, 1, 30), np.zeros(30))
    curves = strategy_curves(LinearRegression(), RawFeatures(["x"]), {"random": noisy, "active": clean}, test, [10, 20, 30])
    assert curves[["strategy", "n"]].values.tolist() == [["random", 10], ["random", 20], ["random", 30],
                                                         ["active", 10], ["active", 20], ["active", 30]]
    assert curves["mean_duration_s"].nunique() == 1  # one test set: one denominator
    assert np.allclose(curves["relative_mae"], curves["mae_s"] / curves["mean_duration_s"])
    assert (curves.loc[curves["strategy"] == "active", "mae_s"] < 1e-9).all()  # noise-free line: exact
    assert first_reaching(curves, 1e-6) == {"random": None, "active": 10}


def test_first_reaching_takes_the_smallest_n_at_or_below_the_target():
    curves = pd.DataFrame({"strategy": ["random"] * 4 + ["active"] * 4, "n": [25, 50, 75, 100] * 2,
                           "relative_mae": [0.09, 0.07, 0.08, 0.06, 0.08, 0.072, 0.05, 0.06]})
    assert first_reaching(curves, 0.072) == {"random": 50, "active": 50}
    assert first_reaching(curves, 0.06) == {"random": 100, "active": 75}


def test_curve_grid_ends_at_n():
    assert curve_grid(100, 25) == [25, 50, 75, 100]
    assert curve_grid(110, 25) == [25, 50, 75, 100, 110]
    assert curve_grid(10, 25) == [10]
    with pytest.raises(ValueError, match="step"):
        curve_grid(100, 0)
