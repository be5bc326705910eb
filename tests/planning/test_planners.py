"""Soccer and kitchen problems are solved, validated and carry the expected actions."""

from __future__ import annotations

import pytest

from hri_pipeline.planning import PlanResult, format_plan, plan_problem
from hri_pipeline.planning.plan import Atom, Literal, PlanStep

from .conftest import PDDL


def test_soccer_plan_is_fig7(soccer_plan: PlanResult):
    assert [str(s) for s in soccer_plan.steps] == ["(approachball pos1 pos2)", "(dribbleball pos2 pos3)"]
    assert soccer_plan.validated and soccer_plan.status.startswith("SOLVED")
    assert soccer_plan.planner == "pyperplan" and soccer_plan.wall_time_s >= 0
    assert soccer_plan.initial_state == {Atom("robot", ("pos1",)), Atom("ball", ("pos2",)), Atom("target", ("pos3",))}
    assert soccer_plan.goal == (Literal(Atom("ball", ("pos3",))),)
    step = soccer_plan.steps[0]
    assert step.parameters == ("from", "to") and step.argument("?to") == "pos2"
    assert step.delete == {Atom("robot", ("pos1",))} and step.add == {Atom("atball", ("pos2",))}
    assert format_plan(soccer_plan).splitlines() == ["1: (approachball pos1 pos2)", "2: (dribbleball pos2 pos3)"]


def test_kitchen_plans(kitchen_plan: PlanResult):
    n_cups = 2 if kitchen_plan.problem_path.endswith("two_cups.pddl") else 1
    actions = kitchen_plan.actions
    assert actions.count("pickup") == actions.count("putdown") == n_cups
    assert actions[0] == "gotopose" and actions[-1] == "putdown"
    assert len(actions) == 4 * n_cups  # go, pick, go, put per cup with one gripper
    held = 0
    for step in kitchen_plan.steps:  # one hand: never two cups at once
        held += {"pickup": 1, "putdown": -1}.get(step.action, 0)
        assert 0 <= held <= 1


@pytest.mark.slow
def test_fast_downward_option():
    result = plan_problem(PDDL / "soccer/domain.pddl", PDDL / "soccer/approach_dribble.pddl", planner="fast-downward")
    assert result.planner == "fast-downward" and result.validated
    assert result.actions == ("approachball", "dribbleball")


def test_plan_values_are_checked():
    with pytest.raises(ValueError, match="indices"):
        PlanResult("SOLVED_SATISFICING", "x", 0.0, (PlanStep(2, "noop", (), ()),), frozenset(), ())
    with pytest.raises(ValueError, match="parameters"):
        PlanStep(1, "move", ("from", "to"), ("a",))
    with pytest.raises(ValueError):
        Atom("", ("a",))
    with pytest.raises(ValueError):
        Atom("on", ["a", "b"])  # type: ignore[arg-type]
    with pytest.raises(AttributeError):
        Atom("on", ("a",)).predicate = "off"  # type: ignore[misc]


def test_validator_rejects_a_wrong_plan():
    from unified_planning.plans import ActionInstance, SequentialPlan

    from hri_pipeline.planning.errors import InvalidPlanError
    from hri_pipeline.planning.pddl_io import read_problem
    from hri_pipeline.planning.planners import validate

    problem = read_problem(PDDL / "soccer/domain.pddl", PDDL / "soccer/approach_dribble.pddl")
    pos = {o.name: o for o in problem.all_objects}
    wrong = SequentialPlan([ActionInstance(problem.action("dribbleball"), (pos["pos2"], pos["pos3"]))])
    with pytest.raises(InvalidPlanError, match="invalid"):
        validate(problem, wrong)
