"""Solving parsed problems with unified-planning engines and validating what they return."""

from __future__ import annotations

import time
import warnings
from pathlib import Path

from unified_planning.engines import CompilationKind, PlanGenerationResultStatus as Status
from unified_planning.engines import ValidationResultStatus
from unified_planning.shortcuts import Compiler, OneshotPlanner, PlanValidator

from hri_pipeline.planning.errors import (
    InvalidPlanError,
    PlanningError,
    UnsolvableProblemError,
    UnsupportedRequirementError,
)
from hri_pipeline.planning.pddl_io import (
    check_features,
    goal_literals,
    ground_step,
    initial_atoms,
    predicate_signatures,
    read_problem,
)
from hri_pipeline.planning.plan import PlanResult

PLANNERS = ("pyperplan", "pyperplan-opt", "fast-downward", "fast-downward-opt")
_SOLVED = {Status.SOLVED_SATISFICING, Status.SOLVED_OPTIMALLY}
_UNSOLVABLE = {Status.UNSOLVABLE_PROVEN, Status.UNSOLVABLE_INCOMPLETELY}


def _compile_for(problem, planner_name: str, engine):
    """Compile negative preconditions away when the planner lacks them; ``(problem, map_back)``."""
    if engine.supports(problem.kind):
        return problem, None
    if problem.kind.has_negative_conditions():
        with Compiler(name="up_negative_conditions_remover") as compiler:
            res = compiler.compile(problem, CompilationKind.NEGATIVE_CONDITIONS_REMOVING)
        if engine.supports(res.problem.kind):
            return res.problem, res.map_back_action_instance
    missing = sorted(set(problem.kind.features) - set(engine.supported_kind().features))
    raise UnsupportedRequirementError(
        f"planner {planner_name!r} does not support {', '.join(missing)} in problem {problem.name!r}"
        + ("; try planner='fast-downward'" if "ACTIONS_COST" in missing else "")
    )


def solve(problem, planner: str = "pyperplan", timeout_s: float | None = None):
    """Run ``planner`` on a UP problem; ``(status name, UP plan, wall time in s)``."""
    if planner not in PLANNERS:
        raise PlanningError(f"unknown planner {planner!r}; choose one of {', '.join(PLANNERS)}")
    with OneshotPlanner(name=planner) as engine:
        target, map_back = _compile_for(problem, planner, engine)
        start = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # e.g. "pyperplan does not support timeout"
            result = engine.solve(target, timeout=timeout_s)
        wall = time.perf_counter() - start
    if result.status in _UNSOLVABLE:
        raise UnsolvableProblemError(f"{planner}: problem {problem.name!r} has no plan", result.status.name)
    if result.status not in _SOLVED or result.plan is None:
        raise UnsolvableProblemError(
            f"{planner}: no plan for {problem.name!r} (status {result.status.name})", result.status.name
        )
    plan = result.plan if map_back is None else result.plan.replace_action_instances(map_back)
    return result.status.name, plan, wall


def validate(problem, plan) -> None:
    """Raise ``InvalidPlanError`` unless ``plan`` is valid for ``problem`` (UP's sequential validator)."""
    with PlanValidator(name="sequential_plan_validator") as validator:
        res = validator.validate(problem, plan)
    if res.status != ValidationResultStatus.VALID:
        raise InvalidPlanError(f"plan for {problem.name!r} is invalid: {res.reason or res.status.name}")


def plan_problem(
    domain_path: str | Path,
    problem_path: str | Path,
    planner: str = "pyperplan",
    timeout_s: float | None = None,
) -> PlanResult:
    """Parse, solve and validate one PDDL problem; the plan as plain grounded data.

    Raises ``PDDLParseError``, ``UnsupportedRequirementError``, ``UnsolvableProblemError`` or
    ``InvalidPlanError`` (all ``PlanningError``).
    """
    problem = read_problem(domain_path, problem_path)
    check_features(problem, str(problem_path))
    status, plan, wall = solve(problem, planner, timeout_s)
    validate(problem, plan)
    steps = tuple(
        ground_step(i, ai.action, (p.object().name for p in ai.actual_parameters))
        for i, ai in enumerate(plan.actions, start=1)
    )
    return PlanResult(
        status=status,
        planner=planner,
        wall_time_s=wall,
        steps=steps,
        initial_state=initial_atoms(problem),
        goal=goal_literals(problem),
        predicates=predicate_signatures(problem),
        domain_path=str(domain_path),
        problem_path=str(problem_path),
        validated=True,
    )
