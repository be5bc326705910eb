"""The measured Pareto front of a sweep over an objective weight (``--multirun
'scenario.objective.energy_j=0,0.5,1'``): per weight, the mean executed duration and energy of
each mode that refines for the swept objective, beside the scenario's baseline mode (the
duration-only refinement), from the executions of each job, not from predictions.

A job's parent run carries what is needed: its overrides (which weight), its flattened
config as params (``scenario.baseline``, which modes have an objective of their own) and its
metrics (``eval/<mode>.mean_duration_s``, ``eval/<mode>.mean_energy_j``,
``eval/<mode>.success_rate``, and the paired ``compare/<mode>.*`` against the baseline).
"""

from __future__ import annotations

import re
from typing import Any, Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from hri_pipeline.pipeline.run_identity import overrides_of  # noqa: E402

WEIGHT_KEY = re.compile(r"^scenario\.(?:modes\.(?P<mode>[^.]+)\.)?objective\.(?P<criterion>[^.]+)$")
"""An objective weight: the scenario's (``scenario.objective.energy_j``, used by every mode
without an objective of its own) or one mode's (``scenario.modes.<mode>.objective.energy_j``)."""
BASELINE_LABEL = "duration only"
COLUMNS = ("weights", "mode", "n", "success_rate", "mean_duration_s", "mean_energy_j", "n_paired",
           "time_cost_pct", "time_p", "energy_saving_pct", "energy_p", "non_dominated")


def non_dominated(duration: Sequence[float], energy: Sequence[float]) -> np.ndarray:
    """Per point, whether no other point is at least as short and as frugal and strictly
    better in one of the two (both criteria minimised; equal points do not dominate each other)."""
    t, e = np.asarray(duration, dtype=float), np.asarray(energy, dtype=float)
    no_worse = (t[None, :] <= t[:, None]) & (e[None, :] <= e[:, None])
    better = (t[None, :] < t[:, None]) | (e[None, :] < e[:, None])
    return ~np.any(no_worse & better, axis=1)


def _key(override: str) -> str:
    """An override's config path without Hydra's ``+``/``++``/``~`` prefix."""
    return override.lstrip("+~")


def swept(overrides: Sequence[Mapping[str, str]]) -> tuple[list[str], list[str]]:
    """The config paths whose overridden values differ between the runs: the objective weights,
    and the others."""
    given = [{_key(k): v for k, v in o.items()} for o in overrides]
    keys = sorted({k for o in given for k in o})
    differing = [k for k in keys if len({o.get(k) for o in given}) > 1]
    return [k for k in differing if WEIGHT_KEY.match(k)], [k for k in differing if not WEIGHT_KEY.match(k)]


def why_no_front(runs: Sequence[Any]) -> str:
    """Why a sweep that varies a weight has no front: it varies something else too (a seed, an
    optimizer), and one front holds one configuration's weights; empty otherwise."""
    weights, others = swept([overrides_of(r.data.tags) for r in runs if r.info.status == "FINISHED"])
    if weights and others:
        return (f"no Pareto front: the sweep varies {', '.join(others)} besides the weights {', '.join(weights)} "
                f"(sweep the weights alone, once per {others[0]})")
    return ""


def swept_modes(params: Mapping[str, str], weights: Sequence[str]) -> list[str]:
    """The modes of a run whose objective the swept ``weights`` set: a mode's own weight sets
    that mode; a scenario weight every mode without an objective of its own, except the baseline."""
    modes = sorted({k.split(".")[2] for k in params if k.startswith("scenario.modes.")})
    own = {m for m in modes if any(k.startswith(f"scenario.modes.{m}.objective.") for k in params)}
    found: set[str] = set()
    for key in weights:
        mode = WEIGHT_KEY.match(key).group("mode")  # type: ignore[union-attr]
        found |= {mode} if mode else set(modes) - own - {params.get("scenario.baseline")}
    return sorted(found)


def _point(metrics: Mapping[str, float], mode: str) -> dict[str, float]:
    """A mode's executed means and its paired comparison with the baseline (NaN where absent)."""
    get = lambda name: float(metrics.get(name, float("nan")))  # noqa: E731
    return {
        "n": get("eval/n_episodes"),
        "success_rate": get(f"eval/{mode}.success_rate"),
        "mean_duration_s": get(f"eval/{mode}.mean_duration_s"),
        "mean_energy_j": get(f"eval/{mode}.mean_energy_j"),
        "n_paired": get(f"compare/{mode}.n_paired"),
        "time_cost_pct": -100 * get(f"compare/{mode}.improvement"),
        "time_p": get(f"compare/{mode}.p_value"),
        "energy_saving_pct": 100 * get(f"compare/{mode}.energy_saving"),
        "energy_p": get(f"compare/{mode}.energy_p_value"),
    }


def front_table(runs: Sequence[Any]) -> pd.DataFrame | None:
    """One row per weight and swept mode of the sweep's finished ``runs`` (MLflow runs: tags,
    params, metrics), and one for the baseline mode (its means over the runs, which execute the
    same episodes with the same duration-only objective) first, then by weight;
    ``non_dominated`` marks the front. ``None`` when the sweep varies no objective weight, or
    something besides the weights (``why_no_front``)."""
    done = [r for r in runs if r.info.status == "FINISHED"]
    weights, others = swept([overrides_of(r.data.tags) for r in done])
    if not weights or others:
        return None
    rows, baselines = [], []
    for run in done:
        params, metrics = run.data.params, run.data.metrics
        label = ", ".join(f"{WEIGHT_KEY.match(k).group('criterion')}={params.get(k, '')}" for k in weights)  # type: ignore[union-attr]
        order = tuple(_number(params.get(k)) for k in weights)
        modes = swept_modes(params, weights)
        rows += [{"weights": label, "mode": m, "order": order, **_point(metrics, m)} for m in modes]
        baseline = params.get("scenario.baseline")
        if baseline and baseline not in modes:
            baselines.append({"weights": BASELINE_LABEL, "mode": baseline, **_point(metrics, baseline)})
    if baselines:
        mean = pd.DataFrame(baselines).groupby(["weights", "mode"], as_index=False).mean(numeric_only=True)
        rows += mean.assign(order=[()] * len(mean), time_cost_pct=0.0, energy_saving_pct=0.0, time_p=np.nan,
                            energy_p=np.nan).to_dict("records")
    table = pd.DataFrame(sorted(rows, key=lambda r: (len(r["order"]) > 0, r["order"], r["mode"])))
    table["non_dominated"] = non_dominated(table["mean_duration_s"], table["mean_energy_j"])
    return table[list(COLUMNS)]


def _number(value: Any) -> float:
    """A weight's value as a number, for ordering (NaN if it is none)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return float("nan")


def front_figure(table: pd.DataFrame, title: str) -> Figure:
    """Mean executed energy over mean executed duration, one point per row of ``front_table``:
    the baseline a star, the non-dominated points filled and joined, dominated points hollow."""
    figure, axis = plt.subplots(figsize=(6.4, 4.6))
    front = table[table["non_dominated"]].sort_values("mean_duration_s")
    axis.plot(front["mean_duration_s"], front["mean_energy_j"], color="tab:blue", lw=1, zorder=1,
              drawstyle="steps-post", label="measured Pareto front")
    for i, row in enumerate(table.itertuples()):
        is_baseline = row.weights == BASELINE_LABEL
        axis.scatter(row.mean_duration_s, row.mean_energy_j, s=110 if is_baseline else 45, zorder=2,
                     marker="*" if is_baseline else "o", edgecolors="tab:red" if is_baseline else "tab:blue",
                     facecolors=("tab:red" if is_baseline else "tab:blue") if row.non_dominated else "white")
        text = f"{row.mode} ({BASELINE_LABEL})" if is_baseline else row.weights
        axis.annotate(text, (row.mean_duration_s, row.mean_energy_j), fontsize=7, xytext=(4, 4 if i % 2 else -10),
                      textcoords="offset points")  # labels alternate above and below: close points stay legible
    axis.set_xlabel("mean executed duration (s)")
    axis.set_ylabel("mean executed energy (J)")
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)
    axis.set_title(title, fontsize=9)
    figure.tight_layout()
    return figure


def close(figure: Figure) -> None:
    plt.close(figure)
