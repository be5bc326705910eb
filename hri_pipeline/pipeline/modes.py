"""Execution modes: how the free parameters of a plan are chosen at each step, whether subgoals
are asserted before steps predicted to fail, and how failure models count.

One decision per step, made from the state the robot observes when the step is due:

1. Without assertion (or for a step it does not guard), the mode refines the step's window
   (``refinement.window``), relaxing the failure checks when no choice passes them.
2. With assertion, before a step of the guarded skill: if refinement finds no choice that
   passes the checks (or, with nothing left to choose, the check rejects the step), a subgoal
   is inserted before it; if the leg to the subgoal has no passing choice either, up to
   ``leg_subgoals`` more subgoals are inserted before the leg. Then the (first) step is refined.
   With the assertion's ``starts``, a decision that asserts a subgoal (and each later decision
   at an asserted leg) is made again with the guarded step's own free parameters pinned at each
   point of a grid: the subgoal's placement depends on how the step is to arrive, which one
   search over both together often misses. Of the pinned decisions that relax the checks no
   more often than the joint one did, judged under the checks relaxed that often, the one with
   the least predicted window cost (priced risk included) that is no riskier at this step than
   the joint choice is kept (the joint choice where none is).

A point that passes no check even after every relaxation is not executed: the step fails with
cause ``no_valid_choice`` (``execution``).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field, replace
from typing import Any, Callable, Mapping

import numpy as np

from hri_pipeline.pipeline.assertion import ExecutionPlan, SubgoalSpec
from hri_pipeline.pipeline.refinement import (
    RISK_ROUNDING_S, AllChecks, ChainObjective, Predictor, Refinement, Validity, assessed_step, no_riskier_than_greedy,
    passes, refine_step, relaxed_times, window,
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
    models_from_subgoal: Mapping[str, str] = field(default_factory=dict)
    """Skill -> the predictors (by key) of a step of it that starts at an asserted subgoal."""
    starts: Mapping[str, int] = field(default_factory=dict)
    """Guarded-step parameter -> grid points of the decisions made pinned (see the module)."""

    def model_from_subgoal(self, plan: ExecutionPlan, step: int) -> str | None:
        """The predictors of ``step`` once it starts at a subgoal asserted before it (None: its
        skill's)."""
        return self.models_from_subgoal.get(plan.plan.steps[step].skill)

    def start_points(self, plan: ExecutionPlan, step: int, pinned: Mapping[str, float]) -> list[dict[str, float]]:
        """The grid of pinned values for a decision at ``step`` where ``step`` is an asserted leg
        of the guarded step: over the free parameters that the guarded step sets and that are
        not pinned yet (none, or not such a leg: an empty list)."""
        served = next((k for k in range(step, len(plan.inserted)) if not plan.inserted[k]), None)
        if not self.starts or not plan.inserted[step] or served is None or plan.plan.steps[served].skill != self.before:
            return []
        bound = {f.name: (f.low, f.high) for f in plan.plan.free_parameters}
        own = plan.plan.steps[served].free
        axes = {own[p]: grid_axis(own[p], *bound[own[p]], n) for p, n in self.starts.items() if p in own and own[p] not in pinned}
        return [dict(zip(axes, map(float, point))) for point in itertools.product(*axes.values())] if axes else []


def grid_axis(name: str, low: float, high: float, n: int) -> np.ndarray:
    """``n`` points over [low, high] of the free parameter ``name``; a heading's (``*phi``)
    full turn without its repeated end."""
    if name.endswith("phi") and np.isclose(high - low, 2 * np.pi, atol=1e-3):
        return np.linspace(low, high, n, endpoint=False)
    return np.linspace(low, high, n)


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

        def refine(current: ExecutionPlan, relax: bool, fixed: Mapping[str, float]) -> Refinement:
            start = observe(current.plan.steps[step].skill)
            steps = window(self.window_kind, step, current.inserted)
            checks = self.step_checks(current)
            choice = refine_step(current.plan, predictors, step, steps, optimizer, rng, fixed, start, checks, relax)
            if self.risk_over_greedy_s is None or not choice.valid or checks[step] is None:
                return choice
            greedy_steps = window("greedy", step, current.inserted)
            if steps == greedy_steps:
                return choice
            return no_riskier_than_greedy(current.plan, predictors, step, greedy_steps, optimizer, rng, fixed, start,
                                          checks, relax, choice, self.risk_over_greedy_s)

        def passing(current: ExecutionPlan, choice: Refinement) -> bool:
            if choice.result is not None:
                return choice.result.valid
            start = observe(current.plan.steps[step].skill)
            return passes(current.plan, predictors, step, choice.values, start, self.step_checks(current))

        a = self.assertion

        def decide(fixed: Mapping[str, float]) -> tuple[ExecutionPlan, Refinement]:
            current = plan
            if a is None or current.plan.steps[step].skill != a.before or current.from_subgoal[step]:
                return current, refine(current, True, fixed)
            first = refine(current, False, fixed)
            if passing(current, first):
                return current, first
            current = current.with_subgoal(step, a.subgoal, a.subgoal_parameters, a.model_from_subgoal(current, step))
            for _ in range(a.leg_subgoals if a.leg_subgoal is not None else 0):
                leg = refine(current, False, fixed)
                if passing(current, leg):
                    return current, leg
                current = current.with_subgoal(step, a.leg_subgoal, a.leg_parameters, a.model_from_subgoal(current, step))
            return current, refine(current, True, fixed)

        joint = decide(pinned)
        points = a.start_points(joint[0], step, pinned) if a is not None else []
        if not points:
            return joint
        return self._best_start(joint, [decide({**pinned, **point}) for point in points], step, predictors,
                                observe(joint[0].plan.steps[step].skill))

    def _best_start(self, joint: tuple[ExecutionPlan, Refinement], pinned: list[tuple[ExecutionPlan, Refinement]],
                    step: int, predictors: Mapping[str, Predictor], start: Mapping[str, float]
                    ) -> tuple[ExecutionPlan, Refinement]:
        """Of the joint decision and the pinned ones that relax the checks no more often than it
        did, the one with the least predicted window cost under the checks relaxed that often
        and no riskier at ``step`` than the joint choice (the joint decision where none is)."""
        level = joint[1].relaxations

        def cost_and_risk(decision: tuple[ExecutionPlan, Refinement]) -> tuple[float, float]:
            current, choice = decision
            if not choice.valid or choice.relaxations > level:
                return np.inf, np.inf
            checks = relaxed_times(self.step_checks(current), level)
            objective = ChainObjective(current.plan, predictors, window(self.window_kind, step, current.inserted),
                                       {step: dict(start)}, checks)
            risk_s = assessed_step(current.plan, predictors, step, choice.values, start, checks)[1]
            return float(objective(choice.values[None, :])[0]), risk_s

        best, (best_cost, joint_risk) = joint, cost_and_risk(joint)
        for decision in pinned:
            cost, risk_s = cost_and_risk(decision)
            if cost < best_cost and (not np.isfinite(joint_risk) or risk_s <= joint_risk + RISK_ROUNDING_S):
                best, best_cost = decision, cost
        _, choice = best
        wall_s = joint[1].wall_time_s + sum(c.wall_time_s for _, c in pinned)
        return best[0], replace(choice, wall_time_s=wall_s)
