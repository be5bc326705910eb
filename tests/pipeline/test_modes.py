"""Execution modes: assertion and refinement composed step by step (synthetic models)."""

import numpy as np
import pytest

from hri_pipeline.optimization import GridOptimizer
from hri_pipeline.pipeline.assertion import ExecutionPlan, SubgoalSpec
from hri_pipeline.pipeline.modes import Assertion, Mode
from hri_pipeline.planning import FreeParameter, InstantiatedPlan, InstantiatedStep, StepParameter

POSE = ("x", "y", "phi", "v", "x_g", "y_g", "phi_g", "v_g")
LEG = POSE + ("ball_x", "ball_y")
RANGES = {"x": (-4.0, 4.0), "y": (-2.0, 2.0), "phi": (-np.pi, np.pi), "v": (0.0, 0.5)}
SUBGOAL = SubgoalSpec("goto_pose_near_ball", POSE[4:], POSE[:4], RANGES, {"ball_x": "x_g", "ball_y": "y_g"})
LEG_SUBGOAL = SubgoalSpec("goto_pose_near_ball", POSE[4:], POSE[:4], RANGES, {"ball_x": "ball_x", "ball_y": "ball_y"})


def distance(c):
    return np.hypot(np.asarray(c["x_g"]) - c["x"], np.asarray(c["y_g"]) - c["y"])


PREDICTORS = {"approach_ball": distance, "goto_pose_near_ball": distance}


def from_behind(c):
    """Stand-in approach model: succeeds from behind the ball (x < x_g - 0.5) on its line."""
    return (np.asarray(c["x"]) < np.asarray(c["x_g"]) - 0.5) & (np.abs(np.asarray(c["y"])) < 0.5)


def nothing(c):
    """Stand-in check that nothing passes."""
    return np.zeros(len(c["x"]), dtype=bool)


def clear_leg(c):
    """Stand-in leg model: a leg starting at x > 1.5 touches the ball unless it goes sideways."""
    return (np.asarray(c["x"]) <= 1.5) | (np.asarray(c["y_g"]) >= 1.0)


def approach(x_start: float) -> InstantiatedPlan:
    values = dict(zip(POSE, (x_start, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)))
    step = InstantiatedStep(0, "approach_ball", "approachball", ("pos1", "pos2"), tuple(StepParameter(p, value=values[p]) for p in POSE))
    return InstantiatedPlan((step,), ())


def mode(assertion: bool, checks=None, leg: bool = True, **extra) -> Mode:
    a = Assertion("approach_ball", SUBGOAL, LEG, LEG_SUBGOAL if leg else None, LEG, 1, extra.pop("from_subgoal", {}),
                  extra.pop("models_from_subgoal", {}))
    return Mode("m", "refined", checks or {"approach_ball": from_behind, "goto_pose_near_ball": clear_leg},
                a if assertion else None, **extra)


def choose(m: Mode, plan: InstantiatedPlan, step: int = 0, predictors=PREDICTORS):
    def observe(skill):
        return {p: plan.steps[0].bound[p] for p in POSE[:4]}  # the robot is where the plan starts

    return m.choose(ExecutionPlan.of(plan), step, predictors, GridOptimizer(points_per_dim=5), np.random.default_rng(0), {}, observe)


def test_assertion_off_runs_the_plain_plan_even_where_failure_is_predicted():
    plan, choice = choose(mode(assertion=False), approach(2.0))
    assert plan.plan.steps == approach(2.0).steps and plan.n_subgoals == 0
    assert choice.valid and choice.result is None  # nothing to choose: the approach runs as it is


def test_assertion_on_adds_no_subgoal_where_success_is_predicted():
    plan, _ = choose(mode(assertion=True), approach(-2.0))
    assert plan.n_subgoals == 0 and len(plan.plan.steps) == 1


def test_assertion_on_inserts_the_subgoal_exactly_before_the_step_predicted_to_fail():
    plan, choice = choose(mode(assertion=True), approach(1.0))  # x = 1: in front of the ball, legs are clear
    assert [s.skill for s in plan.plan.steps] == ["goto_pose_near_ball", "approach_ball"]
    assert plan.inserted == (True, False) and plan.from_subgoal == (False, True)
    chosen = dict(zip(plan.plan.free_names, choice.values))
    assert choice.valid and choice.relaxations == 0
    assert chosen["subgoal0.x"] < -0.5 and abs(chosen["subgoal0.y"]) < 0.5  # in the approach's success region


def test_a_leg_that_cannot_pass_gets_a_subgoal_before_it_and_one_that_can_gets_none():
    nested, choice = choose(mode(assertion=True), approach(2.0))  # x = 2: every leg towards the region touches the ball
    assert [s.skill for s in nested.plan.steps] == ["goto_pose_near_ball", "goto_pose_near_ball", "approach_ball"]
    chosen = dict(zip(nested.plan.free_names, choice.values))
    assert choice.valid and choice.relaxations == 0
    assert chosen["subgoal0_1.y"] >= 1.0  # sideways first, then clear to go on
    assert chosen["subgoal0.x"] < -0.5 and abs(chosen["subgoal0.y"]) < 0.5
    without, _ = choose(mode(assertion=True, leg=False), approach(2.0))
    assert without.n_subgoals == 1  # no leg subgoal spec: one subgoal, the checks relaxed instead


def test_a_step_starting_at_a_subgoal_must_also_pass_the_checks_learned_there():
    far_enough = {"approach_ball": lambda c: np.asarray(c["x"]) < -1.5}  # learned at subgoal-like starts
    plan, choice = choose(mode(assertion=True, from_subgoal=far_enough), approach(1.0))
    assert dict(zip(plan.plan.free_names, choice.values))["subgoal0.x"] < -1.5
    checks = mode(assertion=True, from_subgoal=far_enough).step_checks(plan)
    assert checks[0] is not None and checks[1] is not None
    plain = mode(assertion=True, from_subgoal=far_enough).step_checks(ExecutionPlan.of(approach(1.0)))
    assert plain[0] is from_behind  # the plain approach does not start at a subgoal


def test_a_step_starting_at_a_subgoal_is_predicted_by_the_models_learned_there():
    """Learned at subgoal starts: an approach from closer than 3 m takes 5 s longer. The plain
    approach model (distance) puts the subgoal 2 m from the ball; this one 4 m."""

    def slow_when_close(c):
        d = distance(c)
        return d + 5.0 * (d < 3.0)

    plan, choice = choose(mode(assertion=True), approach(1.0))
    assert plan.plan.steps[1].predicted_by == "approach_ball"
    assert dict(zip(plan.plan.free_names, choice.values))["subgoal0.x"] == pytest.approx(-2.0)
    learned = mode(assertion=True, models_from_subgoal={"approach_ball": "approach_ball@approach"})
    plan, choice = choose(learned, approach(1.0), predictors={**PREDICTORS, "approach_ball@approach": slow_when_close})
    assert [s.predicted_by for s in plan.plan.steps] == ["goto_pose_near_ball", "approach_ball@approach"]
    assert plan.plan.steps[1].skill == "approach_ball"  # it still runs the approach
    chosen = dict(zip(plan.plan.free_names, choice.values))
    assert np.hypot(chosen["subgoal0.x"], chosen["subgoal0.y"]) >= 3.0
    assert choice.predicted_s[1] == pytest.approx(slow_when_close({k: np.array([v]) for k, v in {
        "x": chosen["subgoal0.x"], "y": chosen["subgoal0.y"], "x_g": 0.0, "y_g": 0.0}.items()})[0])


def test_fixed_mode_fixes_the_tasks_free_parameters_clipped_into_their_ranges():
    step = InstantiatedStep(0, "approach_ball", "approachball", ("a", "b"),
                            tuple(StepParameter(p, free="b.v") if p == "v_g" else StepParameter(p, value=0.0) for p in POSE))
    plan = InstantiatedPlan((step,), (FreeParameter("b.v", 0.1, 0.3),))
    assert Mode("zero", "fixed", value=0.0).fixed_values(plan) == {"b.v": pytest.approx(0.1)}
    assert Mode("r", "refined").fixed_values(plan) == {}


def test_no_choice_passing_even_relaxed_is_not_valid():
    step = InstantiatedStep(0, "approach_ball", "approachball", ("a", "b"),
                            tuple(StepParameter(p, free="b.phi") if p == "phi_g" else StepParameter(p, value=0.0) for p in POSE))
    plan = InstantiatedPlan((step,), (FreeParameter("b.phi", -1.0, 1.0),))
    never = Mode("m", "greedy", {"approach_ball": nothing})
    _, choice = choose(never, plan)
    assert not choice.valid


class RiskGrowsWithHeading:
    """Stand-in priced check: every heading passes, a failure is expected to cost |phi_g| s."""

    def __call__(self, c):
        return self.assess(c)[0]

    def assess(self, c):
        phi = np.asarray(c["phi_g"], dtype=float)
        return np.ones(len(phi), dtype=bool), np.abs(phi)


def approach_then_dribble() -> InstantiatedPlan:
    """The approach's heading ``b.phi`` is the dribble's start heading; the dribble is fastest from 1 rad."""
    approach = InstantiatedStep(0, "approach_ball", "approachball", ("a", "b"),
                                tuple(StepParameter(p, free="b.phi") if p == "phi_g" else StepParameter(p, value=0.0) for p in POSE))
    dribble = InstantiatedStep(1, "dribble_ball", "dribbleball", ("b", "c"),
                               tuple(StepParameter(p, free="b.phi") if p == "phi" else StepParameter(p, value=0.0) for p in POSE))
    return InstantiatedPlan((approach, dribble), (FreeParameter("b.phi", -1.5, 1.5),))


def test_no_riskier_than_greedy_keeps_refinement_from_buying_speed_with_risk():
    plan = approach_then_dribble()
    predictors = {"approach_ball": lambda c: np.ones(len(c["x"])),
                  "dribble_ball": lambda c: 5.0 * np.abs(np.asarray(c["phi"]) - 1.0)}
    checks = {"approach_ball": RiskGrowsWithHeading()}

    def chosen(m: Mode) -> float:
        _, choice = m.choose(ExecutionPlan.of(plan), 0, predictors, GridOptimizer(points_per_dim=5), np.random.default_rng(0),
                             {}, lambda skill: {p: 0.0 for p in POSE[:4]})
        assert choice.valid
        return float(choice.values[0])

    assert chosen(Mode("greedy", "greedy", checks)) == pytest.approx(0.0)  # the approach alone: the safest heading
    assert chosen(Mode("refined", "refined", checks)) == pytest.approx(0.75)  # 4 s faster dribble for 0.75 s of risk
    assert chosen(Mode("safe", "refined", checks, risk_over_greedy_s=0.0)) == pytest.approx(0.0)
    assert chosen(Mode("tolerant", "refined", checks, risk_over_greedy_s=0.8)) == pytest.approx(0.75)


ALIGNED = SubgoalSpec("goto_pose_near_ball", POSE[4:], POSE[:4], {k: RANGES[k] for k in ("x", "y", "v")},
                      {"ball_x": "x_g", "ball_y": "y_g"}, aligned={"phi": "phi_g"})


def approach_with_free_heading(x_start: float = 1.0) -> InstantiatedPlan:
    """An approach from in front of the ball whose arrival heading ``b.phi`` is free."""
    values = dict(zip(POSE, (x_start, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)))
    step = InstantiatedStep(0, "approach_ball", "approachball", ("a", "b"),
                            tuple(StepParameter(p, free="b.phi") if p == "phi_g" else StepParameter(p, value=values[p]) for p in POSE))
    return InstantiatedPlan((step,), (FreeParameter("b.phi", -1.5, 1.5),))


def starts_mode(starts, approach_check) -> Mode:
    a = Assertion("approach_ball", ALIGNED, LEG, LEG_SUBGOAL, LEG, 1, starts=starts)
    return Mode("m", "refined", {"approach_ball": approach_check, "goto_pose_near_ball": clear_leg}, a)


def heading_in(*headings):
    """Stand-in approach model: succeeds from behind the ball, arriving within 0.2 rad of one of ``headings``."""
    return lambda c: from_behind(c) & np.any([np.abs(np.asarray(c["phi_g"]) - h) < 0.2 for h in headings], axis=0)


heading_near_half = heading_in(0.5)


def test_start_points_grid_the_guarded_steps_own_free_parameters_not_yet_pinned():
    a = starts_mode({"phi_g": 4, "v_g": 3}, from_behind).assertion
    plan = ExecutionPlan.of(approach_with_free_heading()).with_subgoal(0, ALIGNED, LEG)
    points = a.start_points(plan, 0, {})  # at the leg: it serves the approach, which sets b.phi (v_g is bound)
    assert [p["b.phi"] for p in points] == pytest.approx([-1.5, -0.5, 0.5, 1.5])
    assert a.start_points(plan, 0, {"b.phi": 0.2}) == []  # pinned already: nothing left to grid
    assert starts_mode({}, from_behind).assertion.start_points(plan, 0, {}) == []


def test_an_asserting_decision_is_also_made_from_the_grid_of_arrivals():
    # The joint search (5 grid points per parameter: headings -1.5, -0.75, 0, 0.75, 1.5) never arrives
    # near 0.5 rad, where alone the approach can succeed; pinned at the starts' 0.5 a subgoal behind the
    # ball passes.
    plan = approach_with_free_heading()
    joint_plan, joint = choose(starts_mode({}, heading_near_half), plan)
    assert joint_plan.n_subgoals >= 1 and not joint.valid
    chosen_plan, choice = choose(starts_mode({"phi_g": 4}, heading_near_half), plan)
    chosen = dict(zip(chosen_plan.plan.free_names, choice.values))
    assert choice.valid and choice.relaxations == 0 and chosen_plan.n_subgoals == 1
    assert chosen["b.phi"] == pytest.approx(0.5) and chosen["subgoal0.x"] < -0.5


def test_the_joint_decision_stays_where_no_pinned_one_is_predicted_faster():
    # Every heading passes from behind; the joint search finds the subgoal straight behind (heading 0),
    # which none of the starts' headings (-1.5, -0.5, 0.5, 1.5) beats.
    plan = approach_with_free_heading()
    _, joint = choose(starts_mode({}, from_behind), plan)
    chosen_plan, choice = choose(starts_mode({"phi_g": 4}, from_behind), plan)
    assert choice.valid and chosen_plan.n_subgoals == 1
    assert choice.values == pytest.approx(joint.values)


class Tiered:
    """Stand-in failure check relaxed in tiers: ``tiers[k]`` is what passes after k relaxations."""

    def __init__(self, tiers, k: int = 0):
        self.tiers, self.k = tiers, k

    def __call__(self, c):
        return self.tiers[self.k](c)

    def relaxed(self):
        return Tiered(self.tiers, self.k + 1) if self.k + 1 < len(self.tiers) else None


def choose_fastest_at_half(tiers):
    """Grid of arrivals at -1.5, -0.5, 0.5, 1.5; the approach is predicted 3 s per rad slower away from 0.5."""
    predictors = {**PREDICTORS, "approach_ball": lambda c: distance(c) + 3.0 * np.abs(np.asarray(c["phi_g"]) - 0.5)}
    plan = approach_with_free_heading()
    joint_plan, joint = choose(starts_mode({}, Tiered(tiers)), plan, predictors=predictors)
    chosen_plan, choice = choose(starts_mode({"phi_g": 4}, Tiered(tiers)), plan, predictors=predictors)
    return joint, dict(zip(joint_plan.plan.free_names, joint.values)), choice, dict(zip(chosen_plan.plan.free_names, choice.values))


def test_pinned_decisions_are_judged_under_the_checks_relaxed_as_often_as_the_joint_one_needed():
    # Nothing passes unrelaxed; relaxed once, arrivals at 0 (the joint grid's) and 0.5 (the starts') do.
    joint, joint_free, choice, chosen = choose_fastest_at_half((nothing, heading_in(0.0, 0.5)))
    assert joint.valid and joint.relaxations == 1 and joint_free["b.phi"] == pytest.approx(0.0)
    assert choice.valid and choice.relaxations == 1 and chosen["b.phi"] == pytest.approx(0.5)


def test_a_pinned_decision_that_needs_the_checks_relaxed_more_often_is_not_kept():
    # Relaxed once, only 0 passes; 0.5 (predicted 1.5 s faster) needs a second relaxation.
    joint, joint_free, choice, chosen = choose_fastest_at_half((nothing, heading_in(0.0), heading_in(0.0, 0.5)))
    assert joint.relaxations == 1 and joint_free["b.phi"] == pytest.approx(0.0)
    assert choice.relaxations == 1 and chosen["b.phi"] == pytest.approx(0.0)
