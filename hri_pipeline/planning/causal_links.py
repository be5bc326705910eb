"""Causal links of a sequential plan, and the partial order they imply (VHPOP, paper Fig. 7).

For every precondition of every step (and every goal literal) the provider is the latest
earlier step that made it true, or the initial state (step ``0``), with no step in between
making it false. Threats (steps that make a linked literal false) are ordered outside the link,
as the sequential plan already has them.
"""

from __future__ import annotations

from dataclasses import dataclass

from hri_pipeline.planning.errors import InvalidPlanError
from hri_pipeline.planning.plan import INITIAL_STEP, Atom, Literal, PlanResult


@dataclass(frozen=True, order=True)
class CausalLink:
    """``provider -> literal -> consumer``: ``provider`` establishes ``literal`` for ``consumer``."""

    provider: int
    literal: Literal
    consumer: int

    def __post_init__(self) -> None:
        if not isinstance(self.literal, Literal):
            raise ValueError(f"causal link needs a Literal, got {self.literal!r}")
        if not (isinstance(self.provider, int) and isinstance(self.consumer, int)):
            raise ValueError("causal link steps must be ints")
        if not 0 <= self.provider < self.consumer:
            raise ValueError(f"provider {self.provider} must precede consumer {self.consumer}")

    @property
    def atom(self) -> Atom:
        return self.literal.atom

    def __str__(self) -> str:
        return f"{self.provider} -> {self.literal} -> {self.consumer}"


@dataclass(frozen=True)
class CausalStructure:
    """The causal links of a plan of ``n_steps`` steps and the orderings ``(before, after)``.

    Step ``0`` is the initial state, ``n_steps + 1`` the goal; orderings contain every link's
    ``(provider, consumer)`` and every threat resolution, not the implicit ``0 < i < goal``.
    """

    n_steps: int
    links: tuple[CausalLink, ...]
    orderings: frozenset[tuple[int, int]]

    def __post_init__(self) -> None:
        if not isinstance(self.links, tuple) or not all(isinstance(l, CausalLink) for l in self.links):
            raise ValueError("links must be a tuple of CausalLink")
        goal = self.n_steps + 1
        for link in self.links:
            if link.consumer > goal:
                raise ValueError(f"link {link} points past the goal step {goal}")
        for a, b in self.orderings:
            if not (0 <= a < b <= goal):
                raise ValueError(f"ordering {a} < {b} is not consistent with steps 0..{goal}")

    @property
    def goal_step(self) -> int:
        return self.n_steps + 1

    def into(self, step: int) -> tuple[CausalLink, ...]:
        """The links whose consumer is ``step``."""
        return tuple(l for l in self.links if l.consumer == step)

    def out_of(self, step: int) -> tuple[CausalLink, ...]:
        """The links whose provider is ``step``."""
        return tuple(l for l in self.links if l.provider == step)

    def provider(self, consumer: int, literal: Literal) -> int:
        for link in self.links:
            if link.consumer == consumer and link.literal == literal:
                return link.provider
        raise KeyError(f"no causal link for {literal} into step {consumer}")

    def precedes(self, a: int, b: int) -> bool:
        """Whether the partial order forces step ``a`` before step ``b``."""
        if a == b:
            return False
        if a == INITIAL_STEP or b == self.goal_step:
            return True
        frontier, seen = [a], {a}
        while frontier:
            x = frontier.pop()
            for u, v in self.orderings:
                if u == x and v not in seen:
                    if v == b:
                        return True
                    seen.add(v)
                    frontier.append(v)
        return False


def derive_causal_links(plan: PlanResult, threats: bool = True) -> CausalStructure:
    """Causal links of ``plan`` (goal links included); ``InvalidPlanError`` if a condition fails."""
    steps = plan.steps
    goal = plan.goal_step
    state = plan.initial_state
    last_change: dict[Atom, int] = {}  # atom -> last step that added or deleted it
    links: list[CausalLink] = []
    consumers = [(s.index, s.preconditions) for s in steps] + [(goal, plan.goal)]
    for index, conditions in consumers:
        for lit in conditions:
            if not lit.holds_in(state):
                where = "the goal" if index == goal else f"step {index} {steps[index - 1]}"
                raise InvalidPlanError(f"{where}: precondition {lit} does not hold")
            links.append(CausalLink(last_change.get(lit.atom, INITIAL_STEP), lit, index))
        if index < goal:
            step = steps[index - 1]
            for atom in step.add | step.delete:
                last_change[atom] = index
            state = step.apply(state)
    orderings = {(l.provider, l.consumer) for l in links}
    if threats:
        for link in links:
            for step in steps:
                t = step.index
                if t in (link.provider, link.consumer) or not step.makes_false(link.literal):
                    continue
                orderings.add((t, link.provider) if t < link.provider else (link.consumer, t))
    return CausalStructure(len(steps), tuple(links), frozenset(orderings))


def format_causal_links(structure: CausalStructure, goal_label: str = "goal") -> str:
    """One ``provider -> literal -> consumer`` line per link (the goal step printed as ``goal``)."""

    def label(i: int) -> str:
        return goal_label if i == structure.goal_step else str(i)

    return "\n".join(f"{label(l.provider)} -> {l.literal} -> {label(l.consumer)}" for l in structure.links)


def format_plan(plan: PlanResult, structure: CausalStructure | None = None) -> str:
    """The plan as VHPOP prints it: numbered steps, then causal links and orderings."""
    lines = [f"{s.index}: {s}" for s in plan.steps]
    if structure is not None:
        lines += ["", "Causal links:", format_causal_links(structure)]
        order = sorted(o for o in structure.orderings if 0 < o[0] and o[1] <= structure.n_steps)
        if order:
            lines += ["", "Orderings:", " ".join(f"{a}<{b}" for a, b in order)]
    return "\n".join(lines)
