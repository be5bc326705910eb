"""Benchmark the kitchen drive's feature spaces side by side: the path features (which run the
visibility-graph planner around the tables) against the plain goto_pose features they replace.

Three row patterns, each timed for both feature spaces in the same run:

* ``optimiser``: one episode's layout and start, many candidate stand poses (a refinement's
  duration prediction for one drive);
* ``failure check``: the same rows stacked seven times with the start moved by the scenario's
  failure margins (x, y +-0.17 m, phi +-0.15 rad), as ``SuccessPredictor`` asks;
* ``training``: every row its own layout, start and goal (a dataset of random drives).

Usage: ``python benchmarks/bench_navigation.py [--rows 120] [--repeats 50]``; prints CPU
milliseconds per call and rows per CPU second (the median of ``--rounds`` rounds).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from hri_pipeline.features import PathFeatures, PoseFeatures
from hri_pipeline.navigation import PathPlanner

TABLES = ("table_a_x", "table_a_y", "table_b_x", "table_b_y")


def optimiser_rows(n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """A drive from a stand at table b to candidate stands at table a (the default layout)."""
    fixed = {"x": 2.0, "y": 0.7, "phi": 1.6, "v": 0.0, "table_a_x": -2.0, "table_a_y": 1.5, "table_b_x": 2.0, "table_b_y": 1.5}
    rows = {k: np.full(n, v) for k, v in fixed.items()}
    rows.update(x_g=rng.uniform(-2.8, -1.2, n), y_g=rng.uniform(0.4, 0.9, n), phi_g=rng.uniform(0.57, 2.57, n))
    return rows


def failure_rows(n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    rows = {k: np.tile(v, 7) for k, v in optimiser_rows(n, rng).items()}
    for i, (name, delta) in enumerate((("x", -0.17), ("x", 0.17), ("y", -0.17), ("y", 0.17), ("phi", -0.15), ("phi", 0.15)), 1):
        rows[name][i * n : (i + 1) * n] += delta
    return rows


def training_rows(n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    a = np.column_stack((rng.uniform(-3.25, 3.25, n), rng.uniform(-1.6, 2.5, n)))
    b = np.column_stack((rng.uniform(-3.25, 3.25, n), rng.uniform(-1.6, 2.5, n)))
    return {
        "x": b[:, 0] + rng.uniform(-2, 2, n), "y": b[:, 1] + rng.uniform(-2.5, -0.55, n), "phi": rng.uniform(-np.pi, np.pi, n),
        "v": np.zeros(n), "x_g": a[:, 0] + rng.uniform(-0.8, 0.8, n), "y_g": a[:, 1] + rng.uniform(-1.1, -0.6, n),
        "phi_g": rng.uniform(0.57, 2.57, n), "table_a_x": a[:, 0], "table_a_y": a[:, 1], "table_b_x": b[:, 0], "table_b_y": b[:, 1],
    }


def cpu_ms_per_call(space, rows: dict[str, np.ndarray], repeats: int, rounds: int) -> float:
    times = []
    for _ in range(rounds):
        started = time.process_time()
        for _ in range(repeats):
            space.transform(rows)
        times.append((time.process_time() - started) / repeats)
    return 1000.0 * float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=120, help="candidates per call (the genetic optimizer's population)")
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    spaces = {
        "path (navigate)": PathFeatures(PathPlanner(body_radius_m=0.09)),
        "pose (goto_pose)": PoseFeatures(goal=("x_g", "y_g", "phi_g", "v_g"), turn_features=True),
    }
    patterns = {"optimiser": optimiser_rows, "failure check": failure_rows, "training": training_rows}
    print(f"{'rows':>14} {'features':>18} {'ms/call':>9} {'rows/s':>10}")
    for label, make in patterns.items():
        rows = make(args.rows, rng)
        rows["v_g"] = np.zeros(len(rows["x"]))
        for name, space in spaces.items():
            ms = cpu_ms_per_call(space, rows, args.repeats, args.rounds)
            print(f"{label:>14} {name:>18} {ms:9.2f} {len(rows['x']) / ms * 1000:10.0f}")


if __name__ == "__main__":
    main()
