"""Subgoal assertion (paper Sec. V): before a step that is predicted to fail, insert a
subgoal from which it is predicted to succeed.

The inserted step runs the subgoal spec's skill (a goto_pose) from the failing step's start
to a new free subgoal; the failing step then starts at that subgoal. Subgoal refinement
chooses the subgoal, with the failing step's duration INVALID wherever its failure model still
predicts failure. When to assert is the execution mode's decision (``modes``): when
refinement finds no choice for the step that passes its failure checks. The same rule applies
to the inserted leg (the goto_pose must not push the ball it is about to approach): a leg
without a passing choice gets one more subgoal before it.

An ``ExecutionPlan`` is the plan with the roles of its steps (asserted legs, steps that start
at a subgoal), which decide the refinement windows and the checks of each step.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Mapping, Sequence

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


@dataclass(frozen=True)
class ExecutionPlan:
    """A plan being executed, with the roles of its steps: ``inserted`` marks asserted subgoal
    legs, ``from_subgoal`` steps that start at an asserted subgoal (they may have checks of
    their own: models learned at such starts)."""

    plan: InstantiatedPlan
    inserted: tuple[bool, ...]
    from_subgoal: tuple[bool, ...]

    @classmethod
    def of(cls, plan: InstantiatedPlan) -> "ExecutionPlan":
        n = len(plan.steps)
        return cls(plan, (False,) * n, (False,) * n)

    @property
    def n_subgoals(self) -> int:
        return sum(self.inserted)

    def with_subgoal(self, step: int, spec: SubgoalSpec, skill_parameters: Sequence[str],
                     model: str | None = None) -> "ExecutionPlan":
        """A subgoal inserted before ``step``: the new leg starts where ``step`` started, and
        ``step`` (now one later) starts at the subgoal, predicted by ``model`` (None: by its
        skill's models)."""
        plan = insert_subgoal(self.plan, step, spec, skill_parameters)
        if model is not None:
            steps = list(plan.steps)
            steps[step + 1] = replace(steps[step + 1], model=model)
            plan = replace(plan, steps=tuple(steps))
        inserted = self.inserted[:step] + (True, self.inserted[step]) + self.inserted[step + 1 :]
        from_subgoal = self.from_subgoal[:step] + (self.from_subgoal[step], True) + self.from_subgoal[step + 1 :]
        return ExecutionPlan(plan, inserted, from_subgoal)
