"""Figures of a learned failure model: Fail/Success regions around the goal (paper Fig. 6)
and the confusion matrix (Table II)."""

from __future__ import annotations

from typing import Any, Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

def regions_figure(predictor: Any, spec: Mapping[str, Any], title: str, resolution: int = 161):
    """Predicted Success (green) / Fail (red) over two action parameters (``spec.vary``, from
    ``spec.low`` to ``spec.high``) with the others ``spec.fixed``; one panel per value of
    ``spec.panels`` (e.g. the start heading). Paper Fig. 6 for the ball approach."""
    (px, py), (lx, ly), (hx, hy) = spec["vary"], spec["low"], spec["high"]
    gx, gy = np.meshgrid(np.linspace(lx, hx, resolution), np.linspace(ly, hy, resolution))
    (panel_name, panel_values), = (spec.get("panels") or {"_": [None]}).items()
    figure, axes = plt.subplots(1, len(panel_values), figsize=(4.2 * len(panel_values), 4.0), squeeze=False)
    for axis, value in zip(axes[0], panel_values):
        columns = {k: np.full(gx.size, float(v)) for k, v in spec.get("fixed", {}).items()}
        columns[px], columns[py] = gx.ravel(), gy.ravel()
        if value is not None:
            columns[panel_name] = np.full(gx.size, float(value))
        success = np.asarray(predictor(columns)).astype(float).reshape(gx.shape)
        axis.pcolormesh(gx, gy, success, cmap=ListedColormap(["#e8a0a0", "#a0d8a0"]), vmin=0, vmax=1, shading="auto")
        for marker in spec.get("markers", []):
            axis.plot(marker[0], marker[1], marker=marker[2] if len(marker) > 2 else "o", color="black", ms=8)
        axis.set_aspect("equal")
        axis.set_title("" if value is None else f"{panel_name} = {float(value):.2f}", fontsize=9)
        axis.set_xlabel(px)
    axes[0][0].set_ylabel(py)
    figure.suptitle(f"{title}: predicted Success (green) / Fail (red)", fontsize=10)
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
