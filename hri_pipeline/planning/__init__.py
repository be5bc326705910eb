"""Declarative knowledge: PDDL planning, causal links and plan -> skill instantiation.

Entry points for the runner::

    result = plan_problem("pddl/soccer/domain.pddl", "pddl/soccer/approach_dribble.pddl")
    links = derive_causal_links(result)
    print(format_plan(result, links))                # VHPOP / Fig. 7 style
    plan = instantiate(result, load_bindings("pddl/soccer/bindings.yaml"), belief, skills)
    print(plan)                                      # Fig. 8 style
    per_step = plan.parameters_for_batch(X)          # X: (n, len(plan.free_parameters))

No simulator, tracking or config code is imported here.
"""

from hri_pipeline.planning.bindings import BindingSpec, load_bindings, parse_bindings
from hri_pipeline.planning.causal_links import (
    CausalLink,
    CausalStructure,
    derive_causal_links,
    format_causal_links,
    format_plan,
)
from hri_pipeline.planning.errors import (
    BindingSpecError,
    EmptyRangeError,
    InvalidPlanError,
    MissingBeliefFieldError,
    MissingBindingError,
    PDDLParseError,
    PlanningError,
    UnknownSkillError,
    UnsolvableProblemError,
    UnsupportedRequirementError,
)
from hri_pipeline.planning.instantiation import (
    FreeParameter,
    InstantiatedPlan,
    InstantiatedStep,
    StepParameter,
    instantiate,
    normalise_name,
)
from hri_pipeline.planning.plan import Atom, Literal, PlanResult, PlanStep, Signature
from hri_pipeline.planning.planners import PLANNERS, plan_problem

__all__ = [
    "Atom", "BindingSpec", "BindingSpecError", "CausalLink", "CausalStructure", "EmptyRangeError",
    "FreeParameter", "InstantiatedPlan", "InstantiatedStep", "InvalidPlanError", "Literal",
    "MissingBeliefFieldError", "MissingBindingError", "PDDLParseError", "PLANNERS", "PlanResult",
    "PlanStep", "PlanningError", "Signature", "StepParameter", "UnknownSkillError",
    "UnsolvableProblemError", "UnsupportedRequirementError", "derive_causal_links",
    "format_causal_links", "format_plan", "instantiate", "load_bindings", "normalise_name",
    "parse_bindings", "plan_problem",
]
