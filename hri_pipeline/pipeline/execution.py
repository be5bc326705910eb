"""Execute an instantiated plan in simulation in one execution mode, step by step.

At every step the robot observes where it really is (its start state); the mode decides
(``modes.Mode.choose``) whether to assert subgoals before the step and which free parameters
to run it with; the skill runs. Subgoals that were executed are pinned. A step for which no
choice passes the failure checks, even relaxed, is not run: it fails with ``no_valid_choice``.

The first decision depends only on the episode's start, the mode, the pinned values and the
optimiser's draws, not on the noise of the execution: ``FirstDecision`` lets executions that
share those make it once.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Mapping

import numpy as np

from hri_pipeline.pipeline.assertion import ExecutionPlan
from hri_pipeline.pipeline.modes import Mode
from hri_pipeline.pipeline.refinement import Predictor, Refinement
from hri_pipeline.planning import InstantiatedPlan
from hri_pipeline.skills.base import Skill

FAILURE_NO_VALID_CHOICE = "no_valid_choice"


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
    inserted: bool = False
    """Whether the step is the leg to an asserted subgoal."""
    observed_j: float = 0.0
    """The energy the step's drives spent (``Outcome.energy_j``)."""


@dataclass(frozen=True)
class ChainOutcome:
    mode: str
    steps: tuple[StepRecord, ...]
    free_values: Mapping[str, float]
    trajectories: tuple[np.ndarray | None, ...]
    n_subgoals: int = 0
    """Subgoals asserted during the execution."""

    @property
    def success(self) -> bool:
        return len(self.steps) > 0 and all(s.success for s in self.steps)

    @property
    def duration_s(self) -> float:
        return float(sum(s.observed_s for s in self.steps))

    @property
    def energy_j(self) -> float:
        return float(sum(s.observed_j for s in self.steps))

    @property
    def predicted_s(self) -> float:
        return float(sum(s.predicted_s for s in self.steps))

    @property
    def failure(self) -> str:
        return next((s.failure for s in self.steps if not s.success), "")

    @property
    def first_relaxations(self) -> int:
        """How often the first decision relaxed the failure checks (the same on every noise
        stream: it depends only on the start, the mode, the pinned values and the draws)."""
        return self.steps[0].relaxations if self.steps else 0


@dataclass
class FirstDecision:
    """The first step's decision of the executions that share it: made by the first of them,
    replayed for the others together with the optimiser generator's state after it (so their
    later decisions draw what they would have drawn)."""

    made: tuple[ExecutionPlan, Refinement, dict] | None = None

    def choose(self, optimizer_rng: np.random.Generator, decide: Callable[[], tuple[ExecutionPlan, Refinement]]
               ) -> tuple[ExecutionPlan, Refinement]:
        if self.made is None:
            plan, choice = decide()
            self.made = (plan, choice, optimizer_rng.bit_generator.state)
        else:
            plan, choice, state = self.made
            optimizer_rng.bit_generator.state = state
        return plan, choice


def execute_plan(
    world: Any,
    skills: Mapping[str, Skill],
    plan: InstantiatedPlan,
    mode: Mode,
    predictors: Mapping[str, Predictor],
    optimizer: Any,
    noise_rng: np.random.Generator,
    optimizer_rng: np.random.Generator,
    pinned: Mapping[str, float] | None = None,
    record_trajectory: bool = False,
    setup: tuple[str, Mapping[str, float]] | None = None,
    belief: Mapping[str, float] | None = None,
    first_decision: FirstDecision | None = None,
) -> ChainOutcome:
    """Reset the world to the episode's start, then run each step in ``mode``; ``pinned``
    fixes free parameters beforehand (the oracle's grid), on top of the mode's own fixed
    values. The start is the world laid out as ``belief`` (``world.apply_belief``) when given,
    else the ``reset_to`` of ``setup`` (skill, parameters) or, by default, of the first step.
    ``first_decision``: shared with other executions of the same start, mode, pinned values
    and optimiser draws (the caller's promise), which differ only in their noise."""
    current = ExecutionPlan.of(plan)
    fixed = {**mode.fixed_values(plan), **dict(pinned or {})}
    if belief is not None:
        world.apply_belief(belief)
    else:
        low, high = plan.bounds
        values = np.array([fixed.get(n, (lo + hi) / 2.0) for n, lo, hi in zip(plan.free_names, low, high)])
        setup_skill, setup_params = setup or (plan.steps[0].skill, plan.parameters_for(values)[0])
        skills[setup_skill].reset_to(world, setup_params)
    records, trajectories = [], []
    values = np.zeros(0)
    k = 0
    while k < len(current.plan.steps):
        def decide() -> tuple[ExecutionPlan, Refinement]:
            return mode.choose(current, k, predictors, optimizer, optimizer_rng, fixed,
                               lambda skill: skills[skill].start_state(world))

        current, choice = first_decision.choose(optimizer_rng, decide) if k == 0 and first_decision else decide()
        step = current.plan.steps[k]
        skill = skills[step.skill]
        values = choice.values
        params = {**current.plan.parameters_for(values)[k], **skill.start_state(world)}
        predicted = float(choice.predicted_s[0])
        if not choice.valid:
            records.append(StepRecord(k, step.skill, predicted, 0.0, False, FAILURE_NO_VALID_CHOICE, choice.wall_time_s,
                                      params, choice.relaxations, current.inserted[k]))
            trajectories.append(None)
            break
        outcome = skill.execute(world, params, noise_rng, record_trajectory=record_trajectory)
        fixed.update({name: float(values[j]) for j, name in enumerate(current.plan.free_names) if name in step.free.values()})
        records.append(StepRecord(k, step.skill, predicted, outcome.duration_s, outcome.success, outcome.failure or "",
                                  choice.wall_time_s, params, choice.relaxations, current.inserted[k], outcome.energy_j))
        trajectories.append(outcome.trajectory)
        if not outcome.success:
            break
        k += 1
    return ChainOutcome(mode.name, tuple(records), dict(zip(current.plan.free_names, map(float, values))),
                        tuple(trajectories), current.n_subgoals)
