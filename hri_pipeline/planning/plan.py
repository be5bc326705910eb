"""Plain-data values of a solved planning problem: atoms, literals, grounded steps, the result.

Step indices follow VHPOP: ``0`` is the initial state, ``1..n`` the plan steps, ``n + 1`` the goal.
These values do not depend on unified-planning; everything downstream (causal links,
instantiation) works on them alone.
"""

from __future__ import annotations

from dataclasses import dataclass

INITIAL_STEP = 0


def _check_names(what: str, names: tuple[str, ...]) -> None:
    if not isinstance(names, tuple) or not all(isinstance(n, str) and n for n in names):
        raise ValueError(f"{what} must be a tuple of non-empty strings, got {names!r}")


@dataclass(frozen=True, order=True)
class Atom:
    """A ground predicate, e.g. ``(robot pos1)``."""

    predicate: str
    args: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        _check_names("predicate", (self.predicate,))
        _check_names(f"arguments of {self.predicate}", self.args)

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate, *self.args)) + ")"


@dataclass(frozen=True, order=True)
class Literal:
    """An atom or its negation, as it appears in a precondition or goal."""

    atom: Atom
    positive: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.atom, Atom) or not isinstance(self.positive, bool):
            raise ValueError(f"Literal needs an Atom and a bool, got {self.atom!r}, {self.positive!r}")

    def holds_in(self, state: frozenset[Atom] | set[Atom]) -> bool:
        return (self.atom in state) == self.positive

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"(not {self.atom})"


@dataclass(frozen=True)
class Signature:
    """Name and parameter names (without ``?``) of a predicate or action schema."""

    name: str
    parameters: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        _check_names("name", (self.name,))
        _check_names(f"parameters of {self.name}", self.parameters)


@dataclass(frozen=True)
class PlanStep:
    """One grounded action of a sequential plan, with its STRIPS view (pre, add, delete)."""

    index: int
    action: str
    parameters: tuple[str, ...]
    args: tuple[str, ...]
    preconditions: tuple[Literal, ...] = ()
    add: frozenset[Atom] = frozenset()
    delete: frozenset[Atom] = frozenset()

    def __post_init__(self) -> None:
        if not isinstance(self.index, int) or self.index < 1:
            raise ValueError(f"plan step index must be an int >= 1, got {self.index!r}")
        _check_names("action", (self.action,))
        _check_names(f"parameters of {self.action}", self.parameters)
        _check_names(f"arguments of {self.action}", self.args)
        if len(self.parameters) != len(self.args):
            raise ValueError(f"{self.action}: {len(self.parameters)} parameters but {len(self.args)} arguments")
        if not all(isinstance(p, Literal) for p in self.preconditions):
            raise ValueError(f"{self.action}: preconditions must be Literals")
        for name, atoms in (("add", self.add), ("delete", self.delete)):
            if not isinstance(atoms, frozenset) or not all(isinstance(a, Atom) for a in atoms):
                raise ValueError(f"{self.action}: {name} must be a frozenset of Atoms")

    def argument(self, parameter: str) -> str:
        """The object bound to a schema parameter (``"from"`` or ``"?from"``)."""
        try:
            return self.args[self.parameters.index(parameter.lstrip("?"))]
        except ValueError:
            raise KeyError(f"action {self.action} has no parameter ?{parameter.lstrip('?')}") from None

    def makes_true(self, literal: Literal) -> bool:
        """Whether applying this step leaves ``literal`` true (adds win over deletes, as in PDDL)."""
        if literal.positive:
            return literal.atom in self.add
        return literal.atom in self.delete and literal.atom not in self.add

    def makes_false(self, literal: Literal) -> bool:
        return self.makes_true(Literal(literal.atom, not literal.positive))

    def apply(self, state: frozenset[Atom]) -> frozenset[Atom]:
        return (state - self.delete) | self.add

    def __str__(self) -> str:
        return "(" + " ".join((self.action, *self.args)) + ")"


@dataclass(frozen=True)
class PlanResult:
    """A validated sequential plan and the ground facts needed to reason about it."""

    status: str
    planner: str
    wall_time_s: float
    steps: tuple[PlanStep, ...]
    initial_state: frozenset[Atom]
    goal: tuple[Literal, ...]
    predicates: tuple[Signature, ...] = ()
    domain_path: str = ""
    problem_path: str = ""
    validated: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.steps, tuple) or not all(isinstance(s, PlanStep) for s in self.steps):
            raise ValueError("steps must be a tuple of PlanStep")
        indices = [s.index for s in self.steps]
        if indices != list(range(1, len(self.steps) + 1)):
            raise ValueError(f"plan step indices must be 1..n in order, got {indices}")
        if not isinstance(self.initial_state, frozenset):
            raise ValueError("initial_state must be a frozenset of Atoms")
        if not isinstance(self.goal, tuple) or not all(isinstance(g, Literal) for g in self.goal):
            raise ValueError("goal must be a tuple of Literals")
        if not (self.wall_time_s >= 0):
            raise ValueError(f"wall_time_s must be >= 0, got {self.wall_time_s}")

    @property
    def goal_step(self) -> int:
        """Index of the pseudo-step that consumes the goal (``n + 1``)."""
        return len(self.steps) + 1

    @property
    def actions(self) -> tuple[str, ...]:
        return tuple(s.action for s in self.steps)

    def predicate(self, name: str) -> Signature:
        for sig in self.predicates:
            if sig.name == name:
                return sig
        raise KeyError(f"domain has no predicate {name!r}")
