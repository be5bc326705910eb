"""Subgoal refinement on synthetic duration models: windows, shared free parameters, INVALID."""

import numpy as np
import pytest

from hri_pipeline.optimization import GeneticOptimizer, GridOptimizer
from hri_pipeline.pipeline.refinement import AllChecks, ChainObjective, checks_by_skill, refine_step, window
from hri_pipeline.planning import FreeParameter, InstantiatedPlan, InstantiatedStep, StepParameter


def refine(plan, predictors, step, mode, optimizer, rng, fixed, validity=None):
    """refine_step over ``mode``'s window of a plan without asserted subgoals, with the
    checks of each step's skill."""
    steps = window(mode, step, (False,) * len(plan.steps))
    return refine_step(plan, predictors, step, steps, optimizer, rng, fixed, checks=checks_by_skill(plan, validity or {}))


def two_step_plan():
    """step 0 ends at angle a (free), step 1 starts there: like approach + dribble."""
    step0 = InstantiatedStep(0, "first", "first", ("p1", "p2"), (StepParameter("a_g", free="p2.a"),))
    step1 = InstantiatedStep(1, "second", "second", ("p2", "p3"), (StepParameter("a", free="p2.a"),))
    return InstantiatedPlan((step0, step1), (FreeParameter("p2.a", -3.0, 3.0),))


PREDICTORS = {
    "first": lambda c: 1.0 + np.abs(c["a_g"]),  # fastest to go straight (a = 0)
    "second": lambda c: 1.0 + 2.0 * np.abs(c["a"] - 2.0),  # wants to start at a = 2
}


def test_windows():
    plain = (False,) * 3
    assert window("greedy", 0, plain) == (0,)
    assert window("refined", 0, plain) == (0, 1)
    assert window("refined", 2, plain) == (2,)
    assert window("chain", 1, plain) == (1, 2)
    with pytest.raises(ValueError, match="mode"):
        window("lazy", 0, (False, False))


def test_an_asserted_leg_belongs_to_the_action_it_serves():
    """Plan leg, approach, dribble (the leg asserted): greedy at the leg also sums the
    approach, refined the dribble too; from the approach on, the windows are the plain ones."""
    roles = (True, False, False)
    assert window("greedy", 0, roles) == (0, 1)
    assert window("refined", 0, roles) == (0, 1, 2)
    assert window("refined", 1, roles) == (1, 2)
    assert window("greedy", 1, roles) == (1,)
    assert window("refined", 0, (True, True, False, False)) == (0, 1, 2, 3)


def test_chain_objective_sums_steps_sharing_the_free_parameter():
    objective = ChainObjective(two_step_plan(), PREDICTORS, (0, 1))
    np.testing.assert_allclose(objective(np.array([[0.0], [2.0]])), [1 + 1 + 4, 1 + 2 + 1])


@pytest.mark.parametrize("optimizer", [GeneticOptimizer(), GridOptimizer(points_per_dim=601)])
def test_refined_choice_beats_greedy_in_predicted_chain_cost(optimizer):
    plan = two_step_plan()
    rng = np.random.default_rng(0)
    greedy = refine(plan, PREDICTORS, 0, "greedy", optimizer, rng, fixed={})
    refined = refine(plan, PREDICTORS, 0, "refined", optimizer, rng, fixed={})
    assert greedy.values[0] == pytest.approx(0.0, abs=0.02)
    assert refined.values[0] == pytest.approx(2.0, abs=0.02)
    chain = ChainObjective(plan, PREDICTORS, (0, 1))
    assert chain(refined.values[None])[0] <= chain(greedy.values[None])[0]


def test_refined_never_predicts_worse_than_greedy_on_random_problems():
    rng = np.random.default_rng(1)
    for _ in range(10):
        target, slope = rng.uniform(-3, 3), rng.uniform(0.2, 3)
        predictors = {"first": PREDICTORS["first"], "second": lambda c, t=target, s=slope: 1 + s * np.abs(c["a"] - t)}
        plan = two_step_plan()
        chain = ChainObjective(plan, predictors, (0, 1))
        opt = GeneticOptimizer()
        greedy = refine(plan, predictors, 0, "greedy", opt, np.random.default_rng(2), fixed={})
        refined = refine(plan, predictors, 0, "refined", opt, np.random.default_rng(2), fixed={})
        assert chain(refined.values[None])[0] <= chain(greedy.values[None])[0] + 1e-6


def test_invalid_regions_are_avoided():
    plan = two_step_plan()
    validity = {"second": lambda c: c["a"] < 1.0}  # the failure model forbids starting at a >= 1
    refined = refine(plan, PREDICTORS, 0, "refined", GridOptimizer(points_per_dim=601), np.random.default_rng(0), {}, validity=validity)
    assert refined.values[0] < 1.0
    assert refined.values[0] == pytest.approx(1.0, abs=0.02)  # the best valid point is on the border


def test_pinned_subgoals_and_observed_start_are_respected():
    plan = two_step_plan()
    at_second = refine(plan, PREDICTORS, 1, "refined", GeneticOptimizer(), np.random.default_rng(0), fixed={"p2.a": -1.0})
    assert at_second.values[0] == pytest.approx(-1.0)
    assert at_second.predicted_s[0] == pytest.approx(1 + 2 * 3.0)


def test_missing_model_is_named():
    with pytest.raises(KeyError, match="second"):
        ChainObjective(two_step_plan(), {"first": PREDICTORS["first"]}, (0, 1))


def test_nan_from_a_model_is_an_error():
    predictors = {**PREDICTORS, "second": lambda c: np.full(len(c["a"]), np.nan)}
    with pytest.raises(ValueError, match="second"):
        ChainObjective(two_step_plan(), predictors, (0, 1))(np.zeros((3, 1)))


def test_greedy_choice_respects_the_next_steps_failure_model():
    """Greedy sums only the current step's duration but may not pick a subgoal from which the
    next step is predicted to fail."""
    plan = two_step_plan()
    validity = {"second": lambda c: c["a"] > 1.0}
    greedy = refine(plan, PREDICTORS, 0, "greedy", GridOptimizer(points_per_dim=601), np.random.default_rng(0), {}, validity=validity)
    assert greedy.values[0] == pytest.approx(1.0, abs=0.02)  # as straight as allowed


class _Relaxable:
    """A check that rejects every point until relaxed ``steps`` times."""

    def __init__(self, strict: int, accept) -> None:
        self.strict, self.accept = strict, accept

    def __call__(self, c):
        return np.zeros(len(c["a"]), dtype=bool) if self.strict else self.accept(c)

    def relaxed(self):
        return _Relaxable(self.strict - 1, self.accept) if self.strict else None


def test_refinement_relaxes_the_failure_checks_when_no_point_passes():
    plan = two_step_plan()
    grid = GridOptimizer(points_per_dim=601)
    validity = {"second": _Relaxable(2, lambda c: c["a"] < 1.0)}
    refined = refine(plan, PREDICTORS, 0, "refined", grid, np.random.default_rng(0), {}, validity=validity)
    assert refined.relaxations == 2 and refined.result.valid
    assert refined.values[0] == pytest.approx(1.0, abs=0.02)  # the best point the relaxed check accepts
    never = refine(plan, PREDICTORS, 0, "refined", grid, np.random.default_rng(0), {},
                        validity={"second": lambda c: np.zeros(len(c["a"]), dtype=bool)})
    assert never.relaxations == 0 and not never.valid and np.isinf(never.predicted_s).all()


class _Priced:
    """Accepts every point; a failure at ``a`` has probability |a| / 4 and costs 10 s."""

    def __call__(self, c):
        return np.ones(len(c["a"]), dtype=bool)

    def assess(self, c):
        return self(c), 10.0 * np.abs(c["a"]) / 4.0


def test_priced_failures_pull_the_choice_towards_safer_points_and_stay_out_of_durations():
    plan = two_step_plan()
    grid = GridOptimizer(points_per_dim=601)
    priced = refine(plan, PREDICTORS, 0, "refined", grid, np.random.default_rng(0), {}, validity={"second": _Priced()})
    # cost 1 + |a| + 1 + 2 |a - 2| + 2.5 |a|: the risk outweighs the second step's pull towards a = 2
    assert priced.values[0] == pytest.approx(0.0, abs=0.02)
    objective = ChainObjective(plan, PREDICTORS, (0, 1), checks=checks_by_skill(plan, {"second": _Priced()}))
    x = np.array([[2.0]])
    np.testing.assert_allclose(objective.per_step(x), [[3.0, 1.0]])  # durations only
    np.testing.assert_allclose(objective(x), [3.0 + 1.0 + 5.0])


def test_all_checks_pass_where_each_does_price_the_larger_risk_and_relax_together():
    plan = two_step_plan()
    grid = GridOptimizer(points_per_dim=601)
    both = AllChecks((_Priced(), _Relaxable(1, lambda c: c["a"] > 0.5)))
    ok, risk = both.assess({"a": np.array([0.0, 1.0, 2.0])})
    assert not ok.any()  # the strict check rejects everything ...
    np.testing.assert_allclose(risk, [0.0, 2.5, 5.0])  # ... the priced one's risk counts
    weaker = both.relaxed()
    assert weaker.relaxed() is None  # the priced check cannot be relaxed, the other only once
    assert weaker({"a": np.array([0.0, 1.0])}).tolist() == [False, True]
    refined = refine(plan, PREDICTORS, 0, "refined", grid, np.random.default_rng(0), {}, validity={"second": both})
    assert refined.relaxations == 1 and refined.values[0] == pytest.approx(0.5, abs=0.02)  # a > 0.5, least risk


def test_all_checks_ask_a_later_check_only_about_the_rows_the_earlier_ones_accepted():
    asked = []

    def positive(c):
        asked.append(c["a"].copy())
        return c["a"] > 0

    columns = {"a": np.array([-2.0, -1.0, 1.0, 2.0])}
    ok, risk = AllChecks((lambda c: np.abs(c["a"]) < 1.5, positive, _Priced())).assess(columns)
    assert ok.tolist() == [False, False, True, False]
    np.testing.assert_allclose(asked[0], [-1.0, 1.0])  # -2 and 2 were rejected by the first check
    assert risk[2] == pytest.approx(2.5)  # a row that passes carries the priced check's risk


def test_a_step_with_nothing_to_choose_reports_its_duration_model_whatever_the_checks():
    plan = InstantiatedPlan((InstantiatedStep(0, "second", "second", ("p2", "p3"), (StepParameter("a", value=0.0),)),), ())
    reject = {"second": lambda c: np.zeros(len(c["a"]), dtype=bool)}
    choice = refine(plan, PREDICTORS, 0, "refined", GridOptimizer(), np.random.default_rng(0), {}, validity=reject)
    np.testing.assert_allclose(choice.predicted_s, [5.0])  # 1 + 2 |0 - 2|, not INVALID


def _three_legs():
    """first -> second -> first -> second: two steps of each skill, chained by free angles."""
    names = ("p1.a", "p2.a", "p3.a")
    steps = (
        InstantiatedStep(0, "first", "first", ("p0", "p1"), (StepParameter("a_g", free="p1.a"),)),
        InstantiatedStep(1, "second", "second", ("p1", "p2"), (StepParameter("a", free="p1.a"),)),
        InstantiatedStep(2, "first", "first", ("p2", "p3"), (StepParameter("a_g", free="p2.a"),)),
        InstantiatedStep(3, "second", "second", ("p3", "p4"), (StepParameter("a", free="p3.a"),)),
    )
    return InstantiatedPlan(steps, tuple(FreeParameter(n, -3.0, 3.0) for n in names))


class _Counting:
    """A row-wise predictor or priced check that counts its calls."""

    def __init__(self, f, key):
        self.f, self.key, self.calls = f, key, 0

    def __call__(self, c):
        self.calls += 1
        return self.f(c[self.key])

    def assess(self, c):
        self.calls += 1
        return c[self.key] < 2.5, 0.1 * np.abs(c[self.key]) + 1e-3 / 3.0


def test_steps_of_one_skill_are_evaluated_in_one_call_with_the_values_of_one_call_per_step():
    plan = _three_legs()
    first, second = _Counting(lambda a: 1.0 + np.abs(a) / 3.0, "a_g"), _Counting(lambda a: 1.0 + 2.0 * np.abs(a - 2.0) / 7.0, "a")
    check = _Counting(None, "a")
    objective = ChainObjective(plan, {"first": first, "second": second}, (0, 1, 2, 3), checks=(None, check, None, check))
    X = np.random.default_rng(0).uniform(-3, 3, (50, 3))
    cost = objective(X)
    assert (first.calls, second.calls, check.calls) == (1, 1, 1)
    columns = plan.parameters_for_batch(X)  # the same sums, one step at a time in step order
    durations = np.column_stack([(first if k % 2 == 0 else second)(columns[k]) for k in range(4)])
    risk = np.zeros(len(X))
    ok = np.ones(len(X), dtype=bool)
    for k in (1, 3):
        passed, cost_s = check.assess(columns[k])
        ok &= passed
        risk += cost_s
    durations[~ok] = np.inf
    np.testing.assert_array_equal(cost, durations.sum(axis=1) + risk)
    assert np.isinf(cost).any() and np.isfinite(cost).any()


def test_refinement_with_a_forest_check_chooses_the_point_it_chose_before_the_hot_path_was_optimised():
    """A fixed chain with a priced random-forest check (margins, certainty, Laplace): the GA's
    choice, its cost and its number of evaluations, bit for bit as before the failure checks
    read compiled trees and the objective batched its steps (commit 97356ad)."""
    from sklearn.ensemble import RandomForestClassifier

    from hri_pipeline.features import RawFeatures
    from hri_pipeline.pipeline.failure_models import SuccessPredictor

    rng = np.random.default_rng(0)
    x = rng.uniform(-3, 3, (400, 1))
    fails = np.abs(x[:, 0] - 1.0) <= 0.6 + 0.3 * rng.standard_normal(400)  # around a = 1, with a noisy border
    forest = RandomForestClassifier(n_estimators=10, min_samples_leaf=3, random_state=0).fit(x, ~fails)
    check = SuccessPredictor(forest, RawFeatures(["a"]), 0.8, {"a": 0.1}, laplace=True, failure_cost_s=5.0)
    predictors = {"first": lambda c: 1.0 + np.abs(c["a_g"]) / 3.0, "second": lambda c: 1.0 + 2.0 * np.abs(c["a"] - 1.2) / 7.0}
    choice = refine_step(_three_legs(), predictors, 0, (0, 1, 2, 3), GeneticOptimizer(), np.random.default_rng(3), {},
                         checks=(None, check, None, check))
    assert choice.values.tolist() == [-0.34338309213698803, -2.2036570346273265e-08, 2.036720824416327]
    assert choice.result.fun == 4.923363438757116 and choice.result.n_evaluations == 9752


class _Rows:
    """A priced check that records how many rows it was asked about."""

    def __init__(self, key, limit):
        self.key, self.limit, self.rows = key, limit, []

    def assess(self, c):
        self.rows.append(len(c[self.key]))
        return c[self.key] < self.limit, 0.01 * np.abs(c[self.key])


def test_a_check_that_rejects_rows_runs_before_one_that_rejects_none_and_the_costs_stay_the_same():
    """After the first call (the given order) the rejecting check runs first, and the other is
    asked only about the rows it accepted; the costs are those of the given order, bit for bit."""
    plan = _three_legs()
    keeps_all, rejects = _Rows("a_g", 10.0), _Rows("a", 1.0)  # steps 0, 2 and steps 1, 3
    predictors = {"first": lambda c: 1.0 + np.abs(c["a_g"]), "second": lambda c: 2.0 + c["a"]}
    checks = (keeps_all, rejects, keeps_all, rejects)
    objective = ChainObjective(plan, predictors, (0, 1, 2, 3), checks=checks)
    X = np.random.default_rng(2).uniform(-3, 3, (40, 3))
    first, second = objective(X), objective(X)
    accepted = int(((X[:, 0] < 1.0) & (X[:, 2] < 1.0)).sum())  # steps 1 and 3 read p1.a and p3.a
    assert keeps_all.rows == [80, 2 * accepted] and rejects.rows == [80, 80]
    np.testing.assert_array_equal(second, first)
    np.testing.assert_array_equal(ChainObjective(plan, predictors, (0, 1, 2, 3), checks=checks)(X), first)
    assert np.isinf(first).any() and np.isfinite(first).any()
