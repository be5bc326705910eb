"""Subgoal assertion as a plan transform."""

import numpy as np
import pytest

from hri_pipeline.optimization import GridOptimizer
from hri_pipeline.pipeline.assertion import LegAssertion, SubgoalSpec, assert_subgoals
from hri_pipeline.pipeline.refinement import has_valid_choice, refine_step
from hri_pipeline.planning import InstantiatedPlan, InstantiatedStep, StepParameter

POSE = ("x", "y", "phi", "v", "x_g", "y_g", "phi_g", "v_g")
SPEC = SubgoalSpec("goto_pose", ("x_g", "y_g", "phi_g", "v_g"), ("x", "y", "phi", "v"),
                   {"x": (-4.0, 4.0), "y": (-2.0, 2.0), "phi": (-np.pi, np.pi), "v": (0.0, 0.5)})


def approach(x_start):
    values = dict(zip(POSE, (x_start, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)))
    step = InstantiatedStep(0, "approach_ball", "approachball", ("pos1", "pos2"), tuple(StepParameter(p, value=values[p]) for p in POSE))
    return InstantiatedPlan((step,), ())


def succeeds_from_behind(columns):
    """A stand-in failure model: succeeds when starting behind the goal (x < goal x - 0.5)."""
    return np.asarray(columns["x"]) < np.asarray(columns["x_g"]) - 0.5


FAILURE = {"approach_ball": succeeds_from_behind}


def test_no_subgoal_when_success_is_predicted():
    plan, asserted = assert_subgoals(approach(-2.0), FAILURE, SPEC, POSE)
    assert asserted == () and len(plan.steps) == 1


def test_subgoal_inserted_exactly_when_failure_is_predicted():
    plan, asserted = assert_subgoals(approach(2.0), FAILURE, SPEC, POSE)
    assert asserted == (0,)
    assert [s.skill for s in plan.steps] == ["goto_pose", "approach_ball"]
    assert plan.free_names == ("subgoal0.x", "subgoal0.y", "subgoal0.phi", "subgoal0.v")
    goto, app = plan.steps
    assert goto.bound["x"] == 2.0 and goto.free["x_g"] == "subgoal0.x"  # from the old start ...
    assert app.free["x"] == "subgoal0.x" and app.bound["x_g"] == 0.0     # ... via the subgoal to the ball


def test_refined_subgoal_lies_in_the_predicted_success_region():
    plan, _ = assert_subgoals(approach(2.0), FAILURE, SPEC, POSE)
    predictors = {"goto_pose": lambda c: np.hypot(c["x_g"] - c["x"], c["y_g"] - c["y"]),
                  "approach_ball": lambda c: np.hypot(c["x_g"] - c["x"], c["y_g"] - c["y"])}
    choice = refine_step(plan, predictors, 0, "refined", GridOptimizer(points_per_dim=9), np.random.default_rng(0), {}, validity=FAILURE)
    subgoal = dict(zip(plan.free_names, choice.values))
    assert subgoal["subgoal0.x"] < -0.5
    assert np.isfinite(choice.predicted_s).all()


def test_skill_without_failure_model_passes_through_unchanged():
    plan = approach(2.0)
    same, asserted = assert_subgoals(plan, {"dribble_ball": succeeds_from_behind}, SPEC, POSE)
    assert asserted == () and same == plan


def test_subgoal_spec_is_checked():
    with pytest.raises(KeyError, match="phi"):
        SubgoalSpec("goto_pose", ("x_g", "phi_g"), ("x", "phi"), {"x": (0, 1)})


def test_success_predictor_margins_keep_subgoals_off_the_border():
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    x = np.linspace(-2, 2, 401)[:, None]
    model = DecisionTreeClassifier().fit(x, x[:, 0] < 0.0)  # success left of 0
    plain = SuccessPredictor(model, RawFeatures(["x"]))
    robust = SuccessPredictor(model, RawFeatures(["x"]), margins={"x": 0.2})
    points = {"x": np.array([-1.0, -0.1, 0.1])}
    assert plain(points).tolist() == [True, True, False]
    assert robust(points).tolist() == [True, False, False]


def test_context_parameters_of_the_inserted_leg_come_from_the_failing_step():
    spec = SubgoalSpec("goto_pose_near_ball", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges,
                       {"ball_x": "x_g", "ball_y": "y_g"})
    plan, asserted = assert_subgoals(approach(2.0), FAILURE, spec, POSE + ("ball_x", "ball_y"))
    leg = plan.steps[0]
    assert asserted == (0,) and leg.skill == "goto_pose_near_ball"
    assert leg.bound["ball_x"] == 0.0 and leg.bound["ball_y"] == 0.0  # the approach's ball


def test_leg_predicted_to_touch_the_ball_makes_the_subgoal_invalid():
    """With a failure model for the leg too, the refined subgoal avoids legs through the ball."""
    spec = SubgoalSpec("goto_pose_near_ball", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges,
                       {"ball_x": "x_g", "ball_y": "y_g"})
    plan, _ = assert_subgoals(approach(2.0), FAILURE, spec, POSE + ("ball_x", "ball_y"))

    def leg_clear_of_ball(c):  # stand-in: the straight leg from (2, 0) must pass the ball by 1 m
        return np.abs(np.asarray(c["y_g"])) >= 1.0

    predictors = {"goto_pose_near_ball": lambda c: np.hypot(c["x_g"] - c["x"], c["y_g"] - c["y"]),
                  "approach_ball": lambda c: np.hypot(c["x_g"] - c["x"], c["y_g"] - c["y"])}
    optimizer = GridOptimizer(points_per_dim=9)
    free = refine_step(plan, predictors, 0, "refined", optimizer, np.random.default_rng(0), {}, validity=FAILURE)
    guarded = refine_step(plan, predictors, 0, "refined", optimizer, np.random.default_rng(0), {},
                          validity={**FAILURE, "goto_pose_near_ball": leg_clear_of_ball})
    assert abs(dict(zip(plan.free_names, free.values))["subgoal0.y"]) < 1.0  # shortest: past the ball
    assert abs(dict(zip(plan.free_names, guarded.values))["subgoal0.y"]) >= 1.0
    assert np.isfinite(guarded.predicted_s).all()


def test_laplace_estimate_distrusts_small_pure_leaves():
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    # success on [0, 1) from 3 samples, on [2, 3) from 40; failure elsewhere
    x = np.concatenate([np.linspace(0, 0.9, 3), np.linspace(2, 2.9, 40), np.linspace(-2, -0.5, 20), np.linspace(1.2, 1.8, 20)])
    success = (x >= 0) & ((x < 1) | (x >= 2))
    model = DecisionTreeClassifier(random_state=0).fit(x[:, None], success)
    points = {"x": np.array([0.5, 2.5, -1.0])}
    assert SuccessPredictor(model, RawFeatures(["x"]), 0.9)(points).tolist() == [True, True, False]
    laplace = SuccessPredictor(model, RawFeatures(["x"]), 0.9, laplace=True)
    assert laplace(points).tolist() == [False, True, False]  # 4/5 < 0.9 <= 41/42


def test_aligned_subgoal_parameter_is_the_failing_steps_not_free():
    spec = SubgoalSpec("goto_pose", SPEC.goal_parameters, SPEC.start_parameters,
                       {k: v for k, v in SPEC.ranges.items() if k != "phi"}, aligned={"phi": "phi_g"})
    plan, _ = assert_subgoals(approach(2.0), FAILURE, spec, POSE)
    leg, app = plan.steps
    assert plan.free_names == ("subgoal0.x", "subgoal0.y", "subgoal0.v")
    assert leg.bound["phi_g"] == 0.0 and app.bound["phi"] == 0.0  # arrive facing the approach heading
    with pytest.raises(KeyError, match="aligned"):
        SubgoalSpec("goto_pose", ("x_g",), ("x",), {"x": (0, 1)}, aligned={"phi": "phi_g"})


@pytest.mark.parametrize("learner", ["tree", "forest"])
@pytest.mark.parametrize("threshold", [0.5, 0.8])
def test_success_probability_threshold_matches_scikit_learn(learner, threshold):
    from sklearn.ensemble import RandomForestClassifier
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    rng = np.random.default_rng(0)
    X = rng.uniform(-2, 2, size=(400, 2))
    y = (X[:, 0] + 0.3 * rng.standard_normal(400)) < 0.0  # noisy border: leaves of mixed purity
    model = (DecisionTreeClassifier(min_samples_leaf=20, random_state=0) if learner == "tree"
             else RandomForestClassifier(n_estimators=5, random_state=0)).fit(X, y)
    points = {"a": rng.uniform(-2, 2, 300), "b": rng.uniform(-2, 2, 300)}
    sure = SuccessPredictor(model, RawFeatures(["a", "b"]), min_probability=threshold)(points)
    Xp = np.column_stack([points["a"], points["b"]])
    expected = model.predict(Xp) if threshold == 0.5 else model.predict_proba(Xp)[:, 1] >= threshold
    np.testing.assert_array_equal(sure, np.asarray(expected, dtype=bool))
    assert 0 < sure.sum() < len(sure)


def test_success_predictor_relaxes_margins_then_certainty():
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    model = DecisionTreeClassifier().fit(np.array([[0.0], [1.0]]), [False, True])
    strict = SuccessPredictor(model, RawFeatures(["x"]), 0.9, {"x": 0.1}, laplace=True)
    no_margins = strict.relaxed()
    assert no_margins.margins == {} and no_margins.min_probability == 0.9 and no_margins.laplace
    ladder = [no_margins]
    while (weaker := ladder[-1].relaxed()) is not None:
        ladder.append(weaker)
    assert [round(c.min_probability, 2) for c in ladder] == [0.9, 0.8, 0.7, 0.6, 0.5, 0.5]
    assert ladder[-2].laplace and not ladder[-1].laplace


def test_forest_laplace_averages_its_trees_corrected_leaf_shares():
    from sklearn.ensemble import RandomForestClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    rng = np.random.default_rng(0)
    X = rng.uniform(-2, 2, size=(300, 1))
    y = (X[:, 0] + 0.3 * rng.standard_normal(300)) < 0.0
    forest = RandomForestClassifier(n_estimators=7, min_samples_leaf=3, random_state=0).fit(X, y)
    points = rng.uniform(-2, 2, (200, 1)).astype(np.float32)
    expected = np.zeros(len(points))
    for tree in forest.estimators_:
        leaf = tree.apply(points)
        share = tree.predict_proba(points)[:, 1]
        n = tree.tree_.n_node_samples[leaf]
        expected += (share * n + 1) / (n + 2) / len(forest.estimators_)
    sure = SuccessPredictor(forest, RawFeatures(["x"]), 0.8, laplace=True)({"x": points[:, 0].astype(float)})
    np.testing.assert_array_equal(sure, expected >= 0.8)
    assert 0 < sure.sum() < len(sure)


def test_success_predictor_prices_failure_at_its_least_sure_margin():
    from sklearn.tree import DecisionTreeClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    x = np.concatenate([np.linspace(0, 0.9, 10), np.linspace(1.0, 1.9, 10)])
    success = np.concatenate([np.ones(10, bool), np.arange(10) % 4 != 0])  # 10/10, then 7/10
    model = DecisionTreeClassifier(max_depth=1).fit(x[:, None], success)
    check = SuccessPredictor(model, RawFeatures(["x"]), 0.6, {"x": 0.5}, failure_cost_s=20.0)
    ok, cost = check.assess({"x": np.array([0.2, 0.7])})
    assert ok.tolist() == [True, True]  # 0.7 >= 0.6 also at x + 0.5
    np.testing.assert_allclose(cost, [0.0, 20.0 * 0.3])  # x = 0.7 may start at 1.2: 3 in 10 fail there
    np.testing.assert_array_equal(check({"x": np.array([0.2, 0.7])}), ok)


def test_subgoal_kept_near_a_parameter_of_the_failing_step():
    spec = SubgoalSpec("goto_pose", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges, near={"x": ("x_g", 1.5)})
    plan, _ = assert_subgoals(approach(2.0), FAILURE, spec, POSE)
    low, high = plan.bounds
    assert dict(zip(plan.free_names, zip(low, high)))["subgoal0.x"] == (-1.5, 1.5)  # the ball at x_g = 0
    assert dict(zip(plan.free_names, zip(low, high)))["subgoal0.y"] == (-2.0, 2.0)  # y: its range only
    with pytest.raises(KeyError, match="near"):
        SubgoalSpec("goto_pose", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges, near={"w": ("x_g", 1.0)})
    far = SubgoalSpec("goto_pose", SPEC.goal_parameters, SPEC.start_parameters, {**SPEC.ranges, "x": (8.5, 9.5)},
                      near={"x": ("x_g", 1.0)})  # no x in [8.5, 9.5] is within 1 m of the ball at 0
    with pytest.raises(ValueError, match="no subgoal x within"):
        assert_subgoals(approach(2.0), FAILURE, far, POSE)


def nested_setup():
    """A start at x = 2 from which every leg towards the approach's region touches the ball,
    but a leg sideways (to y >= 1) is clear; the approach succeeds from behind and on its line."""
    spec = SubgoalSpec("goto_pose_near_ball", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges,
                       {"ball_x": "x_g", "ball_y": "y_g"})
    leg_spec = SubgoalSpec("goto_pose_near_ball", SPEC.goal_parameters, SPEC.start_parameters, SPEC.ranges,
                           {"ball_x": "ball_x", "ball_y": "ball_y"})
    validity = {
        "approach_ball": lambda c: succeeds_from_behind(c) & (np.abs(np.asarray(c["y"])) < 0.5),
        "goto_pose_near_ball": lambda c: (np.asarray(c["x"]) <= 1.5) | (np.asarray(c["y_g"]) >= 1.0),
    }
    distance = lambda c: np.hypot(c["x_g"] - c["x"], c["y_g"] - c["y"])  # noqa: E731
    predictors = {"goto_pose_near_ball": distance, "approach_ball": distance}
    optimizer = GridOptimizer(points_per_dim=5)

    def feasible(plan, step):
        return has_valid_choice(plan, predictors, step, optimizer, np.random.default_rng(0), validity)

    return spec, LegAssertion(leg_spec, POSE + ("ball_x", "ball_y"), feasible), validity, predictors, optimizer


def test_leg_that_cannot_pass_gets_a_subgoal_before_it():
    spec, leg, validity, predictors, optimizer = nested_setup()
    one, _ = assert_subgoals(approach(2.0), validity, spec, leg.parameters)
    assert not leg.feasible(one, 0)  # one subgoal: no leg from x = 2 reaches the approach's region
    plan, asserted = assert_subgoals(approach(2.0), validity, spec, leg.parameters, leg=leg)
    assert asserted == (0,)
    assert [s.skill for s in plan.steps] == ["goto_pose_near_ball", "goto_pose_near_ball", "approach_ball"]
    first, second, app = plan.steps
    assert first.bound["x"] == 2.0 and first.free["x_g"] == "subgoal0_1.x"  # from the start to the new subgoal ...
    assert second.free["x"] == "subgoal0_1.x" and second.free["x_g"] == "subgoal0.x"  # ... on to the first ...
    assert app.free["x"] == "subgoal0.x" and first.bound["ball_x"] == second.bound["ball_x"] == 0.0  # ... and the ball
    choice = refine_step(plan, predictors, 0, "refined", optimizer, np.random.default_rng(0), {}, validity=validity)
    chosen = dict(zip(plan.free_names, choice.values))
    assert choice.relaxations == 0 and np.isfinite(choice.predicted_s).all()
    assert chosen["subgoal0_1.y"] >= 1.0 and chosen["subgoal0_1.x"] <= 1.5  # sideways, then clear to go on
    assert chosen["subgoal0.x"] < -0.5 and abs(chosen["subgoal0.y"]) < 0.5  # the approach succeeds from there


def test_leg_that_can_pass_gets_no_further_subgoal():
    spec, leg, validity, _, _ = nested_setup()
    plan, asserted = assert_subgoals(approach(1.0), validity, spec, leg.parameters, leg=leg)  # x = 1: legs are clear
    assert asserted == (0,) and len(plan.steps) == 2 and "subgoal0_1.x" not in plan.free_names
