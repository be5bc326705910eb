"""Reading PDDL with unified-planning and turning its expressions into plain STRIPS data."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Iterable

import unified_planning as up
import unified_planning.shortcuts  # noqa: F401  (registers the engines)
from unified_planning.io import PDDLReader

from hri_pipeline.planning.errors import PDDLParseError, UnsupportedRequirementError
from hri_pipeline.planning.plan import Atom, Literal, PlanStep, Signature

up.shortcuts.get_environment().credits_stream = None

#: Requirements no engine here can plan with; declared ones fail before parsing.
UNSUPPORTED_REQUIREMENTS = frozenset(
    {
        ":non-deterministic", ":probabilistic-effects", ":durative-actions", ":duration-inequalities",
        ":continuous-effects", ":derived-predicates", ":timed-initial-literals", ":preferences",
        ":constraints", ":object-fluents", ":numeric-fluents", ":fluents", ":time",
    }
)

#: Problem features (unified-planning ``ProblemKind``) the causal-link derivation understands.
SUPPORTED_FEATURES = frozenset(
    {
        "ACTION_BASED", "FLAT_TYPING", "HIERARCHICAL_TYPING", "NEGATIVE_CONDITIONS", "EQUALITIES",
        "ACTIONS_COST", "INT_NUMBERS_IN_ACTIONS_COST", "REAL_NUMBERS_IN_ACTIONS_COST", "PLAN_LENGTH",
    }
)

_UP_PLACE = re.compile(r"line:\s*(\d+),\s*col\s*(\d+)")
_REQUIREMENTS = re.compile(r"\(\s*:requirements\b([^)]*)\)", re.IGNORECASE)


def declared_requirements(path: str | Path) -> frozenset[str]:
    """The ``:requirements`` a PDDL file declares (comments ignored, lower case)."""
    text = re.sub(r";[^\n]*", "", _read(path))
    return frozenset(r.lower() for m in _REQUIREMENTS.finditer(text) for r in m.group(1).split())


def _read(path: str | Path) -> str:
    try:
        return Path(path).read_text()
    except OSError as exc:
        raise PDDLParseError(str(path), f"cannot read file ({exc.strerror or exc})") from exc


def _parse_error(path: str | Path, exc: Exception) -> PDDLParseError:
    line, col = getattr(exc, "lineno", None), getattr(exc, "col", None)
    reason = getattr(exc, "msg", None) or str(exc) or type(exc).__name__
    if line is not None and getattr(exc, "line", None):
        reason = f"{reason}, near {exc.line.strip()[:60]!r}"
    elif line is None:  # UP's semantic errors carry the place in their text
        found = _UP_PLACE.search(reason)
        line, col = (int(found.group(1)), int(found.group(2))) if found else (None, None)
    return PDDLParseError(str(path), reason, line, col)


def read_problem(domain_path: str | Path, problem_path: str | Path) -> "up.model.Problem":
    """Parse a domain and problem file; bad input raises ``PDDLParseError`` naming the file."""
    for path in (domain_path, problem_path):
        unsupported = declared_requirements(path) & UNSUPPORTED_REQUIREMENTS
        if unsupported:
            raise UnsupportedRequirementError(
                f"{path}: requirements {', '.join(sorted(unsupported))} are not supported "
                "(classical STRIPS with typing, negative preconditions, equality and action costs only)"
            )
    reader = PDDLReader()
    try:
        return reader.parse_problem(str(domain_path), str(problem_path))
    except Exception as exc:  # UP raises pyparsing and its own exceptions alike
        try:  # which file is to blame? the domain, if it does not parse on its own
            PDDLReader().parse_problem(str(domain_path))
        except Exception as domain_exc:
            raise _parse_error(domain_path, domain_exc) from domain_exc
        raise _parse_error(problem_path, exc) from exc


def check_features(problem: "up.model.Problem", where: str) -> None:
    """Raise ``UnsupportedRequirementError`` if the problem uses features beyond STRIPS+."""
    extra = set(problem.kind.features) - SUPPORTED_FEATURES
    if extra:
        raise UnsupportedRequirementError(
            f"{where}: uses {', '.join(sorted(extra))}; only STRIPS with typing, negative "
            "preconditions, equality and action costs are supported"
        )


# --- expressions -> literals -------------------------------------------------------------


def _name(node, binding: dict[str, str]) -> str:
    if node.is_parameter_exp():
        return binding[node.parameter().name]
    if node.is_object_exp():
        return node.object().name
    raise UnsupportedRequirementError(f"unsupported term {node} (expected an object or parameter)")


def literals(node, binding: dict[str, str], where: str) -> list[Literal | None]:
    """A conjunction of (negated) atoms; equalities are decided here, a false one yields ``None``."""
    if node.is_and():
        return [lit for arg in node.args for lit in literals(arg, binding, where)]
    if node.is_bool_constant():
        return [] if node.bool_constant_value() else [None]
    positive = True
    if node.is_not():
        node, positive = node.arg(0), False
    if node.is_fluent_exp():
        atom = Atom(node.fluent().name, tuple(_name(a, binding) for a in node.args))
        return [Literal(atom, positive)]
    if node.is_equals():
        same = _name(node.arg(0), binding) == _name(node.arg(1), binding)
        return [] if same == positive else [None]
    raise UnsupportedRequirementError(f"{where}: condition {node} is not a conjunction of literals")


def ground_step(index: int, action, args: Iterable[str]) -> PlanStep:
    """The STRIPS view (pre, add, delete) of ``action`` applied to object names ``args``."""
    args = tuple(args)
    params = tuple(p.name for p in action.parameters)
    binding = dict(zip(params, args))
    where = f"action {action.name}"
    pre = [lit for cond in action.preconditions for lit in literals(cond, binding, where)]
    if None in pre:
        raise UnsupportedRequirementError(f"{where}{args}: precondition is statically false")
    add, delete = set(), set()
    for eff in action.effects:
        if eff.is_conditional() or eff.is_forall() or not eff.is_assignment():
            raise UnsupportedRequirementError(f"{where}: effect {eff} is not a plain add/delete")
        (lit,) = literals(eff.fluent, binding, where)
        (add if eff.value.bool_constant_value() else delete).add(lit.atom)
    return PlanStep(index, action.name, params, args, tuple(dict.fromkeys(pre)), frozenset(add), frozenset(delete))


def initial_atoms(problem) -> frozenset[Atom]:
    """The atoms true in the initial state (closed world)."""
    atoms = set()
    for fluent, value in problem.explicit_initial_values.items():
        if value.is_bool_constant() and value.bool_constant_value():
            (lit,) = literals(fluent, {}, "initial state")
            atoms.add(lit.atom)
    return frozenset(atoms)


def goal_literals(problem) -> tuple[Literal, ...]:
    goal = [lit for g in problem.goals for lit in literals(g, {}, "goal")]
    if None in goal:
        raise UnsupportedRequirementError("goal is statically false")
    return tuple(dict.fromkeys(goal))


def predicate_signatures(problem) -> tuple[Signature, ...]:
    return tuple(Signature(f.name, tuple(p.name for p in f.signature)) for f in problem.fluents)
