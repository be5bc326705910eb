"""Execution modes: how the free parameters of a plan are chosen at each step, whether subgoals
are asserted before steps predicted to fail, and how failure models count.

One decision per step, made from the state the robot observes when the step is due:

1. Without assertion (or for a step it does not guard), the mode refines the step's window
   (``refinement.window``), relaxing the failure checks when no choice passes them.
2. With assertion, before a step of the guarded skill: if refinement finds no choice that
   passes the checks (or, with nothing left to choose, the check rejects the step), a subgoal
   is inserted before it; if the leg to the subgoal has no passing choice either, up to
   ``leg_subgoals`` more subgoals are inserted before the leg. Then the (first) step is refined.

A point that passes no check even after every relaxation is not executed: the step fails with
cause ``no_valid_choice`` (``execution``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

from hri_pipeline.pipeline.assertion import ExecutionPlan, SubgoalSpec
from hri_pipeline.pipeline.refinement import (
    AllChecks, Predictor, Refinement, Validity, no_riskier_than_greedy, passes, refine_step, window,
)
from hri_pipeline.planning import InstantiatedPlan

Observe = Callable[[str], Mapping[str, float]]
"""Skill name -> the start-state parameters of that skill as the world is now."""


@dataclass(frozen=True)
class Assertion:
    """Subgoals before steps of skill ``before`` that are predicted to fail (see the module)."""

    before: str
    subgoal: SubgoalSpec
    subgoal_parameters: tuple[str, ...]
    """The parameters of the subgoal's skill, in its order."""
    leg_subgoal: SubgoalSpec | None = None
    leg_parameters: tuple[str, ...] = ()
    leg_subgoals: int = 1
    checks_from_subgoal: Mapping[str, Validity] = field(default_factory=dict)
    """Skill -> a further check of a step that starts at an asserted subgoal."""


@dataclass(frozen=True)
class Mode:
    """A named way of executing plans: ``parameters`` is ``fixed`` (the task's free parameters
    at ``value``, clipped into their ranges; asserted subgoals are refined as in ``refined``),
    ``greedy``, ``refined`` or ``chain``; ``checks`` are the failure checks by skill (priced or
    not, as the mode says). With ``risk_over_greedy_s`` a checked step is never run with a
    choice whose expected failure cost exceeds the greedy choice's by more than that
    (``refinement.no_riskier_than_greedy``; None: no such bound)."""

    name: str
    parameters: str
    checks: Mapping[str, Validity] = field(default_factory=dict)
    assertion: Assertion | None = None
    value: float = 0.0
    risk_over_greedy_s: float | None = None

    @property
    def window_kind(self) -> str:
        return "refined" if self.parameters == "fixed" else self.parameters

    def fixed_values(self, plan: InstantiatedPlan) -> dict[str, float]:
        """The values a ``fixed`` mode gives the task's free parameters (none otherwise)."""
        if self.parameters != "fixed":
            return {}
        return {f.name: float(np.clip(self.value, f.low, f.high)) for f in plan.free_parameters}

    def step_checks(self, plan: ExecutionPlan) -> tuple[Validity | None, ...]:
        """The failure check of each step: its skill's, joined with the assertion's check for a
        step that starts at a subgoal."""
        out = []
        for step, from_subgoal in zip(plan.plan.steps, plan.from_subgoal):
            check = self.checks.get(step.skill)
            extra = self.assertion.checks_from_subgoal.get(step.skill) if self.assertion and from_subgoal else None
            if extra is not None:
                check = AllChecks((check, extra)) if check is not None else extra
            out.append(check)
        return tuple(out)

    def choose(
        self,
        plan: ExecutionPlan,
        step: int,
        predictors: Mapping[str, Predictor],
        optimizer: Any,
        rng: np.random.Generator,
        pinned: Mapping[str, float],
        observe: Observe,
    ) -> tuple[ExecutionPlan, Refinement]:
        """The plan (with any subgoals asserted before ``step``) and the choice for ``step``."""

        def refine(current: ExecutionPlan, relax: bool) -> Refinement:
            start = observe(current.plan.steps[step].skill)
            steps = window(self.window_kind, step, current.inserted)
            checks = self.step_checks(current)
            choice = refine_step(current.plan, predictors, step, steps, optimizer, rng, pinned, start, checks, relax)
            if self.risk_over_greedy_s is None or not choice.valid or checks[step] is None:
                return choice
            greedy_steps = window("greedy", step, current.inserted)
            if steps == greedy_steps:
                return choice
            return no_riskier_than_greedy(current.plan, predictors, step, greedy_steps, optimizer, rng, pinned, start,
                                          checks, relax, choice, self.risk_over_greedy_s)

        def passing(current: ExecutionPlan, choice: Refinement) -> bool:
            if choice.result is not None:
                return choice.result.valid
            start = observe(current.plan.steps[step].skill)
            return passes(current.plan, predictors, step, choice.values, start, self.step_checks(current))

        a = self.assertion
        if a is None or plan.plan.steps[step].skill != a.before or plan.from_subgoal[step]:
            return plan, refine(plan, relax=True)
        first = refine(plan, relax=False)
        if passing(plan, first):
            return plan, first
        plan = plan.with_subgoal(step, a.subgoal, a.subgoal_parameters)
        for _ in range(a.leg_subgoals if a.leg_subgoal is not None else 0):
            leg = refine(plan, relax=False)
            if passing(plan, leg):
                return plan, leg
            plan = plan.with_subgoal(step, a.leg_subgoal, a.leg_parameters)
        return plan, refine(plan, relax=True)
