"""Subgoal assertion as a plan transform: the inserted leg, its parameters and the roles."""

import numpy as np
import pytest

from hri_pipeline.pipeline.assertion import ExecutionPlan, SubgoalSpec
from hri_pipeline.planning import InstantiatedPlan, InstantiatedStep, StepParameter

POSE = ("x", "y", "phi", "v", "x_g", "y_g", "phi_g", "v_g")
SPEC = SubgoalSpec("goto_pose", ("x_g", "y_g", "phi_g", "v_g"), ("x", "y", "phi", "v"),
                   {"x": (-4.0, 4.0), "y": (-2.0, 2.0), "phi": (-np.pi, np.pi), "v": (0.0, 0.5)})
NEAR_BALL = SubgoalSpec("goto_pose_near_ball", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges,
                        {"ball_x": "x_g", "ball_y": "y_g"})


def approach(x_start: float) -> InstantiatedPlan:
    values = dict(zip(POSE, (x_start, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)))
    step = InstantiatedStep(0, "approach_ball", "approachball", ("pos1", "pos2"), tuple(StepParameter(p, value=values[p]) for p in POSE))
    return InstantiatedPlan((step,), ())


def asserted(spec: SubgoalSpec = SPEC, parameters=POSE, x_start: float = 2.0) -> ExecutionPlan:
    return ExecutionPlan.of(approach(x_start)).with_subgoal(0, spec, parameters)


def test_the_leg_runs_from_the_old_start_via_the_free_subgoal_to_the_failing_step():
    plan = asserted()
    assert [s.skill for s in plan.plan.steps] == ["goto_pose", "approach_ball"]
    assert plan.plan.free_names == ("subgoal0.x", "subgoal0.y", "subgoal0.phi", "subgoal0.v")
    goto, app = plan.plan.steps
    assert goto.bound["x"] == 2.0 and goto.free["x_g"] == "subgoal0.x"  # from the old start ...
    assert app.free["x"] == "subgoal0.x" and app.bound["x_g"] == 0.0     # ... via the subgoal to the ball
    assert plan.inserted == (True, False) and plan.from_subgoal == (False, True) and plan.n_subgoals == 1


def test_subgoal_spec_is_checked():
    with pytest.raises(KeyError, match="phi"):
        SubgoalSpec("goto_pose", ("x_g", "phi_g"), ("x", "phi"), {"x": (0, 1)})


def test_context_parameters_of_the_inserted_leg_come_from_the_failing_step():
    leg = asserted(NEAR_BALL, POSE + ("ball_x", "ball_y")).plan.steps[0]
    assert leg.skill == "goto_pose_near_ball"
    assert leg.bound["ball_x"] == 0.0 and leg.bound["ball_y"] == 0.0  # the approach's ball


def test_aligned_subgoal_parameter_is_the_failing_steps_not_free():
    spec = SubgoalSpec("goto_pose", SPEC.goal_parameters, SPEC.start_parameters,
                       {k: v for k, v in SPEC.ranges.items() if k != "phi"}, aligned={"phi": "phi_g"})
    plan = asserted(spec).plan
    leg, app = plan.steps
    assert plan.free_names == ("subgoal0.x", "subgoal0.y", "subgoal0.v")
    assert leg.bound["phi_g"] == 0.0 and app.bound["phi"] == 0.0  # arrive facing the approach heading
    with pytest.raises(KeyError, match="aligned"):
        SubgoalSpec("goto_pose", ("x_g",), ("x",), {"x": (0, 1)}, aligned={"phi": "phi_g"})


def test_subgoal_kept_near_a_parameter_of_the_failing_step():
    spec = SubgoalSpec("goto_pose", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges, near={"x": ("x_g", 1.5)})
    plan = asserted(spec).plan
    low, high = plan.bounds
    assert dict(zip(plan.free_names, zip(low, high)))["subgoal0.x"] == (-1.5, 1.5)  # the ball at x_g = 0
    assert dict(zip(plan.free_names, zip(low, high)))["subgoal0.y"] == (-2.0, 2.0)  # y: its range only
    with pytest.raises(KeyError, match="near"):
        SubgoalSpec("goto_pose", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges, near={"w": ("x_g", 1.0)})
    far = SubgoalSpec("goto_pose", SPEC.goal_parameters, SPEC.start_parameters, {**SPEC.ranges, "x": (8.5, 9.5)},
                      near={"x": ("x_g", 1.0)})  # no x in [8.5, 9.5] is within 1 m of the ball at 0
    with pytest.raises(ValueError, match="no subgoal x within"):
        asserted(far)


def test_a_subgoal_before_a_leg_is_named_apart_and_takes_its_roles():
    leg_spec = SubgoalSpec("goto_pose_near_ball", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges,
                           {"ball_x": "ball_x", "ball_y": "ball_y"})
    parameters = POSE + ("ball_x", "ball_y")
    plan = asserted(NEAR_BALL, parameters).with_subgoal(0, leg_spec, parameters)
    first, second, app = plan.plan.steps
    assert first.bound["x"] == 2.0 and first.free["x_g"] == "subgoal0_1.x"  # from the start to the new subgoal ...
    assert second.free["x"] == "subgoal0_1.x" and second.free["x_g"] == "subgoal0.x"  # ... on to the first ...
    assert app.free["x"] == "subgoal0.x" and first.bound["ball_x"] == second.bound["ball_x"] == 0.0  # ... and the ball
    assert plan.inserted == (True, True, False) and plan.from_subgoal == (False, True, True)
