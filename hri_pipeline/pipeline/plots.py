"""Figures that make learned models visible (logged as MLflow artifacts)."""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402


def prediction_over_parameter(
    predictor: Any, vary: str, low: float, high: float, fixed: Mapping[str, float], title: str, label: str | None = None
) -> Figure:
    """Paper Fig. 5: predicted duration while one action parameter varies in a fixed situation,
    Cartesian and (for angles) polar."""
    values = np.linspace(low, high, 721)
    columns = {name: np.full(values.shape, float(v)) for name, v in fixed.items()}
    columns[vary] = values
    predicted = np.asarray(predictor(columns), dtype=float)
    is_angle = "phi" in vary or (label or "").startswith("angle")
    figure = plt.figure(figsize=(10, 4.2) if is_angle else (6, 4.2))
    axis = figure.add_subplot(1, 2 if is_angle else 1, 1)
    axis.plot(np.degrees(values) if is_angle else values, predicted, color="tab:blue")
    axis.set_xlabel(f"{label or vary} ({'deg' if is_angle else 'parameter units'})")
    axis.set_ylabel("predicted duration (s)")
    axis.grid(alpha=0.3)
    fixed_text = ", ".join(f"{k}={v:g}" for k, v in fixed.items())
    axis.set_title(f"{title}\n{fixed_text}", fontsize=8)
    if is_angle:
        polar = figure.add_subplot(1, 2, 2, projection="polar")
        polar.plot(values, predicted, color="tab:blue")
        polar.set_title("polar: radius = predicted duration (s)", fontsize=9)
    figure.tight_layout()
    return figure


def learning_curve_plot(sizes: Sequence[int], maes: Sequence[float], mean_duration_s: float, title: str) -> Figure:
    """MAE on the held-out set against the number of training episodes."""
    return learning_curves_plot({"": (sizes, maes)}, mean_duration_s, title)


def learning_curves_plot(
    curves: Mapping[str, tuple[Sequence[int], Sequence[float]]],
    mean_duration_s: float,
    title: str,
    target_mae_s: float | None = None,
    log_x: bool = True,
) -> Figure:
    """MAE on one held-out set against the number of training episodes, one line per named
    curve (e.g. per collection strategy), with an optional target MAE as a dashed line."""
    figure, axis = plt.subplots(figsize=(6, 4))
    for label, (sizes, maes) in curves.items():
        axis.plot(sizes, maes, marker="o", markersize=3 if len(curves) > 1 else 6, label=label or None)
    if target_mae_s is not None:
        axis.axhline(target_mae_s, color="grey", ls="--", lw=1, label=f"target {100 * target_mae_s / mean_duration_s:.1f} %")
    if len(curves) > 1 or target_mae_s is not None:
        axis.legend(fontsize=8)
    if log_x:
        axis.set_xscale("log")
    axis.set_xlabel("training episodes n")
    axis.set_ylabel("test MAE (s)")
    right = axis.secondary_yaxis("right", functions=(lambda m: 100 * m / mean_duration_s, lambda p: p * mean_duration_s / 100))
    right.set_ylabel("% of mean duration")
    axis.grid(alpha=0.3, which="both")
    axis.set_title(title, fontsize=10)
    figure.tight_layout()
    return figure


def predicted_vs_observed(observed: np.ndarray, predicted: np.ndarray, title: str) -> Figure:
    figure, axis = plt.subplots(figsize=(4.5, 4.5))
    axis.scatter(observed, predicted, s=6, alpha=0.5)
    top = float(max(observed.max(), predicted.max()))
    axis.plot([0, top], [0, top], color="grey", lw=1)
    axis.set_xlabel("observed duration (s)")
    axis.set_ylabel("predicted duration (s)")
    axis.set_title(title, fontsize=10)
    figure.tight_layout()
    return figure


def close(figure: Figure) -> None:
    plt.close(figure)
