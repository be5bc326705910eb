"""Subgoal assertion (paper Sec. V): when a step's failure model predicts failure, insert a
subgoal before it, from which the step is predicted to succeed.

The inserted step runs ``subgoal_skill`` (``goto_pose``) from the failing step's start to a new
free subgoal; the failing step then starts at that subgoal. Subgoal refinement later chooses
the subgoal, with the failing step's duration INVALID wherever its failure model still
predicts failure (the ``validity`` of the refinement objective).

The inserted leg may have a failure model of its own (``goto_pose`` must not push the ball it
is about to approach). When no subgoal lets both the leg and the failing step pass (a start
right next to the ball, from which every leg towards a good subgoal touches it), the same
rule applies to the leg: a ``LegAssertion`` inserts one more subgoal before it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable, Mapping, Sequence

import numpy as np

from hri_pipeline.pipeline.refinement import Validity
from hri_pipeline.planning import FreeParameter, InstantiatedPlan, InstantiatedStep, StepParameter


@dataclass(frozen=True)
class SubgoalSpec:
    """How to build an asserted subgoal: the skill that reaches it, which of its parameters
    are the subgoal (goal side) and which start parameters of the failing step it replaces,
    the ranges of the subgoal's free parameters (keyed by the start-parameter names), and
    ``context``: further parameters of the inserted skill taken from the failing step (e.g.
    ``ball_x: x_g``, where the ball lies that the leg to the subgoal must not touch), and
    ``aligned``: subgoal parameters that are not free but equal to one of the failing step's
    (e.g. ``phi: phi_g``: the subgoal faces the way the failing step must arrive), and ``near``:
    subgoal parameters kept within a distance of one of the failing step's bound parameters
    (e.g. ``x: [x_g, 2.0]``: within 2 m of the ball, where the leg's failure model has data),
    besides their ``ranges``."""

    skill: str
    goal_parameters: tuple[str, ...]
    start_parameters: tuple[str, ...]
    ranges: Mapping[str, tuple[float, float]]
    context: Mapping[str, str] = field(default_factory=dict)
    aligned: Mapping[str, str] = field(default_factory=dict)
    near: Mapping[str, tuple[str, float]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if len(self.goal_parameters) != len(self.start_parameters):
            raise ValueError("subgoal goal_parameters and start_parameters must pair up one to one")
        unknown = sorted(set(self.aligned) - set(self.start_parameters))
        if unknown:
            raise KeyError(f"assertion.aligned names {unknown}, which are not subgoal start_parameters")
        unknown = sorted(set(self.near) - set(self.ranges))
        if unknown:
            raise KeyError(f"assertion.near names {unknown}, which are not free subgoal parameters with ranges")
        missing = [p for p in self.start_parameters if p not in self.ranges and p not in self.aligned]
        if missing:
            raise KeyError(f"assertion.ranges has no range for subgoal parameters {missing}")


@dataclass(frozen=True)
class LegAssertion:
    """Subgoals before an inserted leg that cannot pass: ``feasible(plan, step)`` says whether
    the free parameters of ``step`` (the leg) and the next can be chosen so that every failure
    check passes; while not, up to ``max_extra`` times, ``spec`` inserts a subgoal before the
    leg (its skill's parameters are ``parameters``)."""

    spec: SubgoalSpec
    parameters: tuple[str, ...]
    feasible: Callable[[InstantiatedPlan, int], bool]
    max_extra: int = 1


def predicted_to_fail(plan: InstantiatedPlan, step: int, failure: Validity, values: np.ndarray) -> bool:
    """The failure model's verdict on ``step`` with the free parameters at ``values``."""
    columns = {k: np.asarray(v)[None] if np.ndim(v) == 0 else v for k, v in plan.parameters_for_batch(values[None, :])[step].items()}
    return not bool(failure(columns)[0])


def insert_subgoal(plan: InstantiatedPlan, step: int, spec: SubgoalSpec, skill_parameters: Sequence[str]) -> InstantiatedPlan:
    """A new plan with ``spec.skill`` inserted before ``step`` (which then starts at the subgoal)."""
    failing = plan.steps[step]
    prefix = _unused_prefix(plan, f"subgoal{step}")
    of_failing = {p.name: p for p in failing.parameters}
    free_names = [p for p in spec.start_parameters if p not in spec.aligned]
    free = tuple(FreeParameter(f"{prefix}.{p}", *_subgoal_range(spec, p, of_failing)) for p in free_names)

    def subgoal(p: str, name: str) -> StepParameter:
        """Subgoal parameter ``p`` as the step parameter ``name``: free, or aligned."""
        if p in spec.aligned:
            return replace(of_failing[spec.aligned[p]], name=name)
        return StepParameter(name, free=f"{prefix}.{p}")

    start_of_failing = {p.name: p for p in failing.parameters if p.name in spec.start_parameters}
    goal_of_inserted = dict(zip(spec.goal_parameters, spec.start_parameters))
    inserted_params = []
    for name in skill_parameters:
        if name in goal_of_inserted:
            inserted_params.append(subgoal(goal_of_inserted[name], name))
        elif name in start_of_failing:
            inserted_params.append(start_of_failing[name])
        elif spec.context.get(name) in of_failing:
            inserted_params.append(replace(of_failing[spec.context[name]], name=name))
        else:
            raise KeyError(f"subgoal skill {spec.skill!r} parameter {name!r} is neither a start of {failing.skill!r} nor a subgoal")
    inserted = InstantiatedStep(step, spec.skill, spec.skill, (failing.args[0], prefix) if failing.args else (prefix,), tuple(inserted_params))
    moved = InstantiatedStep(
        step + 1, failing.skill, failing.action, ((prefix,) + failing.args[1:]) if failing.args else (prefix,),
        tuple(subgoal(p.name, p.name) if p.name in spec.start_parameters else p for p in failing.parameters),
    )
    later = tuple(InstantiatedStep(s.index + 1, s.skill, s.action, s.args, s.parameters) for s in plan.steps[step + 1 :])
    return InstantiatedPlan(plan.steps[:step] + (inserted, moved) + later, plan.free_parameters + free, plan.causal_links)


def _unused_prefix(plan: InstantiatedPlan, prefix: str) -> str:
    """``prefix``, or ``prefix_1``, ``prefix_2``, ... for further subgoals before the same step."""
    taken = {name.split(".", 1)[0] for name in plan.free_names}
    n, name = 0, prefix
    while name in taken:
        n += 1
        name = f"{prefix}_{n}"
    return name


def _subgoal_range(spec: SubgoalSpec, p: str, of_failing: Mapping[str, StepParameter]) -> tuple[float, float]:
    """``spec.ranges[p]``, narrowed to ``spec.near[p]`` around the failing step's parameter."""
    low, high = map(float, spec.ranges[p])
    if p not in spec.near:
        return low, high
    anchor, distance = spec.near[p]
    value = of_failing[anchor].value if anchor in of_failing else None
    if value is None:
        raise KeyError(f"assertion.near.{p} is relative to {anchor!r}, which is not a bound parameter of the failing step")
    low, high = max(low, value - float(distance)), min(high, value + float(distance))
    if low > high:
        raise ValueError(f"assertion: no subgoal {p} within {distance} of {anchor}={value} inside the range {spec.ranges[p]}")
    return low, high


def assert_subgoals(
    plan: InstantiatedPlan,
    failure: Mapping[str, Validity],
    spec: SubgoalSpec,
    skill_parameters: Sequence[str],
    values: np.ndarray | None = None,
    leg: LegAssertion | None = None,
) -> tuple[InstantiatedPlan, tuple[int, ...]]:
    """Insert a subgoal before every step whose failure model predicts failure; free
    parameters are judged at ``values`` (default: the middle of their ranges). With ``leg``,
    an inserted leg that cannot pass gets subgoals before it too. Steps of skills without a
    failure model pass through unchanged. Returns the plan and the asserted steps (indices in
    the original plan)."""
    low, high = plan.bounds
    x = (low + high) / 2.0 if values is None else np.asarray(values, dtype=float)
    failing = [k for k, s in enumerate(plan.steps) if s.skill in failure and predicted_to_fail(plan, k, failure[s.skill], x)]
    inserted = 0
    for k in failing:
        at = k + inserted
        plan = insert_subgoal(plan, at, spec, skill_parameters)
        inserted += 1
        for _ in range(leg.max_extra if leg is not None else 0):
            if leg.feasible(plan, at):
                break
            plan = insert_subgoal(plan, at, leg.spec, leg.parameters)
            inserted += 1
    return plan, tuple(failing)
