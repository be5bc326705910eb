"""Execute an instantiated plan in simulation, refining free parameters step by step.

At every step the robot observes where it really is (its start state), the optimiser picks
the free parameters of the steps in the mode's window (greedy: this step; refined: this and
the next; chain: all remaining), and the skill runs. Subgoals that were executed are pinned.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from hri_pipeline.pipeline.refinement import Predictor, Validity, refine_step
from hri_pipeline.planning import InstantiatedPlan
from hri_pipeline.skills.base import Skill


@dataclass(frozen=True)
class StepRecord:
    step: int
    skill: str
    predicted_s: float
    observed_s: float
    success: bool
    failure: str
    refine_wall_s: float
    parameters: Mapping[str, float]
    relaxations: int = 0
    """How often the failure models' checks were relaxed to find a valid choice."""


@dataclass(frozen=True)
class ChainOutcome:
    mode: str
    steps: tuple[StepRecord, ...]
    free_values: Mapping[str, float]
    trajectories: tuple[np.ndarray | None, ...]

    @property
    def success(self) -> bool:
        return len(self.steps) > 0 and all(s.success for s in self.steps)

    @property
    def duration_s(self) -> float:
        return float(sum(s.observed_s for s in self.steps))

    @property
    def predicted_s(self) -> float:
        return float(sum(s.predicted_s for s in self.steps))


def fixed_values(plan: InstantiatedPlan, values: Mapping[str, float]) -> np.ndarray:
    """A free-parameter vector from a name -> value mapping, clipped into the ranges."""
    low, high = plan.bounds
    missing = [n for n in plan.free_names if n not in values]
    if missing:
        raise KeyError(f"no value given for free parameters {missing}")
    return np.clip([values[n] for n in plan.free_names], low, high)


def execute_plan(
    world: Any,
    skills: Mapping[str, Skill],
    plan: InstantiatedPlan,
    predictors: Mapping[str, Predictor],
    mode: str,
    optimizer: Any,
    noise_rng: np.random.Generator,
    optimizer_rng: np.random.Generator,
    baseline: Mapping[str, float] | None = None,
    validity: Mapping[str, Validity] | None = None,
    record_trajectory: bool = False,
    setup: tuple[str, Mapping[str, float]] | None = None,
    belief: Mapping[str, float] | None = None,
) -> ChainOutcome:
    """Reset the world to the episode's start, then run each step; ``mode="baseline"`` uses
    the fixed ``baseline`` values for the free parameters instead of optimising. The start is
    the world laid out as ``belief`` (``world.apply_belief``) when given, else the
    ``reset_to`` of ``setup`` (skill, parameters) or, by default, of the first step."""
    low, high = plan.bounds
    start_values = fixed_values(plan, baseline) if mode == "baseline" else (low + high) / 2.0
    if belief is not None:
        world.apply_belief(belief)
    else:
        setup_skill, setup_params = setup or (plan.steps[0].skill, plan.parameters_for(start_values)[0])
        skills[setup_skill].reset_to(world, setup_params)
    pinned: dict[str, float] = {}
    records, trajectories = [], []
    values = start_values.copy()
    for k, step in enumerate(plan.steps):
        skill = skills[step.skill]
        observed_start = skill.start_state(world)
        relaxations = 0
        if mode == "baseline":
            wall = 0.0
            columns = {**plan.parameters_for(values)[k], **observed_start}
            predicted = float(predictors[step.skill]({n: np.array([v]) for n, v in columns.items()})[0])
        else:
            choice = refine_step(plan, predictors, k, mode, optimizer, optimizer_rng, pinned, observed_start, validity)
            values, wall, predicted = choice.values, choice.wall_time_s, float(choice.predicted_s[0])
            relaxations = choice.relaxations
        params = {**plan.parameters_for(values)[k], **observed_start}
        outcome = skill.execute(world, params, noise_rng, record_trajectory=record_trajectory)
        pinned.update({name: float(values[j]) for j, name in enumerate(plan.free_names) if name in step.free.values()})
        records.append(
            StepRecord(k, step.skill, predicted, outcome.duration_s, outcome.success, outcome.failure or "", wall, params,
                       relaxations)
        )
        trajectories.append(outcome.trajectory)
        if not outcome.success:
            break
    return ChainOutcome(mode, tuple(records), dict(zip(plan.free_names, map(float, values))), tuple(trajectories))
