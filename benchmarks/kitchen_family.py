"""The kitchen chain of ``scenarios/kitchen_two_cups.yaml`` as a benchmark problem family.

What it keeps of the pipeline (so that its objective costs what the real one costs):

* the plan: (navigate -> pick_up -> navigate -> put_down) x 2, the B21 bringing two cups from
  table a to table b; free are the four stand poses (x, y, phi each: 12 parameters) in the
  ranges of ``near`` (``pddl/kitchen/bindings.yaml``), the start and the layout bound from a
  belief drawn as the scenario's ``belief_sampler`` draws it;
* the objective: the pipeline's own ``ChainObjective`` over all eight steps (the refined mode's
  window at step 0), with the pipeline's feature spaces (``PathFeatures`` through the robot's
  ``PathPlanner`` for the drives, ``TargetInBaseFrame`` for the arm), its M5 model tree
  (``conf/learner/model_tree.yaml``) as duration models and its ``SuccessPredictor`` over
  decision trees (``conf/classifier/decision_tree.yaml``) as each skill's failure check, as the
  scenario sets them (read from the composed config: at least 0.9 sure, also with the stand
  pose moved by the margins, 0.17 m, 0.17 m, 0.15 rad, and each step's risk priced at 30 s);
* the training sets' sizes and sampling ranges (``conf/action/{navigate,pick_up}.yaml``).

What it replaces: the executions. Durations and failures are synthetic functions of the same
features (a drive's time grows with path length and turning, a reach's with distance and
bearing; an arm fails out of reach or turned away, a drive where no path exists), with noise.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir
from hydra.utils import instantiate
from omegaconf import OmegaConf

from hri_pipeline.features import PathFeatures, TargetInBaseFrame
from hri_pipeline.features.path import PATH_FEATURES
from hri_pipeline.optimization import Bounds
from hri_pipeline.pipeline.action_models import DurationPredictor
from hri_pipeline.pipeline.failure_models import SuccessPredictor
from hri_pipeline.pipeline.refinement import ChainObjective
from hri_pipeline.planning import FreeParameter, InstantiatedPlan, InstantiatedStep, StepParameter

def _config():
    """The pipeline's own configuration of this scenario (robot, learner, classifier, checks)."""
    with initialize_config_dir(config_dir=str(Path(__file__).resolve().parents[1] / "conf"), version_base="1.3"):
        return compose("config", ["robot=b21", "scenario=kitchen_two_cups", "seed=0"])


_CFG = _config()
PLANNER = instantiate(_CFG.robot.navigation, _convert_="all")
LEARNER = OmegaConf.to_container(_CFG.learner, resolve=True)
CLASSIFIER = OmegaConf.to_container(_CFG.classifier, resolve=True)
_ARM_CHECK = _CFG.scenario.checks.pick_up
CHECK = {"min_probability": float(_ARM_CHECK.min_success_probability), "margins": dict(_ARM_CHECK.margins),
         "failure_cost_s": float(_ARM_CHECK.failure_cost_s)}
TABLES = ("table_a_x", "table_a_y", "table_b_x", "table_b_y")
STAND = {"x": (-0.8, 0.8), "y": (-1.1, -0.6), "phi": (0.5 * np.pi - 1.0, 0.5 * np.pi + 1.0)}  # `near`, table frame


def columns(rng: np.random.Generator, n: int, skill: str) -> dict[str, np.ndarray]:
    """``n`` training episodes' parameters, drawn as the action's sampler draws them."""
    u = lambda lo, hi: rng.uniform(lo, hi, n)  # noqa: E731
    stand = {k: u(*STAND[k]) for k in ("x", "y", "phi")}
    if skill != "navigate":
        return {**stand, "obj_x": u(-0.3, 0.3), "obj_y": u(-0.25, 0.1), "obj_z": np.full(n, 0.625)}
    tables = np.empty((n, 2, 2))
    todo = np.arange(n)
    while len(todo):  # layouts the planner refuses are redrawn
        tables[todo] = np.stack([rng.uniform(-3.25, 3.25, (len(todo), 2)), rng.uniform(-1.6, 2.5, (len(todo), 2))], axis=-1)
        todo = todo[~PLANNER.layouts_ok(tables[todo])]
    a, b = tables[:, 0], tables[:, 1]
    return {"x": b[:, 0] + u(-2.0, 2.0), "y": b[:, 1] + u(-2.5, -0.55), "phi": u(-np.pi, np.pi), "v": np.zeros(n),
            "x_g": a[:, 0] + stand["x"], "y_g": a[:, 1] + stand["y"], "phi_g": stand["phi"],
            **dict(zip(TABLES, (a[:, 0], a[:, 1], b[:, 0], b[:, 1])))}


def outcomes(features: np.ndarray, rng: np.random.Generator, skill: str) -> tuple[np.ndarray, np.ndarray]:
    """Synthetic durations (s) and successes of executions with these features."""
    n = len(features)
    if skill == "navigate":
        f = dict(zip(PATH_FEATURES, features.T))
        t = (2.0 + f["path_length"] / 0.55 + 1.1 * f["start_turn"] + 0.8 * f["corner_turn"]
             + 1.5 * np.maximum(0.0, f["max_corner_turn"] - 0.8))
        t += 0.9 * f["end_turn"] + 1.2 * (f["approach_m"] < 0.3)
        ok = f["path_found"] > 0.5
    else:
        distance, bearing, forward, lateral = features.T
        t = (5.0 if skill == "pick_up" else 4.0) + 2.5 * np.abs(bearing) + 6.0 * np.maximum(0.0, distance - 0.75)
        ok = (distance > 0.35) & (distance < 1.25) & (np.abs(bearing) < 1.2) & (forward > 0.2)
    ok ^= rng.random(n) < 0.03
    return np.maximum(1.0, t + rng.normal(0.0, 0.2, n)), ok


@dataclass(frozen=True)
class KitchenModels:
    """Per skill: a duration predictor and the scenario's failure check."""

    durations: dict[str, DurationPredictor]
    checks: dict[str, SuccessPredictor]

    @classmethod
    def train(cls, rng: np.random.Generator) -> KitchenModels:
        durations, checks = {}, {}
        for skill, n_train, features in (("navigate", 1500, PathFeatures(PLANNER)),
                                         ("pick_up", 750, TargetInBaseFrame()), ("put_down", 750, TargetInBaseFrame())):
            F = features.transform(columns(rng, n_train, skill))
            t, ok = outcomes(F, rng, skill)
            durations[skill] = DurationPredictor(instantiate(LEARNER).fit(F[ok], t[ok]), features)
            tree = instantiate(CLASSIFIER).fit(F, ok)
            checks[skill] = SuccessPredictor(tree, features, **CHECK)
        return cls(durations, checks)


def belief(rng: np.random.Generator) -> dict[str, float]:
    """One episode's layout, as ``kitchen_two_cups``' belief sampler draws it."""
    ta, tb = np.array([rng.uniform(-2.5, -1.5), rng.uniform(1.0, 2.0)]), np.array([rng.uniform(1.5, 2.5), rng.uniform(1.0, 2.0)])
    spot = lambda t, lo, hi: (t[0] + rng.uniform(lo, hi), t[1] + rng.uniform(-0.25, 0.1))  # noqa: E731
    out = {"robot.x": rng.uniform(-0.5, 0.5), "robot.y": rng.uniform(-2.5, -1.5), "robot.phi": rng.uniform(-np.pi, np.pi),
           "table_a.x": ta[0], "table_a.y": ta[1], "table_b.x": tb[0], "table_b.y": tb[1]}
    for name, table, lo, hi in (("cup1", ta, -0.3, -0.08), ("cup2", ta, 0.08, 0.3), ("spot_b1", tb, -0.3, -0.08), ("spot_b2", tb, 0.08, 0.3)):
        out[f"{name}.x"], out[f"{name}.y"] = spot(table, lo, hi)
    return out


def kitchen_plan(b: dict[str, float]) -> InstantiatedPlan:
    """(navigate, pick_up cup1, navigate, put_down at spot_b1, ..., cup2, spot_b2) with the four
    stand poses free (x, y, phi; stopped: v 0)."""
    layout = {k: b[k.replace("_x", ".x").replace("_y", ".y")] for k in TABLES}
    free, steps = [], []
    pose = {"x": b["robot.x"], "y": b["robot.y"], "phi": b["robot.phi"]}
    for i, (stand, table, skill, target) in enumerate((("base_a1", "table_a", "pick_up", "cup1"), ("base_b1", "table_b", "put_down", "spot_b1"),
                                                        ("base_a2", "table_a", "pick_up", "cup2"), ("base_b2", "table_b", "put_down", "spot_b2"))):
        offset = {"x": b[f"{table}.x"], "y": b[f"{table}.y"], "phi": 0.0}
        free += [FreeParameter(f"{stand}.{k}", offset[k] + lo, offset[k] + hi) for k, (lo, hi) in STAND.items()]
        at = {k: StepParameter(k, free=f"{stand}.{k}") for k in ("x", "y", "phi")}
        start = [StepParameter(k, free=v) if isinstance(v, str) else StepParameter(k, value=v) for k, v in pose.items()]
        goal = [StepParameter(f"{k}_g", free=f"{stand}.{k}") for k in ("x", "y", "phi")]
        steps.append(InstantiatedStep(2 * i, "navigate", "gotopose", (), tuple(start) + (StepParameter("v", value=0.0), *goal)
                                      + tuple(StepParameter(k, value=v) for k, v in layout.items())))
        obj = (StepParameter("obj_x", value=b[f"{target}.x"]), StepParameter("obj_y", value=b[f"{target}.y"]), StepParameter("obj_z", value=0.625))
        steps.append(InstantiatedStep(2 * i + 1, skill, skill.replace("_", ""), (), (*at.values(), *obj)))
        pose = {k: f"{stand}.{k}" for k in ("x", "y", "phi")}
    return InstantiatedPlan(tuple(steps), tuple(free))


def kitchen_objective(models: KitchenModels, plan: InstantiatedPlan) -> tuple[ChainObjective, Bounds]:
    """The refined mode's objective at step 0 (all steps summed and checked) and its box."""
    all_steps = tuple(range(len(plan.steps)))
    objective = ChainObjective(plan, models.durations, all_steps, checks=tuple(models.checks[s.skill] for s in plan.steps),
                               constrained_steps=all_steps)
    low, high = plan.bounds
    return objective, Bounds(low, high, plan.free_names)
