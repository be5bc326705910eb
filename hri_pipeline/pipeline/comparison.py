"""Comparing execution modes on the same episodes, counting every episode.

A mode is compared with the scenario's baseline mode three ways:

- **success**: n episodes, each mode's success rate, and an exact McNemar test on the
  discordant pairs (episodes that exactly one of the two modes completed);
- **paired** (the paper's Table III figure): over the ``n_paired`` episodes where both
  succeeded, the mean times, the improvement 1 - mean(t_m / t_b) and a paired t-test;
- **all episodes**: a failed episode costs its time until failure plus ``retry_penalty_s``,
  so a mode cannot look faster by failing, as long as the penalty is at least a completed
  episode's time (``cheap_failure_warning`` says when it is not); the same improvement and
  t-test over every episode;
- **energy** (where the table has ``energy_j``): over the same paired episodes, the mean
  energies, the saving 1 - mean(e_m / e_b) and its paired t-test.

The oracle's share of the gain (``oracle_share``) is bootstrapped over episodes.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd
from scipy import stats


def mcnemar_exact(only_first: int, only_second: int) -> float:
    """Two-sided exact McNemar p: the discordant pairs are Binomial(b + c, 1/2) under H0."""
    n = only_first + only_second
    if n == 0:
        return 1.0
    return float(stats.binomtest(min(only_first, only_second), n, 0.5).pvalue)


def paired_improvement(t_baseline: np.ndarray, t_mode: np.ndarray) -> tuple[float, float]:
    """1 - mean(t_mode / t_baseline) and the paired t-test's p (NaN with fewer than 2 pairs)."""
    if len(t_baseline) == 0:
        return float("nan"), float("nan")
    improvement = float(1.0 - np.mean(t_mode / t_baseline))
    if len(t_baseline) < 2 or np.allclose(t_mode - t_baseline, (t_mode - t_baseline)[0]):
        return improvement, float("nan")
    return improvement, float(stats.ttest_rel(t_mode, t_baseline).pvalue)


def all_episodes_cost(duration_s: np.ndarray, success: np.ndarray, retry_penalty_s: float) -> np.ndarray:
    """Each execution's time, a failed one's plus ``retry_penalty_s`` (the all-episodes figure)."""
    return np.asarray(duration_s, dtype=float) + retry_penalty_s * ~np.asarray(success, dtype=bool)


def cheap_failure_warning(table: pd.DataFrame, retry_penalty_s: float) -> str | None:
    """A warning where ``retry_penalty_s`` is shorter than some mode's mean completed episode:
    a failure at the start would then cost less than finishing, and the all-episodes figure
    could reward failing."""
    done = table[table["success"].astype(bool)]
    means = done.groupby("mode")["duration_s"].mean()
    if means.empty or retry_penalty_s >= means.max():
        return None
    return (f"warning: retry_penalty_s ({retry_penalty_s:g} s) is shorter than a completed episode "
            f"({means.idxmax()}: {means.max():.1f} s on average); an early failure costs less than "
            "finishing, so the all-episodes figure can reward failing: declare a larger retry_penalty_s")


@dataclass(frozen=True)
class ModeComparison:
    """One mode against the baseline on the same episodes (see the module docstring)."""

    mode: str
    baseline: str
    n: int
    success_baseline: float
    success_mode: float
    only_baseline_succeeded: int
    only_mode_succeeded: int
    mcnemar_p: float
    n_paired: int
    t_baseline_s: float
    t_mode_s: float
    improvement: float
    p_value: float
    retry_penalty_s: float
    all_t_baseline_s: float
    all_t_mode_s: float
    all_improvement: float
    all_p_value: float
    e_baseline_j: float = float("nan")
    e_mode_j: float = float("nan")
    energy_saving: float = float("nan")
    energy_p_value: float = float("nan")

    def as_metrics(self) -> dict[str, float]:
        """``compare/<mode>.<figure>`` metrics."""
        return {f"compare/{self.mode}.{k}": float(v) for k, v in asdict(self).items() if k not in ("mode", "baseline")}

    def as_row(self) -> dict[str, object]:
        return asdict(self)


def compare_modes(table: pd.DataFrame, baseline: str, mode: str, retry_penalty_s: float) -> ModeComparison:
    """Compare ``mode`` with ``baseline`` over every episode both were run on (one row per
    episode and mode in ``table``: ``episode``, ``mode``, ``duration_s``, ``success``)."""
    if retry_penalty_s <= 0:
        raise ValueError(f"retry_penalty_s must be > 0, got {retry_penalty_s}")
    rows = table[table["mode"].isin([baseline, mode])]
    values = ["duration_s", "success"] + (["energy_j"] if "energy_j" in table else [])
    wide = rows.pivot(index="episode", columns="mode", values=values).dropna()
    ok_b = wide["success"][baseline].astype(bool).to_numpy()
    ok_m = wide["success"][mode].astype(bool).to_numpy()
    t_b = wide["duration_s"][baseline].to_numpy(float)
    t_m = wide["duration_s"][mode].to_numpy(float)
    both = ok_b & ok_m
    improvement, p = paired_improvement(t_b[both], t_m[both])
    all_b = all_episodes_cost(t_b, ok_b, retry_penalty_s)
    all_m = all_episodes_cost(t_m, ok_m, retry_penalty_s)
    all_improvement, all_p = paired_improvement(all_b, all_m)
    energy = {}
    if "energy_j" in table and both.any():
        e_b, e_m = (wide["energy_j"][m].to_numpy(float)[both] for m in (baseline, mode))
        saving, energy_p = paired_improvement(e_b, e_m) if np.all(e_b > 0) else (float("nan"), float("nan"))
        energy = {"e_baseline_j": float(e_b.mean()), "e_mode_j": float(e_m.mean()), "energy_saving": saving,
                  "energy_p_value": energy_p}
    return ModeComparison(
        mode=mode,
        baseline=baseline,
        n=len(wide),
        success_baseline=float(ok_b.mean()) if len(wide) else float("nan"),
        success_mode=float(ok_m.mean()) if len(wide) else float("nan"),
        only_baseline_succeeded=int(np.sum(ok_b & ~ok_m)),
        only_mode_succeeded=int(np.sum(ok_m & ~ok_b)),
        mcnemar_p=mcnemar_exact(int(np.sum(ok_b & ~ok_m)), int(np.sum(ok_m & ~ok_b))),
        n_paired=int(both.sum()),
        t_baseline_s=float(t_b[both].mean()) if both.any() else float("nan"),
        t_mode_s=float(t_m[both].mean()) if both.any() else float("nan"),
        improvement=improvement,
        p_value=p,
        retry_penalty_s=float(retry_penalty_s),
        all_t_baseline_s=float(all_b.mean()) if len(wide) else float("nan"),
        all_t_mode_s=float(all_m.mean()) if len(wide) else float("nan"),
        all_improvement=all_improvement,
        all_p_value=all_p,
        **energy,
    )


@dataclass(frozen=True)
class OracleShare:
    """How much of the best achievable gain a mode achieves: sum(t_b - t_m) / sum(t_b - t_o)
    over the ``n`` episodes where the baseline, the mode and the oracle all succeeded, with a
    bootstrap 95 % interval over those episodes."""

    n: int
    share: float
    low: float
    high: float
    t_baseline_s: float
    t_mode_s: float
    t_oracle_s: float


def oracle_share(t_baseline: np.ndarray, t_mode: np.ndarray, t_oracle: np.ndarray, rng: np.random.Generator,
                 samples: int = 2000) -> OracleShare:
    """The share of the oracle's gain and its percentile bootstrap interval."""
    t_b, t_m, t_o = (np.asarray(a, dtype=float) for a in (t_baseline, t_mode, t_oracle))
    if len(t_b) == 0:
        nan = float("nan")
        return OracleShare(0, nan, nan, nan, nan, nan, nan)

    def share(index: np.ndarray) -> float:
        possible = float(np.sum(t_b[index] - t_o[index]))
        return float(np.sum(t_b[index] - t_m[index]) / possible) if possible > 0 else float("nan")

    draws = np.array([share(rng.integers(0, len(t_b), len(t_b))) for _ in range(samples)])
    draws = draws[np.isfinite(draws)]
    low, high = (np.percentile(draws, [2.5, 97.5]) if len(draws) else (float("nan"), float("nan")))
    return OracleShare(len(t_b), share(np.arange(len(t_b))), float(low), float(high),
                       float(t_b.mean()), float(t_m.mean()), float(t_o.mean()))
