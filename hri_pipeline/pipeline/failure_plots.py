"""Figures of a learned failure model: Fail/Success regions around the goal (paper Fig. 6)
and the confusion matrix (Table II)."""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

HEADINGS = (("facing the goal", None), ("along the goal heading", 0.0), ("against the goal heading", np.pi))


def regions_figure(model: Any, features: Any, extent_m: float, title: str, resolution: int = 161):
    """Predicted Success (green) / Fail (red) for start positions around a goal pose at the
    origin heading +x, for three start headings; the goal (robot) is drawn as an arrow."""
    xs = np.linspace(-extent_m, extent_m, resolution)
    gx, gy = np.meshgrid(xs, xs)
    figure, axes = plt.subplots(1, len(HEADINGS), figsize=(4.2 * len(HEADINGS), 4.0))
    offset = float(getattr(features, "goal_offset_m", 0.0))
    for axis, (label, heading) in zip(axes, HEADINGS):
        phi = np.arctan2(-gy, -offset - gx) if heading is None else np.full_like(gx, heading)
        columns = {"x": gx.ravel(), "y": gy.ravel(), "phi": phi.ravel(), "v": np.zeros(gx.size),
                   "x_g": np.zeros(gx.size), "y_g": np.zeros(gx.size), "phi_g": np.zeros(gx.size), "v_g": np.zeros(gx.size)}
        success = np.asarray(model.predict(features.transform(columns))).astype(float).reshape(gx.shape)
        axis.pcolormesh(gx, gy, success, cmap=ListedColormap(["#e8a0a0", "#a0d8a0"]), vmin=0, vmax=1, shading="auto")
        axis.add_patch(plt.Circle((0.0, 0.0), 0.11, color="orange", zorder=3))
        axis.arrow(-offset - 0.25, 0.0, 0.2, 0.0, width=0.04, color="black", zorder=4)
        axis.set_aspect("equal")
        axis.set_title(f"start heading: {label}", fontsize=9)
        axis.set_xlabel("x (m), ball at origin")
    axes[0].set_ylabel("y (m)")
    figure.suptitle(f"{title}: predicted Success (green) / Fail (red) by start position", fontsize=10)
    figure.tight_layout()
    return figure


def confusion_figure(table: pd.DataFrame, title: str):
    cells = table.set_index("predicted").loc[["Fail", "Success"], ["Fail", "Success"]].to_numpy(float)
    figure, axis = plt.subplots(figsize=(4, 3.4))
    axis.imshow(cells, cmap="Blues", vmin=0, vmax=100)
    for i in range(2):
        for j in range(2):
            axis.text(j, i, f"{cells[i, j]:.1f} %", ha="center", va="center")
    axis.set_xticks([0, 1], ["Fail", "Success"])
    axis.set_yticks([0, 1], ["Fail", "Success"])
    axis.set_xlabel("observed")
    axis.set_ylabel("predicted")
    axis.set_title(title, fontsize=10)
    figure.tight_layout()
    return figure


def close(figure) -> None:
    plt.close(figure)
