"""Benchmark the subgoal-refinement optimizers side by side on model-tree objectives.

Three problem families, each a sum of learned, piecewise-linear / piecewise-constant
duration models fitted on synthetic executions, read as the pipeline reads its models (one
leaf lookup per tree, no per-call input validation):

* ``soccer_2d``: the paper's Fig. 9 chain, approachBall then dribbleBall; free are the
  angle and speed at the ball. Gap measured to a fine grid optimum.
* ``chain_12d``: start -> asserted subgoal S (x, y, phi, v) -> ball (phi, v) -> three
  dribble waypoints (phi, v) -> goal; S is INVALID where a learned collision classifier
  predicts the approach from S fails (Section V). Gap measured to the best cost found by
  any optimizer, including large-budget reference runs.
* ``kitchen``: ``scenarios/kitchen_two_cups.yaml``'s chain at its first step, the refined
  mode's objective over all eight steps: (navigate, pick_up, navigate, put_down) x 2 with the
  four stand poses free (x, y, phi each: 12 parameters) in the ranges of ``near``, built from
  the pipeline's own parts: its ``ChainObjective``, the drives' ``PathFeatures`` through the
  B21's path planner around the two tables, M5 model trees as duration models and
  decision-tree ``SuccessPredictor`` checks of every step with the scenario's certainty (0.9),
  margins (0.17 m, 0.17 m, 0.15 rad) and price (30 s); the GA with the scenario's ``tol``
  (0.01). Only the executions are synthetic (see ``kitchen_family.py``). 10 instances (its
  objective costs what the real one costs); gap to the best of all, including a large GA.

Each family runs its optimizers with the settings of the scenario it stands for (its YAML's
``optimizer_settings``: ``soccer_approach_dribble`` for soccer_2d and chain_12d,
``kitchen_two_cups`` for kitchen), as the pipeline runs them.

Usage: ``python benchmarks/bench_optimizers.py [--optimizers genetic,cmaes] [--instances 30]
[--problems soccer_2d,chain_12d,kitchen]``
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import OmegaConf
from kitchen_family import KitchenModels, belief, kitchen_objective, kitchen_plan
from sklearn.tree import DecisionTreeClassifier, DecisionTreeRegressor

from hri_pipeline.optimization import (
    OPTIMIZERS,
    BaseOptimizer,
    Bounds,
    CMAESOptimizer,
    DifferentialEvolutionOptimizer,
    GeneticOptimizer,
    GridOptimizer,
)

FIELD = (-5.0, 5.0, -3.0, 3.0)  # x_min, x_max, y_min, y_max (m)
TWO_PI = 2.0 * np.pi


def wrap(a: np.ndarray) -> np.ndarray:
    """Angles to [-pi, pi)."""
    return (a + np.pi) % TWO_PI - np.pi


def pose_features(start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """The paper's goToPose features from poses ``(x, y, phi, v)``: dist, angle_to, angle_at, v, v_g."""
    d = goal[:, :2] - start[:, :2]
    bearing = np.arctan2(d[:, 1], d[:, 0])
    return np.column_stack(
        [np.hypot(d[:, 0], d[:, 1]), wrap(bearing - start[:, 2]), wrap(goal[:, 2] - bearing), start[:, 3], goal[:, 3]]
    )


def leaves(tree: Any, X: np.ndarray) -> np.ndarray:
    """The leaf of each row of ``X`` in a fitted scikit-learn tree, read as the pipeline's models
    read their trees (``Tree.apply`` on float32 rows, without scikit-learn's per-call input
    validation, which costs more than the lookup): the leaves ``predict`` finds."""
    return tree.tree_.apply(np.ascontiguousarray(X, dtype=np.float32))


@dataclass(frozen=True)
class LeafValues:
    """A fitted scikit-learn tree's ``predict`` as one leaf lookup and a gather of per-node
    values (a regressor's mean, a classifier's winning class): equal to ``predict``."""

    model: Any
    values: np.ndarray

    @classmethod
    def of(cls, model: DecisionTreeRegressor | DecisionTreeClassifier) -> LeafValues:
        value = model.tree_.value[:, 0, :]
        if isinstance(model, DecisionTreeClassifier):
            return cls(model, model.classes_.take(np.argmax(value, axis=1)))
        return cls(model, value[:, 0].copy())

    def predict(self, X: np.ndarray) -> np.ndarray:
        return self.values[leaves(self.model, X)]


class ModelTree:
    """A minimal M5-style model tree: tree partitions, a least-squares line per leaf."""

    def __init__(self, max_leaf_nodes: int, min_samples_leaf: int) -> None:
        self.tree = DecisionTreeRegressor(max_leaf_nodes=max_leaf_nodes, min_samples_leaf=min_samples_leaf, random_state=0)

    def fit(self, X: np.ndarray, y: np.ndarray) -> ModelTree:
        self.tree.fit(X, y)
        leaves = self.tree.apply(X)
        self.coef_ = np.zeros((self.tree.tree_.node_count, X.shape[1] + 1))
        for leaf in np.unique(leaves):
            rows = leaves == leaf
            A = np.column_stack([X[rows], np.ones(rows.sum())])
            self.coef_[leaf] = np.linalg.lstsq(A, y[rows], rcond=None)[0]
        return self

    def predict(self, X: np.ndarray) -> np.ndarray:
        c = self.coef_[leaves(self.tree, X)]
        return np.einsum("ij,ij->i", c[:, :-1], X) + c[:, -1]


def goto_truth(F: np.ndarray, rng: np.random.Generator, slow: float) -> np.ndarray:
    """Synthetic 'observed' durations: distance, turning before and at the goal, speeds."""
    dist, a_to, a_at, v, vg = F.T
    t = dist / (0.9 / slow) + 0.8 * slow * np.abs(a_to) + 0.25 * slow * np.abs(a_at)
    t += 1.4 * slow * np.maximum(0.0, np.abs(a_at) - 0.9) - 0.9 * v * np.cos(a_to) - 1.5 * vg * (dist > 0.6)
    return np.maximum(0.2, t + rng.normal(0.0, 0.1, F.shape[0]))


def sample_features(n: int, rng: np.random.Generator, v_max: float) -> np.ndarray:
    return np.column_stack(
        [rng.uniform(0.1, 8.0, n), rng.uniform(-np.pi, np.pi, n), rng.uniform(-np.pi, np.pi, n), rng.uniform(0, v_max, n), rng.uniform(0, v_max, n)]
    )


@dataclass
class ActionModels:
    """Learned duration models (goto: model tree; dribble: regression tree) and failure model."""

    goto: ModelTree
    dribble: LeafValues
    collision: LeafValues

    @classmethod
    def train(cls, rng: np.random.Generator) -> ActionModels:
        Fg = sample_features(4000, rng, 1.0)
        goto = ModelTree(max_leaf_nodes=32, min_samples_leaf=40).fit(Fg, goto_truth(Fg, rng, 1.0))
        Fd = sample_features(4000, rng, 0.3)
        dribble = DecisionTreeRegressor(max_leaf_nodes=100, min_samples_leaf=15, random_state=0).fit(Fd, goto_truth(Fd, rng, 2.2))
        # Collision of approachBall from a start position given in the ball's goal frame.
        P = rng.uniform(-2.5, 2.5, (3000, 2))
        fail = (P[:, 0] > -0.3) | (np.abs(P[:, 1]) > 1.2 * -P[:, 0])
        fail ^= rng.random(P.shape[0]) < 0.05
        collision = DecisionTreeClassifier(max_depth=6, min_samples_leaf=10, random_state=0).fit(P, fail)
        return cls(goto, LeafValues.of(dribble), LeafValues.of(collision))

    def check(self, rng: np.random.Generator, n: int = 5000) -> None:
        """Raise unless the leaf lookups predict exactly what scikit-learn's ``predict`` does."""
        F, P = sample_features(n, rng, 1.0), rng.uniform(-3.0, 3.0, (n, 2))
        goto = self.goto.coef_[self.goto.tree.apply(F)]
        for fast, slow in ((self.goto.predict(F), np.einsum("ij,ij->i", goto[:, :-1], F) + goto[:, -1]),
                           (self.dribble.predict(F), self.dribble.model.predict(F)),
                           (self.collision.predict(P), self.collision.model.predict(P))):
            if not np.array_equal(fast, slow):
                raise AssertionError("a leaf lookup predicts other values than scikit-learn")


@dataclass
class Problem:
    name: str
    objective: Callable[[np.ndarray], np.ndarray]
    bounds: Bounds


def soccer_2d(models: ActionModels, rng: np.random.Generator) -> Problem:
    """approachBall(robot -> ball, phi_b, v_b) + dribbleBall(ball, phi_b, v_b -> target)."""
    x0, x1, y0, y1 = FIELD
    robot = np.array([rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(-np.pi, np.pi), 0.0])
    ball, target = (np.array([rng.uniform(x0 + 1, x1 - 1), rng.uniform(y0 + 1, y1 - 1)]) for _ in range(2))

    def objective(X: np.ndarray) -> np.ndarray:
        n = X.shape[0]
        at_ball = np.column_stack([np.tile(ball, (n, 1)), X])
        end = np.tile([*target, 0.0, 0.0], (n, 1))
        return models.goto.predict(pose_features(np.tile(robot, (n, 1)), at_ball)) + models.dribble.predict(
            pose_features(at_ball, end)
        )

    return Problem("soccer_2d", objective, Bounds([-np.pi, 0.0], [np.pi, 0.3], names=("phi_b", "v_b")))


def chain_12d(models: ActionModels, rng: np.random.Generator) -> Problem:
    """start -> S -> ball -> W1 -> W2 -> W3 -> goal; INVALID when approach from S collides."""
    x0, x1, y0, y1 = FIELD
    pt = lambda: np.array([rng.uniform(x0 + 1, x1 - 1), rng.uniform(y0 + 1, y1 - 1)])  # noqa: E731
    start = np.array([*pt(), rng.uniform(-np.pi, np.pi), 0.0])
    ball, w1, w2, w3, goal = (pt() for _ in range(5))
    lo_s, hi_s = np.maximum(ball - 2.5, [x0, y0]), np.minimum(ball + 2.5, [x1, y1])
    names = ("x_s", "y_s", "phi_s", "v_s", "phi_b", "v_b", "phi_1", "v_1", "phi_2", "v_2", "phi_3", "v_3")
    low = [lo_s[0], lo_s[1], -np.pi, 0.0] + [-np.pi, 0.0] * 4
    high = [hi_s[0], hi_s[1], np.pi, 1.0] + [np.pi, 0.3] * 4
    goal_pose = np.array([*goal, 0.0, 0.0])

    def objective(X: np.ndarray) -> np.ndarray:
        n = X.shape[0]
        poses = [np.tile(start, (n, 1)), X[:, 0:4]]
        poses += [np.column_stack([np.tile(p, (n, 1)), X[:, 4 + 2 * i : 6 + 2 * i]]) for i, p in enumerate((ball, w1, w2, w3))]
        poses.append(np.tile(goal_pose, (n, 1)))
        legs = pose_features(np.concatenate(poses[:-1]), np.concatenate(poses[1:])).reshape(6, n, -1)
        goto = models.goto.predict(legs[:2].reshape(2 * n, -1)).reshape(2, n)  # each model once per call
        dribble = models.dribble.predict(legs[2:].reshape(4 * n, -1)).reshape(4, n)
        cost = goto[0] + goto[1]
        for leg in dribble:
            cost += leg
        d = X[:, :2] - ball
        c, s = np.cos(X[:, 4]), np.sin(X[:, 4])
        rel = np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])
        return np.where(models.collision.predict(rel), np.inf, cost)

    return Problem("chain_12d", objective, Bounds(low, high, names=names))


def reference_optimizers() -> list[BaseOptimizer]:
    """Large-budget runs (5-20x the defaults) that define the reference for >= 10-D problems."""
    return [
        GeneticOptimizer(population_size=300, max_generations=250, patience=60),
        DifferentialEvolutionOptimizer(popsize=20, maxiter=300),
        CMAESOptimizer(max_evaluations=15_000, n_restarts=4, patience=100),
    ]


GRID = GridOptimizer(points_per_dim=401, max_points=200_000)  # the soccer_2d reference (draws nothing from its rng)


SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def scenario_settings(scenario: str) -> dict[str, dict[str, Any]]:
    """The optimizer settings a scenario runs its refinement with (its ``optimizer_settings``),
    so that a family is timed as the pipeline runs it."""
    return OmegaConf.to_container(OmegaConf.load(SCENARIOS / f"{scenario}.yaml").get("optimizer_settings", {}))


@dataclass(frozen=True)
class Family:
    """A problem family: how to draw an instance, how many, the optimizers' settings for it (as a
    scenario's ``optimizer_settings``) and the runs that define its reference."""

    make: Callable[[np.random.Generator], Problem]
    instances: int = 30
    settings: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    reference: Callable[[], list[BaseOptimizer]] = reference_optimizers
    reference_kind: str = "best of all incl. large-budget GA/DE/CMA-ES"


def families(instances: int | None) -> dict[str, Family]:
    """The benchmark's families (``instances``: all of them that many, else each its default)."""
    models = ActionModels.train(np.random.default_rng(12345))
    models.check(np.random.default_rng(1))
    kitchen_models: list[KitchenModels] = []  # trained on first use (a few seconds)

    def kitchen(rng: np.random.Generator) -> Problem:
        if not kitchen_models:
            kitchen_models.append(KitchenModels.train(np.random.default_rng(12345)))
        objective, bounds = kitchen_objective(kitchen_models[0], kitchen_plan(belief(rng)))
        return Problem("kitchen", objective, bounds)

    out = {
        "soccer_2d": Family(lambda rng: soccer_2d(models, rng), settings=scenario_settings("soccer_approach_dribble"),
                            reference=lambda: [GRID], reference_kind="grid 401^2"),
        "chain_12d": Family(lambda rng: chain_12d(models, rng), settings=scenario_settings("soccer_approach_dribble")),
        "kitchen": Family(kitchen, instances=10, settings=scenario_settings("kitchen_two_cups"),
                          reference=lambda: [GeneticOptimizer(population_size=300, max_generations=250, patience=60, tol=0.001)],
                          reference_kind="best of all incl. a large-budget GA"),
    }
    return {k: replace(f, instances=instances or f.instances) for k, f in out.items()}


def summarize(name: str, times: list[float], gaps: list[float], evals: list[int], valid: list[bool]) -> str:
    t = np.array(times) * 1e3
    g = np.array(gaps)
    return (
        f"  {name:<24}{np.median(t):>9.1f}{np.percentile(t, 95):>9.1f}{np.median(evals):>9.0f}"
        f"{np.median(g):>10.3f}{np.percentile(g, 95):>10.3f}{g.max():>10.3f}{np.mean(g <= 1.0):>9.0%}{np.mean(valid):>7.0%}"
    )


def run(name: str, family: Family, optimizers: dict[str, BaseOptimizer], seed: int) -> None:
    rng = np.random.default_rng(seed)
    times: dict[str, list[float]] = {k: [] for k in optimizers}
    gaps: dict[str, list[float]] = {k: [] for k in optimizers}
    evals: dict[str, list[int]] = {k: [] for k in optimizers}
    valid: dict[str, list[bool]] = {k: [] for k in optimizers}
    ref_times: list[float] = []
    for i in range(family.instances):
        p = family.make(rng)
        found = {}
        for k, opt in optimizers.items():
            r = opt.minimize(p.objective, p.bounds, np.random.default_rng([seed, i]))
            found[k] = r.fun
            times[k].append(r.wall_time_s)
            evals[k].append(r.n_evaluations)
            valid[k].append(r.valid)
        t0 = time.perf_counter()
        ref = min(o.minimize(p.objective, p.bounds, np.random.default_rng([seed, i, 1])).fun for o in family.reference())
        ref_times.append(time.perf_counter() - t0)
        ref = min(ref, *found.values())
        for k in optimizers:
            gaps[k].append(100.0 * (found[k] - ref) / abs(ref) if np.isfinite(found[k]) else np.inf)
    print(f"\n{name}: {family.instances} instances, gap to {family.reference_kind} (reference took {np.median(ref_times):.2f} s/instance)")
    print(f"  {'optimizer':<24}{'med ms':>9}{'p95 ms':>9}{'evals':>9}{'gap med%':>10}{'gap p95%':>10}{'gap max%':>10}{'<=1%':>9}{'valid':>7}")
    for k in optimizers:
        print(summarize(k, times[k], gaps[k], evals[k], valid[k]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--optimizers", default="genetic,differential_evolution,cmaes,random_search",
                        help=f"comma-separated, from {','.join(OPTIMIZERS)}")
    parser.add_argument("--instances", type=int, default=None, help="per family (default: 30; kitchen 10)")
    parser.add_argument("--problems", default="soccer_2d,chain_12d,kitchen")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    names = [s.strip() for s in args.optimizers.split(",") if s.strip()]
    unknown = set(names) - set(OPTIMIZERS)
    if unknown:
        parser.error(f"unknown optimizers {sorted(unknown)}; choose from {sorted(OPTIMIZERS)}")
    all_families = families(args.instances)
    for pname in args.problems.split(","):
        family = all_families[pname]
        optimizers = {k: OPTIMIZERS[k](**family.settings.get(k, {})) for k in names}
        if pname != "soccer_2d":
            optimizers.pop("grid", None)  # 21^12 points: refused by design
        # Warm-up: lazy imports (scipy.optimize, cma) must not count as optimisation time.
        warm = family.make(np.random.default_rng(999))
        for opt in optimizers.values():
            opt.minimize(warm.objective, warm.bounds, np.random.default_rng(0))
        run(pname, family, optimizers, args.seed)

if __name__ == "__main__":
    main()
