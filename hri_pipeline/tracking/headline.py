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
    # Table III and Sec. V (execution scenarios): every mode's success, each mode against the
    # baseline (McNemar, the paired improvement over both-succeeded episodes, all episodes)
    "eval/*.success_rate",
    "eval/*.asserted_rate",
    "compare/*.n",
    "compare/*.mcnemar_p",
    "compare/*.n_paired",
    "compare/*.t_baseline_s",
    "compare/*.t_mode_s",
    "compare/*.improvement",
    "compare/*.p_value",
    "compare/*.all_improvement",
    "compare/*.all_p_value",
    # beyond the paper: the energy each mode saves against the baseline, paired, and its p
    "compare/*.energy_saving",
    "compare/*.energy_p_value",
    "eval/refine_wall_median_s",
    "oracle/share_of_gain",
    "oracle/share_low",
    "oracle/share_high",
    # the oracle within the mode's risk policy (the grid points its checks and risk bound admit)
    "oracle/policy_share_of_gain",
    "oracle/policy_share_low",
    "oracle/policy_share_high",
    # Table II: the failure models' held-out accuracy
    "failure/*.accuracy",
    # active_learning: the n at which random and active collection reach Table I's relative MAE
    "active/*.n_random",
    "active/*.n_active",
    "active/*.ratio",
)
"""Metric names (``fnmatch`` patterns: ``*`` stands for an action or mode name)."""


def headline_metrics(metrics: Mapping[str, float]) -> dict[str, float]:
    """The headline metrics among ``metrics``, in the order of ``HEADLINE_METRICS``."""
    out: dict[str, float] = {}
    for pattern in HEADLINE_METRICS:
        for name in sorted(metrics):
            if fnmatchcase(name, pattern) and name not in out:
                out[name] = metrics[name]
    return out
