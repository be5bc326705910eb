"""The headline metrics of a scenario's parent run: what a sweep summary and the MLflow compare
view show first. One list for all scenarios; a scenario logs the ones it has.

Add a metric here when a scenario gains a figure that belongs in the paper's tables.
"""

from __future__ import annotations

from fnmatch import fnmatchcase
from typing import Mapping

HEADLINE_METRICS: tuple[str, ...] = (
    # Table I (action_models): held-out MAE of each action's duration model
    "train/*.mae_s",
    "train/*.relative_mae",
    # Table III (refinement scenarios): greedy vs refined on the same episodes
    "eval/n_paired",
    "eval/t_g_s",
    "eval/t_s_s",
    "eval/improvement",
    "eval/p_value",
    "eval/success_greedy",
    "eval/success_refined",
    "eval/refine_wall_median_s",
    "oracle/share_of_oracle_gain",
    # Table II and Sec. V (subgoal assertion): collision prediction, approaches without / with
    "failure/accuracy",
    "assertion/n_episodes",
    "assertion/success_without",
    "assertion/success_with",
)
"""Metric names (``fnmatch`` patterns: ``*`` stands for an action name)."""


def headline_metrics(metrics: Mapping[str, float]) -> dict[str, float]:
    """The headline metrics among ``metrics``, in the order of ``HEADLINE_METRICS``."""
    out: dict[str, float] = {}
    for pattern in HEADLINE_METRICS:
        for name in sorted(metrics):
            if fnmatchcase(name, pattern) and name not in out:
                out[name] = metrics[name]
    return out
