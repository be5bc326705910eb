"""Exceptions of the planning layer; every one says what was wrong and where."""

from __future__ import annotations


class PlanningError(Exception):
    """Base class of all planning-layer errors."""


class PDDLParseError(PlanningError):
    """A PDDL file could not be read or parsed; ``path`` and (when known) ``line``/``column``."""

    def __init__(self, path: str, reason: str, line: int | None = None, column: int | None = None):
        self.path, self.reason, self.line, self.column = str(path), reason, line, column
        where = self.path if line is None else f"{self.path}:{line}" + (f":{column}" if column else "")
        super().__init__(f"{where}: {reason}")


class UnsupportedRequirementError(PlanningError):
    """The problem needs PDDL features the planner or the causal-link derivation cannot handle."""


class UnsolvableProblemError(PlanningError):
    """The planner proved (or reported) that no plan exists; ``status`` is the planner's verdict."""

    def __init__(self, message: str, status: str = "UNSOLVABLE"):
        self.status = status
        super().__init__(message)


class InvalidPlanError(PlanningError):
    """A plan does not execute from the initial state to the goal."""


class UnknownSkillError(PlanningError):
    """A plan action maps to no skill of the skill library."""


class BindingSpecError(PlanningError):
    """A binding spec (YAML) is malformed or refers to names that do not exist."""


class MissingBindingError(PlanningError):
    """A causal-link predicate, action or skill parameter has no binding rule."""


class EmptyRangeError(PlanningError):
    """Composing the ranges of one parameter left nothing; ``parameter`` names it (``pos2.v``)."""

    def __init__(self, parameter: str, low: float, high: float, sources: tuple[str, ...] = ()):
        self.parameter, self.low, self.high, self.sources = parameter, low, high, sources
        why = f" (from {', '.join(sources)})" if sources else ""
        super().__init__(f"range of {parameter} is empty after composition: [{low:g}, {high:g}]{why}")


class MissingBeliefFieldError(PlanningError):
    """A binding rule reads a belief-state field that the belief does not have."""

    def __init__(self, field: str, context: str, available: tuple[str, ...] = ()):
        self.field, self.context = field, context
        hint = f"; belief has {', '.join(sorted(available))}" if available else ""
        super().__init__(f"belief field {field!r} needed by {context} is missing or not finite{hint}")
