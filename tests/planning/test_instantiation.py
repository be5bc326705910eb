"""Instantiation (paper Fig. 8): bound values from the belief, free parameters with ranges."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from hri_pipeline.planning import (
    BindingSpecError,
    FreeParameter,
    InstantiatedPlan,
    MissingBeliefFieldError,
    StepParameter,
    instantiate,
    normalise_name,
)

from .conftest import KITCHEN_BELIEF, KITCHEN_SKILLS, PDDL, SOCCER_BELIEF, SOCCER_SKILLS


@pytest.fixture(scope="module")
def soccer(soccer_plan, soccer_bindings) -> InstantiatedPlan:
    return instantiate(soccer_plan, soccer_bindings, SOCCER_BELIEF, SOCCER_SKILLS)


def test_soccer_prints_like_fig8(soccer: InstantiatedPlan):
    assert str(soccer).splitlines() == [
        "approach_ball(x=0,y=1,phi=0,v=0,x_g=3,y_g=1,phi_g=[-3.14,3.14],v_g=[0,0.3])",
        "dribble_ball(x=3,y=1,phi=[-3.14,3.14],v=[0,0.3],x_g=1,y_g=3,phi_g=2.6,v_g=0)",
    ]


def test_soccer_free_parameters_are_shared(soccer: InstantiatedPlan):
    assert soccer.free_parameters == (
        FreeParameter("pos2.phi", -math.pi, math.pi),
        FreeParameter("pos2.v", 0.0, 0.3),
    )
    approach, dribble = soccer.steps
    assert approach.skill == "approach_ball" and approach.symbolic == "(approachball pos1 pos2)"
    assert approach.free == {"phi_g": "pos2.phi", "v_g": "pos2.v"}
    assert dribble.free == {"phi": "pos2.phi", "v": "pos2.v"}  # the same variables: the subgoal
    assert approach.bound == {"x": 0, "y": 1, "phi": 0, "v": 0, "x_g": 3, "y_g": 1}
    low, high = soccer.bounds
    np.testing.assert_allclose(low, [-math.pi, 0])
    np.testing.assert_allclose(high, [math.pi, 0.3])


def test_parameters_for_vector_and_batch(soccer: InstantiatedPlan):
    first, second = soccer.parameters_for([0.5, 0.2])
    assert first == {"x": 0, "y": 1, "phi": 0, "v": 0, "x_g": 3, "y_g": 1, "phi_g": 0.5, "v_g": 0.2}
    assert (second["phi"], second["v"], second["x_g"], second["phi_g"]) == (0.5, 0.2, 1, 2.6)
    X = np.array([[0.5, 0.2], [-1.0, 0.1], [2.0, 0.0]])
    batch = soccer.parameters_for_batch(X)
    assert list(batch[0]) == SOCCER_SKILLS["approach_ball"]
    np.testing.assert_array_equal(batch[1]["phi"], X[:, 0])
    np.testing.assert_array_equal(batch[0]["x_g"], [3, 3, 3])
    with pytest.raises(ValueError, match="2 free-parameter values"):
        soccer.parameters_for([0.5])
    with pytest.raises(ValueError, match=r"\(n, 2\)"):
        soccer.parameters_for_batch(np.zeros((3, 3)))


def test_belief_changes_bound_values(soccer_plan, soccer_bindings):
    belief = dict(SOCCER_BELIEF, **{"ball.x": -2.0, "robot.v": 0.4})
    plan = instantiate(soccer_plan, soccer_bindings, belief, SOCCER_SKILLS)
    assert plan.steps[0].bound["v"] == 0.4 and plan.steps[1].bound["x"] == -2.0


def test_kitchen_free_base_poses(kitchen_plan, kitchen_bindings):
    plan = instantiate(kitchen_plan, kitchen_bindings, KITCHEN_BELIEF, KITCHEN_SKILLS)
    arm_steps = [s for s in plan.steps if s.skill in ("pick_up", "put_down")]
    stands = [s.args[3] for s in arm_steps]  # (pickup ?c ?s ?t ?l): a stand pose of its own per cup and table
    assert len(set(stands)) == len(stands)
    base = [f"{stand}.{a}" for stand in stands for a in ("x", "y", "phi")]
    assert sorted(plan.free_names) == sorted(base)  # cups and delivery spots are bound by the belief
    put = [s for s in plan.steps if s.skill == "put_down"][0]
    spot = put.args[1]
    assert (put.bound["obj_x"], put.bound["obj_y"]) == (KITCHEN_BELIEF[f"{spot}.x"], KITCHEN_BELIEF[f"{spot}.y"])
    free = {f.name: f for f in plan.free_parameters}
    go, pick, go_b, put = plan.steps[:4]
    at_a, at_b = pick.args[3], put.args[3]
    assert (free[f"{at_a}.x"].low, free[f"{at_a}.x"].high) == pytest.approx((1.2, 2.8))  # table_a.x -+ 0.8
    assert (free[f"{at_b}.y"].low, free[f"{at_b}.y"].high) == pytest.approx((1.9, 2.4))  # table_b.y - 1.1 .. -0.6
    assert [s.skill for s in plan.steps] == [
        {"gotopose": "navigate", "pickup": "pick_up", "putdown": "put_down"}[a] for a in kitchen_plan.actions
    ]
    tables = {"table_a_x": 2.0, "table_a_y": 1.0, "table_b_x": -1.0, "table_b_y": 3.0}  # the drive's context
    assert go.bound == {"x": 0, "y": 0, "phi": 0, "v": 0, **tables}
    assert go_b.bound == {"v": 0, **tables}  # near stops the base at a table
    assert go.free == {"x_g": f"{at_a}.x", "y_g": f"{at_a}.y", "phi_g": f"{at_a}.phi"}
    assert pick.free == {"x": f"{at_a}.x", "y": f"{at_a}.y", "phi": f"{at_a}.phi"}
    cup = pick.args[0]  # pyperplan's tie-breaking (hash seed) decides which cup goes first
    assert pick.bound == {"obj_x": KITCHEN_BELIEF[f"{cup}.x"], "obj_y": KITCHEN_BELIEF[f"{cup}.y"], "obj_z": 0.75}
    assert go_b.free["x"] == f"{at_a}.x" and go_b.free["x_g"] == f"{at_b}.x"
    spot = put.args[1]
    assert put.bound == {"obj_x": KITCHEN_BELIEF[f"{spot}.x"], "obj_y": KITCHEN_BELIEF[f"{spot}.y"], "obj_z": 0.75}
    x = np.array([(f.low + f.high) / 2 for f in plan.free_parameters])
    params = plan.parameters_for(x)
    assert params[1]["x"] == params[0]["x_g"] == pytest.approx(2.0)


@pytest.mark.parametrize("context,error,message", [
    ({"x": "robot.x"}, BindingSpecError, r"'x' fed by both \?from.x and context robot.x"),
    ({"wheel_m": "robot.x"}, BindingSpecError, r"feeds \['wheel_m'\], which skill navigate does not have"),
    ({"table_a_x": "lamp.x"}, MissingBeliefFieldError, "lamp.x"),
])
def test_bad_context_is_named(kitchen_plan, context, error, message):
    spec = yaml.safe_load((PDDL / "kitchen" / "bindings.yaml").read_text())
    spec["actions"]["gotopose"]["context"] = context
    with pytest.raises(error, match=message):
        instantiate(kitchen_plan, spec, KITCHEN_BELIEF, KITCHEN_SKILLS)


def test_name_normalisation():
    assert normalise_name("approach_ball") == normalise_name("approachBall") == normalise_name("approachball")
    assert normalise_name("goto-pose") == "gotopose"


def test_values_are_checked():
    with pytest.raises(ValueError, match="exactly one"):
        StepParameter("x", value=1.0, free="pos2.x")
    with pytest.raises(ValueError, match="low < high"):
        FreeParameter("pos2.v", 0.3, 0.0)
    with pytest.raises(ValueError, match="pos2.phi"):
        FreeParameter("phi", 0.0, 1.0)
    with pytest.raises(ValueError, match="unknown free"):
        from hri_pipeline.planning import InstantiatedStep

        InstantiatedPlan((InstantiatedStep(1, "s", "a", (), (StepParameter("x", free="p.x"),)),), ())
