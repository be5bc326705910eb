"""Compare duration learners on one data set: held-out MAE, fit time, prediction throughput.

    python benchmarks/bench_learners.py                       # synthetic goToPose-like data
    python benchmarks/bench_learners.py --rows 750
    python benchmarks/bench_learners.py --data episodes.parquet --target duration_s

The synthetic default resembles a goToPose duration function: piecewise linear in the angles
(features dist, angle_to, angle_at, v, v_g), with noise. Train on n rows, test on n/3 (the
paper's Table I protocol).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
from threadpoolctl import threadpool_limits

from hri_pipeline.models.checks import check_predictions
from hri_pipeline.models.learners import (
    decision_tree_regressor,
    hist_gradient_boosting,
    lgbm_linear_tree,
)
from hri_pipeline.models.model_tree import M5ModelTree

GOTO_FEATURES = ("dist", "angle_to", "angle_at", "v", "v_g")


NOISE_S = 0.25


def synthetic_goto_pose(n: int, rng: np.random.Generator, noise_s: float = NOISE_S) -> pd.DataFrame:
    """goToPose-like durations (mean ~6 s): driving, turning towards the goal, and a 3-segment
    piecewise-linear cost of the final approach angle that grows when the goal is close."""
    dist = rng.uniform(0.2, 6.0, n)
    angle_to = rng.uniform(-np.pi, np.pi, n)
    angle_at = rng.uniform(-np.pi, np.pi, n)
    v = rng.uniform(0.0, 1.0, n)
    v_g = rng.uniform(0.0, 1.0, n)
    a = np.abs(angle_at)
    approach = 0.35 * a + 0.9 * np.maximum(a - 1.6, 0.0) + 0.4 * np.maximum(a - 0.6, 0.0) * (dist < 1.5)
    duration = (
        0.4 + dist / 0.8 + 0.5 * np.abs(angle_to) + approach + 0.7 * (1.0 - v) - 0.4 * v_g * (dist > 1.0)
    )
    duration = duration + rng.normal(0.0, noise_s, n)
    return pd.DataFrame(dict(zip(GOTO_FEATURES, (dist, angle_to, angle_at, v, v_g))) | {"duration_s": duration})


@dataclass(frozen=True)
class Result:
    name: str
    mae: float
    rel_mae: float
    fit_s: float
    rows_per_s: float


def _timed(fn: Callable[[], object]) -> tuple[object, float]:
    start = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - start


def evaluate(name: str, learner, X_tr, y_tr, X_te, y_te, X_big) -> Result:
    """Fit, score on the test split, and time prediction on ``X_big``."""
    _, fit_s = _timed(lambda: learner.fit(X_tr, y_tr))
    y_pred = check_predictions(learner.predict(X_te), name)
    _, pred_s = _timed(lambda: learner.predict(X_big))
    mae = float(np.mean(np.abs(y_pred - y_te)))
    return Result(name, mae, mae / float(np.mean(np.abs(y_te))), fit_s, X_big.shape[0] / pred_s)


def learners() -> dict[str, object]:
    """The compared learners, built exactly as the config would build them."""
    return {
        "M5 model tree (pruned, smoothed)": M5ModelTree(),
        "M5 model tree (pruned, unsmoothed)": M5ModelTree(smoothing=False),
        "M5 model tree (unpruned, smoothed)": M5ModelTree(pruning=False),
        "M5 model tree (unpruned, unsmoothed)": M5ModelTree(pruning=False, smoothing=False),
        "M5 (M5 subtree features)": M5ModelTree(model_features="subtree"),
        "M5 (residual SDR)": M5ModelTree(split_criterion="residual_sdr"),
        "M5 (best_linear split)": M5ModelTree(split_criterion="best_linear"),
        "LightGBM linear_tree": lgbm_linear_tree(),
        "HistGradientBoosting": hist_gradient_boosting(),
        "DecisionTreeRegressor": decision_tree_regressor(),
    }


def load(args: argparse.Namespace, rng: np.random.Generator) -> tuple[pd.DataFrame, str]:
    if args.data is None:
        return synthetic_goto_pose(args.rows + args.rows // 3, rng), "duration_s"
    frame = pd.read_parquet(args.data)
    frame = frame.select_dtypes("number").dropna()
    return frame.iloc[: args.rows + args.rows // 3] if args.rows else frame, args.target


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rows", type=int, default=750, help="training rows n (test: n/3)")
    parser.add_argument("--data", default=None, help="Parquet file (default: synthetic goToPose data)")
    parser.add_argument("--target", default="duration_s", help="target column of --data")
    parser.add_argument("--predict-rows", type=int, default=1_000_000, help="rows for the throughput test")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=1, help="BLAS/OpenMP threads for every learner")
    args = parser.parse_args()
    with threadpool_limits(args.threads):
        run(args)


def run(args: argparse.Namespace) -> None:
    """Print the comparison table and the model-tree timings."""
    rng = np.random.default_rng(args.seed)

    frame, target = load(args, rng)
    features = [c for c in frame.columns if c != target]
    X, y = frame[features].to_numpy(np.float64), frame[target].to_numpy(np.float64)
    order = rng.permutation(len(y))
    n_train = len(y) * 3 // 4
    tr, te = order[:n_train], order[n_train:]
    X_big = X[rng.integers(0, len(y), args.predict_rows)]
    X_tr = pd.DataFrame(X[tr], columns=features)
    X_te = pd.DataFrame(X[te], columns=features)
    print(f"data: {'synthetic goToPose' if args.data is None else args.data}  train={len(tr)} test={len(te)} "
          f"features={features}  mean target={y[te].mean():.3f}")
    if args.data is None:
        print(f"noise floor (E|N(0, {NOISE_S})|): MAE {NOISE_S * np.sqrt(2 / np.pi):.3f}")

    results = [
        evaluate(name, learner, X_tr, y[tr], X_te, y[te], pd.DataFrame(X_big, columns=features))
        for name, learner in learners().items()
    ]
    print(f"\n{'learner':38s} {'MAE':>8s} {'rel MAE':>8s} {'fit s':>8s} {'predict rows/s':>15s}")
    for r in results:
        print(f"{r.name:38s} {r.mae:8.3f} {r.rel_mae:8.1%} {r.fit_s:8.3f} {r.rows_per_s:15,.0f}")

    print("\nM5 model tree (defaults), fit time by training size (Table I sizes):")
    for n in (290, 750, 2200):
        sample = synthetic_goto_pose(n, np.random.default_rng(args.seed + n))
        tree = M5ModelTree()
        _, fit_s = _timed(lambda: tree.fit(sample[list(GOTO_FEATURES)], sample["duration_s"]))
        big = sample[list(GOTO_FEATURES)].iloc[rng.integers(0, n, args.predict_rows)]
        _, pred_s = _timed(lambda: tree.predict(big))
        print(f"  n={n:5d}: fit {fit_s:6.3f} s, {tree.n_leaves_:3d} leaves, depth {tree.depth_:2d}, "
              f"predict {args.predict_rows / pred_s:12,.0f} rows/s")


if __name__ == "__main__":
    main()
