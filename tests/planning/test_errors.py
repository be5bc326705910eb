"""Bad input gives clear, specific errors."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from hri_pipeline.planning import (
    BindingSpecError,
    EmptyRangeError,
    MissingBeliefFieldError,
    MissingBindingError,
    PDDLParseError,
    PlanningError,
    UnknownSkillError,
    UnsolvableProblemError,
    UnsupportedRequirementError,
    instantiate,
    load_bindings,
    parse_bindings,
    plan_problem,
)
from hri_pipeline.planning.errors import InvalidPlanError

from .conftest import PDDL, POSE, SOCCER_BELIEF, SOCCER_SKILLS

DOMAIN = PDDL / "soccer/domain.pddl"
PROBLEM = PDDL / "soccer/approach_dribble.pddl"
SPEC = yaml.safe_load((PDDL / "soccer/bindings.yaml").read_text())

TINY_DOMAIN = """(define (domain tiny)
  (:requirements {req})
  (:predicates (p) (q))
  (:action a :parameters () :precondition (p) :effect {effect}))
"""
TINY_PROBLEM = "(define (problem t) (:domain tiny) (:init (p)) (:goal (q)))"


def _write(tmp_path: Path, domain: str, problem: str = TINY_PROBLEM) -> tuple[Path, Path]:
    (tmp_path / "d.pddl").write_text(domain)
    (tmp_path / "p.pddl").write_text(problem)
    return tmp_path / "d.pddl", tmp_path / "p.pddl"


def test_errors_share_a_base():
    for exc in (PDDLParseError, UnsupportedRequirementError, UnsolvableProblemError, UnknownSkillError,
                MissingBindingError, EmptyRangeError, MissingBeliefFieldError, BindingSpecError, InvalidPlanError):
        assert issubclass(exc, PlanningError)


def test_domain_syntax_error_names_file_and_line(tmp_path):
    text = DOMAIN.read_text().replace("(ball ?to))", "(ball ?to)) junk(", 1)
    domain, problem = _write(tmp_path, text, PROBLEM.read_text())
    with pytest.raises(PDDLParseError) as info:
        plan_problem(domain, problem)
    assert info.value.path == str(domain) and info.value.line is not None
    assert f"{domain}:{info.value.line}" in str(info.value)


def test_problem_error_names_problem_file(tmp_path):
    domain, problem = _write(tmp_path, DOMAIN.read_text(), PROBLEM.read_text().replace("(ball pos2)", "(ball posX)"))
    with pytest.raises(PDDLParseError) as info:
        plan_problem(domain, problem)
    assert info.value.path == str(problem)


def test_missing_file(tmp_path):
    with pytest.raises(PDDLParseError, match="cannot read"):
        plan_problem(tmp_path / "nope.pddl", PROBLEM)


@pytest.mark.parametrize("req", [":durative-actions", ":non-deterministic"])
def test_declared_unsupported_requirement(tmp_path, req):
    domain, problem = _write(tmp_path, TINY_DOMAIN.format(req=req, effect="(q)"))
    with pytest.raises(UnsupportedRequirementError, match=req):
        plan_problem(domain, problem)


def test_used_unsupported_feature(tmp_path):
    domain, problem = _write(tmp_path, TINY_DOMAIN.format(req=":strips :conditional-effects", effect="(when (p) (q))"))
    with pytest.raises(UnsupportedRequirementError, match="CONDITIONAL_EFFECTS"):
        plan_problem(domain, problem)


def test_planner_without_action_costs(tmp_path):
    domain = TINY_DOMAIN.format(req=":strips :action-costs", effect="(and (q) (increase (total-cost) 1))")
    domain = domain.replace("(:predicates (p) (q))", "(:predicates (p) (q)) (:functions (total-cost) - number)")
    problem = TINY_PROBLEM.replace("(:init (p))", "(:init (p) (= (total-cost) 0))")
    problem = problem.replace("(:goal (q)))", "(:goal (q)) (:metric minimize (total-cost)))")
    with pytest.raises(UnsupportedRequirementError, match="fast-downward"):
        plan_problem(*_write(tmp_path, domain, problem))


def test_unsolvable(tmp_path):
    domain, problem = _write(tmp_path, DOMAIN.read_text(), PROBLEM.read_text().replace("(target pos3)", ""))
    with pytest.raises(UnsolvableProblemError) as info:
        plan_problem(domain, problem)
    assert info.value.status.startswith("UNSOLVABLE")


def test_unknown_planner():
    with pytest.raises(PlanningError, match="unknown planner"):
        plan_problem(DOMAIN, PROBLEM, planner="vhpop")


def test_unknown_skill(soccer_plan):
    with pytest.raises(UnknownSkillError, match="dribbleball.*known skills: approach_ball"):
        instantiate(soccer_plan, SPEC, SOCCER_BELIEF, {"approach_ball": POSE})


def test_predicate_without_rule(soccer_plan):
    spec = copy.deepcopy(SPEC)
    del spec["constrain"]["atball"]
    with pytest.raises(MissingBindingError, match=r"1 -> \(atball pos2\) -> 2.*'atball'"):
        instantiate(soccer_plan, spec, SOCCER_BELIEF, SOCCER_SKILLS)


def test_action_without_binding(soccer_plan):
    spec = copy.deepcopy(SPEC)
    del spec["actions"]["dribbleball"]
    with pytest.raises(MissingBindingError, match="action 'dribbleball'"):
        instantiate(soccer_plan, spec, SOCCER_BELIEF, SOCCER_SKILLS)


def test_skill_parameter_without_source(soccer_plan):
    skills = dict(SOCCER_SKILLS, dribble_ball=POSE + ["kick"])
    with pytest.raises(MissingBindingError, match="dribble_ball.kick"):
        instantiate(soccer_plan, SPEC, SOCCER_BELIEF, skills)


def test_attribute_without_default(soccer_plan):
    spec = copy.deepcopy(SPEC)
    spec["constrain"]["atball"]["?p"] = {"v": [0, 0.3]}
    del spec["defaults"]["phi"]
    with pytest.raises(MissingBindingError, match="pos2.phi.*no default range for attribute 'phi'"):
        instantiate(soccer_plan, spec, SOCCER_BELIEF, SOCCER_SKILLS)


def test_empty_range_names_parameter(soccer_plan):
    spec = copy.deepcopy(SPEC)
    spec["constrain"]["ball"] = {"?p": {"v": [0.5, 1.0]}}  # composes with atball's [0, 0.3]
    with pytest.raises(EmptyRangeError, match=r"pos2\.v.*\[0\.5, 0\.3\]") as info:
        instantiate(soccer_plan, spec, SOCCER_BELIEF, SOCCER_SKILLS)
    assert info.value.parameter == "pos2.v"


def test_bound_value_outside_constraint(soccer_plan):
    spec = copy.deepcopy(SPEC)
    spec["constrain"]["robot"] = {"?p": {"v": [0, 0.1]}}
    with pytest.raises(EmptyRangeError, match="pos1.v"):
        instantiate(soccer_plan, spec, dict(SOCCER_BELIEF, **{"robot.v": 0.5}), SOCCER_SKILLS)


def test_missing_belief_field(soccer_plan):
    belief = {k: v for k, v in SOCCER_BELIEF.items() if k != "ball.x"}
    with pytest.raises(MissingBeliefFieldError, match=r"'ball.x'.*\(ball pos2\)"):
        instantiate(soccer_plan, SPEC, belief, SOCCER_SKILLS)
    with pytest.raises(MissingBeliefFieldError):
        instantiate(soccer_plan, SPEC, dict(SOCCER_BELIEF, **{"ball.x": float("nan")}), SOCCER_SKILLS)


@pytest.mark.parametrize(
    "patch, match",
    [
        ({"bogus": {}}, "unknown sections"),
        ({"constrain": {"atball": {"?p": {"v": [0]}}}}, r"\[low, high\]"),
        ({"constrain": {"atball": {"?p": {"v": ["0", "import os"]}}}}, "bad expression"),
        ({"bind": {"ball": {"?p": {"x": "ballx"}}}}, "not a belief field"),
        ({"actions": {"approachball": {"parameters": {"?from": {"x": "x"}}, "extra": 1}}}, "unknown keys"),
    ],
)
def test_malformed_spec(patch, match):
    spec = copy.deepcopy(SPEC)
    spec.update(patch)
    with pytest.raises(BindingSpecError, match=match):
        parse_bindings(spec)


def test_spec_names_checked_against_plan(soccer_plan):
    spec = copy.deepcopy(SPEC)
    spec["bind"]["ball"] = {"?q": {"x": "ball.x"}}
    with pytest.raises(BindingSpecError, match=r"predicate ball has parameters \?p"):
        instantiate(soccer_plan, spec, SOCCER_BELIEF, SOCCER_SKILLS)
    spec = copy.deepcopy(SPEC)
    spec["actions"]["dribbleball"]["parameters"]["?to"] = {"x": "x_goal"}
    with pytest.raises(BindingSpecError, match="x_goal"):
        instantiate(soccer_plan, spec, SOCCER_BELIEF, SOCCER_SKILLS)


def test_bad_yaml_file(tmp_path):
    (tmp_path / "b.yaml").write_text("actions: [unclosed\n")
    with pytest.raises(BindingSpecError, match="b.yaml"):
        load_bindings(tmp_path / "b.yaml")


def test_semantic_error_has_line(tmp_path):
    domain, problem = _write(tmp_path, DOMAIN.read_text().replace("(ball ?to))", "(bal ?to))"), PROBLEM.read_text())
    with pytest.raises(PDDLParseError, match=r"bal") as info:
        plan_problem(domain, problem)
    assert info.value.path == str(domain) and info.value.line == 14
