"""The ``plan`` stage: PDDL problem + belief state -> plan, causal links, instantiated skills."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from hydra.utils import get_class

from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.errors import PipelineError
from hri_pipeline.planning import (
    BindingSpec,
    CausalStructure,
    InstantiatedPlan,
    PlanningError,
    PlanResult,
    UnsolvableProblemError,
    derive_causal_links,
    format_plan,
    instantiate,
    load_bindings,
    plan_problem,
)

PROJECT_ROOT = Path(__file__).resolve().parents[1]
"""Where the shipped ``pddl/`` (and ``conf/``) are found: the package (links to the top-level
directories in a clone; copies in an installed wheel)."""


class PlanStageError(PipelineError):
    """Planning failed: the message names the file or field."""

    exit_code = 3


class UnsolvableError(PlanStageError):
    exit_code = 5


def project_path(path: str) -> Path:
    """A path from a scenario file: as given if it exists, else relative to the shipped files."""
    candidate = Path(path)
    if candidate.is_absolute() or candidate.exists():
        return candidate
    return PROJECT_ROOT / candidate


@dataclass(frozen=True)
class PlannedTask:
    """A searched plan with its causal links, instantiated for one belief; the same search
    instantiates for other beliefs of the same problem without planning again."""

    result: PlanResult
    links: CausalStructure
    plan: InstantiatedPlan
    bindings: BindingSpec
    skills: Mapping[str, tuple[str, ...]]

    def instantiate_for(self, belief: Mapping[str, float]) -> InstantiatedPlan:
        try:
            return instantiate(self.result, self.bindings, belief, self.skills, links=self.links)
        except PlanningError as error:
            raise PlanStageError(str(error)) from error

    def describe(self) -> str:
        r = self.result
        header = (f"Plan by {r.planner} ({r.status}, {1000 * r.wall_time_s:.0f} ms, "
                  f"{'validated' if r.validated else 'NOT validated'}):")
        return f"{header}\n{format_plan(r, self.links)}\n\nInstantiated (Fig. 8):\n{self.plan.format()}"


def skill_parameters(ctx: RunContext) -> dict[str, tuple[str, ...]]:
    """Skill name -> its ordered continuous parameters (class attributes; nothing is built)."""
    return {
        name: tuple(get_class(spec.collection.skill["_target_"]).parameter_names)
        for name, spec in ctx.actions.items()
    }


def plan_task(ctx: RunContext, pddl: Any, belief: Mapping[str, float]) -> PlannedTask:
    """Plan the PDDL problem (``pddl``: its domain, problem and bindings files, see
    ``PddlFiles``) and instantiate it for ``belief``."""
    problem_path = project_path(pddl.problem)
    try:
        result = plan_problem(str(project_path(pddl.domain)), str(problem_path), planner=ctx.planner)
        links = derive_causal_links(result)
        bindings = load_bindings(str(project_path(pddl.bindings)))
        skills = skill_parameters(ctx)
        plan = instantiate(result, bindings, belief, skills, links=links)
    except UnsolvableProblemError as error:
        raise UnsolvableError(f"unsolvable planning problem {problem_path}: {error}") from error
    except PlanningError as error:
        raise PlanStageError(str(error)) from error
    return PlannedTask(result, links, plan, bindings, skills)


def run_plan_stage(ctx: RunContext, pddl: Any, belief: Mapping[str, float]) -> PlannedTask:
    """Print and log the plan with causal links (Fig. 7) and the instantiated sequence (Fig. 8)."""
    task = plan_task(ctx, pddl, belief)
    text = task.describe()
    print(text)
    ctx.tracker.log_text(text, "plan/plan.txt")
    ctx.tracker.log_metrics({"plan/n_steps": len(task.plan.steps), "plan/n_free_parameters": len(task.plan.free_parameters)})
    return task
