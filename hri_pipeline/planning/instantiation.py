"""From a symbolic plan to partially instantiated skills (paper Sec. III, Fig. 8).

Every object of the plan (``pos2``) has attributes (``x, y, phi, v``). Causal links from the
initial state bind attributes to belief values; constraint predicates on any link give ranges;
several ranges of one attribute compose by intersection. An attribute that ends with a single
value is bound; otherwise it is one *free parameter* (``pos2.phi``), shared by every step
that uses the object, which is what lets the optimiser refine the subgoal between two steps.
Skill parameters that no PDDL parameter feeds may be bound by the action's ``context`` in the
binding spec: belief expressions (the tables a drive must go around), the same in every step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from hri_pipeline.planning.bindings import BindingSpec, PredicateRule, parse_bindings
from hri_pipeline.planning.causal_links import CausalStructure, derive_causal_links
from hri_pipeline.planning.errors import (
    BindingSpecError,
    EmptyRangeError,
    MissingBindingError,
    UnknownSkillError,
)
from hri_pipeline.planning.plan import INITIAL_STEP, PlanResult


def normalise_name(name: str) -> str:
    """``approach_ball``, ``approachBall`` and ``approach-ball`` all become ``approachball``."""
    return name.lower().replace("_", "").replace("-", "")


def _fmt(x: float, digits: int) -> str:
    return f"{x:.{digits}g}"


@dataclass(frozen=True)
class FreeParameter:
    """A free action parameter ``<object>.<attribute>`` with its composed range."""

    name: str
    low: float
    high: float

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or "." not in self.name:
            raise ValueError(f"free parameter name must look like 'pos2.phi', got {self.name!r}")
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low < self.high):
            raise ValueError(f"free parameter {self.name} needs finite low < high, got [{self.low}, {self.high}]")


@dataclass(frozen=True)
class StepParameter:
    """One skill parameter: either a bound ``value`` or a reference to a free parameter."""

    name: str
    value: float | None = None
    free: str | None = None

    def __post_init__(self) -> None:
        if (self.value is None) == (self.free is None):
            raise ValueError(f"parameter {self.name} must have exactly one of value / free")
        if self.value is not None and not math.isfinite(self.value):
            raise ValueError(f"parameter {self.name} has non-finite value {self.value}")


@dataclass(frozen=True)
class InstantiatedStep:
    """A plan step as an executable skill call; ``parameters`` in the skill's order."""

    index: int
    skill: str
    action: str
    args: tuple[str, ...]
    parameters: tuple[StepParameter, ...]
    model: str | None = None
    """The name of the models that predict this step (None: its skill's), e.g. an approach
    that starts at an asserted subgoal, predicted by models learned at such starts."""

    def __post_init__(self) -> None:
        names = [p.name for p in self.parameters]
        if len(set(names)) != len(names):
            raise ValueError(f"step {self.index} ({self.skill}) has duplicate parameters {names}")

    @property
    def predicted_by(self) -> str:
        """The key of this step's predictors: ``model``, else its skill."""
        return self.model or self.skill

    @property
    def bound(self) -> dict[str, float]:
        return {p.name: p.value for p in self.parameters if p.value is not None}

    @property
    def free(self) -> dict[str, str]:
        """Skill parameter -> free parameter name."""
        return {p.name: p.free for p in self.parameters if p.free is not None}

    @property
    def symbolic(self) -> str:
        return "(" + " ".join((self.action, *self.args)) + ")"


@dataclass(frozen=True)
class InstantiatedPlan:
    """Skill calls with bound and free parameters; the optimiser searches ``free_parameters``."""

    steps: tuple[InstantiatedStep, ...]
    free_parameters: tuple[FreeParameter, ...]
    causal_links: CausalStructure | None = None

    def __post_init__(self) -> None:
        names = [f.name for f in self.free_parameters]
        if len(set(names)) != len(names):
            raise ValueError(f"free parameters listed twice: {names}")
        for step in self.steps:
            unknown = set(step.free.values()) - set(names)
            if unknown:
                raise ValueError(f"step {step.index} refers to unknown free parameters {sorted(unknown)}")

    @property
    def free_names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.free_parameters)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``(low, high)`` arrays in the order of ``free_parameters``."""
        return (
            np.array([f.low for f in self.free_parameters], dtype=float),
            np.array([f.high for f in self.free_parameters], dtype=float),
        )

    def parameters_for(self, values: Sequence[float]) -> list[dict[str, float]]:
        """Each step's full parameter dict, free parameters taken from ``values`` (one vector)."""
        x = np.asarray(values, dtype=float)
        if x.shape != (len(self.free_parameters),):
            raise ValueError(f"expected {len(self.free_parameters)} free-parameter values, got shape {x.shape}")
        return [{k: float(v[0]) for k, v in d.items()} for d in self.parameters_for_batch(x[None, :])]

    def parameters_for_batch(self, values: np.ndarray) -> list[dict[str, np.ndarray]]:
        """Vectorised: ``values`` of shape ``(n, d)``; per step a dict of length-``n`` arrays."""
        x = np.asarray(values, dtype=float)
        if x.ndim != 2 or x.shape[1] != len(self.free_parameters):
            raise ValueError(f"expected an (n, {len(self.free_parameters)}) array, got shape {x.shape}")
        column = {name: j for j, name in enumerate(self.free_names)}
        out = []
        for step in self.steps:
            out.append(
                {
                    p.name: (np.full(len(x), p.value) if p.free is None else x[:, column[p.free]].copy())
                    for p in step.parameters
                }
            )
        return out

    def format(self, digits: int = 3) -> str:
        """Fig. 8: ``approach_ball(x=0,y=1,...,phi_g=[-3.14,3.14],v_g=[0,0.3])`` one step a line."""
        ranges = {f.name: f for f in self.free_parameters}

        def show(p: StepParameter) -> str:
            if p.free is None:
                return f"{p.name}={_fmt(p.value, digits)}"
            f = ranges[p.free]
            return f"{p.name}=[{_fmt(f.low, digits)},{_fmt(f.high, digits)}]"

        return "\n".join(f"{s.skill}({','.join(show(p) for p in s.parameters)})" for s in self.steps)

    def __str__(self) -> str:
        return self.format()


def _skill_for(step_action: str, override: str | None, skills: Mapping[str, Sequence[str]]) -> str:
    wanted = normalise_name(override or step_action)
    matches = [s for s in skills if normalise_name(s) == wanted]
    if len(matches) != 1:
        why = "no skill" if not matches else f"several skills ({', '.join(matches)})"
        raise UnknownSkillError(
            f"plan action {step_action!r} maps to {why} named like {override or step_action!r}; "
            f"known skills: {', '.join(sorted(skills)) or 'none'}"
        )
    return matches[0]


def _collect_ranges(
    plan: PlanResult, links: CausalStructure, spec: BindingSpec, belief: Mapping[str, float]
) -> dict[tuple[str, str], list[tuple[float, float, str]]]:
    """``(object, attribute) -> [(low, high, why), ...]`` from every positive causal link."""
    ranges: dict[tuple[str, str], list[tuple[float, float, str]]] = {}
    done = set()
    for link in links.links:
        atom = link.atom
        if not link.literal.positive or (atom, link.provider == INITIAL_STEP) in done:
            continue
        done.add((atom, link.provider == INITIAL_STEP))
        if not spec.covers(atom.predicate):
            raise MissingBindingError(
                f"causal link {link} uses predicate {atom.predicate!r}, which the binding spec neither "
                "binds, constrains nor ignores"
            )
        bind, constrain = spec.rules(atom.predicate)
        rules: tuple[PredicateRule, ...] = constrain + (bind if link.provider == INITIAL_STEP else ())
        if not rules:
            continue
        try:
            params = plan.predicate(atom.predicate).parameters
        except KeyError:
            params = ()
        objects = dict(zip(params, atom.args))
        for rule in rules:
            if rule.argument not in objects:
                raise BindingSpecError(
                    f"rule {rule.describe()}: predicate {atom.predicate} has parameters "
                    f"{', '.join('?' + p for p in params) or 'none'}"
                )
            context = f"{rule.describe()} for {atom}"
            if rule.binds:
                lo = hi = rule.value.evaluate(objects, belief, context)
            else:
                lo = rule.value.low.evaluate(objects, belief, context)
                hi = rule.value.high.evaluate(objects, belief, context)
            ranges.setdefault((objects[rule.argument], rule.attribute), []).append((lo, hi, f"{atom} {rule.describe()}"))
    return ranges


def instantiate(
    plan: PlanResult,
    bindings: BindingSpec | Mapping,
    belief: Mapping[str, float],
    skills: Mapping[str, Sequence[str]],
    links: CausalStructure | None = None,
) -> InstantiatedPlan:
    """Map each plan step to its skill and its skill parameters to belief values or free ranges.

    ``bindings``: a ``BindingSpec`` or the plain mapping of its YAML; ``belief``: flat field ->
    value (``robot.x``); ``skills``: skill name -> ordered continuous parameter names.
    """
    spec = bindings if isinstance(bindings, BindingSpec) else parse_bindings(bindings)
    links = links if links is not None else derive_causal_links(plan)
    ranges = _collect_ranges(plan, links, spec, belief)
    free: dict[str, FreeParameter] = {}
    values: dict[str, float] = {}  # "obj.attr" -> bound value

    def resolve(obj: str, attr: str, where: str) -> str | float:
        """The bound value of ``obj.attr``, or the name of its free parameter."""
        key = f"{obj}.{attr}"
        if key in values:
            return values[key]
        if key in free:
            return key
        found = ranges.get((obj, attr))
        if found is None:
            default = spec.default(attr)
            if default is None:
                raise MissingBindingError(
                    f"{where}: {key} is neither bound nor constrained by any causal link, and the "
                    f"binding spec has no default range for attribute {attr!r}"
                )
            ctx = f"default range of {attr}"
            found = [(default.low.evaluate({}, belief, ctx), default.high.evaluate({}, belief, ctx), ctx)]
        lo, hi = max(r[0] for r in found), min(r[1] for r in found)
        if lo > hi:
            raise EmptyRangeError(key, lo, hi, tuple(r[2] for r in found))
        if lo == hi:
            values[key] = lo
            return lo
        free[key] = FreeParameter(key, lo, hi)
        return key

    steps = []
    for step in plan.steps:
        action = spec.action(step.action)
        if action is None:
            raise MissingBindingError(f"binding spec has no entry for action {step.action!r} (step {step.index})")
        skill = _skill_for(step.action, action.skill, skills)
        skill_params = tuple(skills[skill])
        extra = set(action.skill_parameters) - set(skill_params)
        if extra:
            raise BindingSpecError(f"actions.{step.action} feeds {sorted(extra)}, which skill {skill} does not have")
        params = []
        for name in skill_params:
            source = action.source_of(name)
            where = f"step {step.index} {step} -> {skill}.{name}"
            if source is None and (context := action.context_of(name)) is not None:
                params.append(StepParameter(name, value=context.evaluate({}, belief, f"{where} (context {context})")))
                continue
            if source is None:
                raise MissingBindingError(
                    f"{where}: neither a PDDL parameter of {step.action} nor its context feeds it in the binding spec"
                )
            try:
                obj = step.argument(source[0])
            except KeyError as exc:
                raise BindingSpecError(f"actions.{step.action}: {exc.args[0]}") from None
            got = resolve(obj, source[1], where)
            params.append(StepParameter(name, free=got) if isinstance(got, str) else StepParameter(name, value=got))
        steps.append(InstantiatedStep(step.index, skill, step.action, step.args, tuple(params)))
    return InstantiatedPlan(tuple(steps), tuple(free.values()), links)
