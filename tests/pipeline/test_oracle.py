"""The oracle: a grid searched on independent noise, its choice executed on the episode's own."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.optimization import GridOptimizer
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.evaluation import EpisodeJob, ExecutionSetup, outcomes_table, run_parallel
from hri_pipeline.pipeline.execution import ChainOutcome, StepRecord
from hri_pipeline.pipeline.modes import Mode
from hri_pipeline.pipeline.oracle import (
    ORACLE_MODE, admitted_points, as_unrelaxed_as_own, chosen_jobs, confirm_jobs, confirmed, grid_jobs, oracle_mode,
    own_choice_jobs,
)
from hri_pipeline.pipeline.tasks import EpisodeTask

from .test_evaluation import LETTERS, SETUP
from .test_modes import RiskGrowsWithHeading, approach_then_dribble

TASKS = [EpisodeTask(i, plan) for i, plan in enumerate(LETTERS)]


def outcome(success: bool, duration_s: float, relaxations: int = 0) -> ChainOutcome:
    step = StepRecord(0, "reach", duration_s, duration_s, success, "" if success else "timeout", 0.0, {}, relaxations)
    return ChainOutcome(ORACLE_MODE, (step,), {}, (None,))


def test_grid_pins_every_point_on_every_selection_stream_but_the_episodes_own():
    jobs = grid_jobs(TASKS, 3, streams=2)
    # L has one free waypoint velocity, U two: 3 + 9 points, each on streams 1 and 2
    assert len(jobs) == 2 * (3 + 3 * 3)
    assert {j.stream for j in jobs} == {1, 2}
    for task in TASKS:
        low, high = task.plan.bounds
        points = {tuple(j.pinned.values()) for j in jobs if j.episode == task.episode}
        assert len(points) == 3 ** len(task.plan.free_names)
        assert all(np.all(low <= p) and np.all(np.asarray(p) <= high) for p in points)


def test_a_grid_too_large_to_lay_out_is_a_config_error_naming_its_size():
    many = [EpisodeTask(i, LETTERS[1]) for i in range(3)]  # U: two free parameters
    with pytest.raises(ConfigError, match=r"scenario\.oracle: its grid would execute 6e\+06 times .* 3 episodes x 2 streams"):
        grid_jobs(many, 1000, streams=2)


def test_choice_prefers_the_point_that_always_succeeds_then_the_fastest_on_average():
    task = TASKS[0]
    name = task.plan.free_names[0]
    grid = [EpisodeJob(0, task.plan, ORACLE_MODE, {name: v}, stream=s) for v in (-1.0, 0.0, 1.0) for s in (1, 2)]
    results = [(0, ORACLE_MODE, o) for o in (
        outcome(True, 2.0), outcome(False, 1.0),   # -1: fastest once, but failed once
        outcome(True, 3.0), outcome(True, 3.4),    # 0: always succeeds, mean 3.2
        outcome(True, 2.9), outcome(True, 3.3),    # 1: always succeeds, mean 3.1
    )]
    (chosen,) = chosen_jobs([task], grid, results)
    assert chosen.pinned == {name: 1.0}
    assert chosen.stream == 0 and chosen.episode == 0


def arm_oracle() -> tuple[ExecutionSetup, list[EpisodeJob]]:
    """The letters' setup with an oracle mode, and the oracle's choice from a 3-point grid."""
    setup = replace(SETUP, modes={**SETUP.modes, ORACLE_MODE: oracle_mode(SETUP.modes["refined"])})
    grid = grid_jobs(TASKS, 3, streams=2)
    return setup, chosen_jobs(TASKS, grid, run_parallel(setup, grid, LocalExecutor(1), "grid", False))


def test_the_oracle_choice_on_the_arm_is_faster_than_stopping_at_every_waypoint():
    setup, chosen = arm_oracle()
    oracle = run_parallel(setup, chosen, LocalExecutor(1), "oracle", False)
    stopping = run_parallel(setup, [EpisodeJob(t.episode, t.plan, "baseline") for t in TASKS], LocalExecutor(1), "b", False)
    for (_, _, o), (_, _, b) in zip(oracle, stopping, strict=True):
        assert o.success and b.success
        assert o.duration_s < 0.95 * b.duration_s
    again = run_parallel(setup, chosen, LocalExecutor(2), "oracle", False, batch=1)
    assert [o.duration_s for _, _, o in again] == [o.duration_s for _, _, o in oracle]


def test_the_oracle_within_the_policy_keeps_the_points_the_modes_checks_and_risk_bound_admit():
    task = EpisodeTask(0, approach_then_dribble())  # b.phi in [-1.5, 1.5]; a failure costs |b.phi| s
    points = [{"b.phi": v} for v in (-1.5, -0.75, 0.0, 0.75, 1.5)]
    predictors = {"approach_ball": lambda c: np.ones(len(c["x"])), "dribble_ball": lambda c: np.zeros(len(c["x"]))}

    def admitted(mode: Mode) -> list[float]:
        mask = admitted_points(task, points, mode, predictors, GridOptimizer(points_per_dim=5), np.random.default_rng(0))
        return [p["b.phi"] for p, ok in zip(points, mask) if ok]

    risky = {"approach_ball": RiskGrowsWithHeading()}
    assert admitted(Mode("r", "refined", risky)) == [-1.5, -0.75, 0.0, 0.75, 1.5]  # risk is priced, not bounded
    # greedy's choice is the safest heading (risk 0): within 0.8 s of it lie |b.phi| <= 0.8
    assert admitted(Mode("r", "refined", risky, risk_over_greedy_s=0.8)) == [-0.75, 0.0, 0.75]
    assert admitted(Mode("r", "refined", risky, risk_over_greedy_s=0.0)) == [0.0]
    only_left = {"approach_ball": lambda c: np.asarray(c["phi_g"]) < 0.5}
    assert admitted(Mode("r", "refined", only_left)) == [-1.5, -0.75, 0.0]  # it asserts no subgoal while one passes
    never = {"approach_ball": lambda c: np.zeros(len(c["x"]), dtype=bool)}
    assert admitted(Mode("r", "refined", never)) == [-1.5, -0.75, 0.0, 0.75, 1.5]  # a subgoal before every point
    assert admitted(Mode("r", "refined")) == [-1.5, -0.75, 0.0, 0.75, 1.5]


def test_the_modes_own_choice_is_pinned_on_every_selection_stream_unless_it_chose_nothing():
    tasks = [EpisodeTask(e, approach_then_dribble()) for e in (3, 4)]
    table = pd.DataFrame({"episode": [3, 3, 4, 4], "mode": ["greedy", "refined", "greedy", "refined"],
                          "free.b.phi": [0.0, 0.75, 0.1, np.nan]})
    jobs = own_choice_jobs(tasks, table, "refined", streams=2)
    assert [(j.episode, j.mode, dict(j.pinned), j.stream) for j in jobs] == [
        (3, ORACLE_MODE, {"b.phi": 0.75}, 1), (3, ORACLE_MODE, {"b.phi": 0.75}, 2)]  # episode 4: no valid choice


def test_the_oracle_within_the_policy_drops_points_whose_first_decision_relaxed_more_than_the_modes_own():
    task = TASKS[0]
    name = task.plan.free_names[0]
    grid = [EpisodeJob(e, task.plan, ORACLE_MODE, {name: v}, stream=1) for e in (0, 1) for v in (-1.0, 1.0)]
    # later decisions relax on their own noise; only the first step's decision counts
    late = ChainOutcome(ORACLE_MODE, (outcome(True, 1.0).steps[0], replace(outcome(True, 1.0).steps[0], step=1, relaxations=3)),
                        {}, (None, None))
    results = [(0, ORACLE_MODE, o) for o in (outcome(True, 1.0, 0), outcome(True, 0.5, 2),   # episode 0
                                             outcome(True, 1.0, 1), late)]                     # episode 1
    table = outcomes_table([(0, "refined", outcome(True, 2.0, 0)), (1, "refined", outcome(True, 2.0, 1))])
    assert table["first_relaxations"].tolist() == [0, 1]
    # episode 0: the mode passed unrelaxed, so the faster point that needed 2 relaxations is out
    assert as_unrelaxed_as_own(grid, results, table, "refined") == [True, False, True, True]


def test_the_confirmation_runs_the_oracles_point_and_each_mode_as_it_decides_on_streams_it_was_not_chosen_on():
    name = TASKS[0].plan.free_names[0]
    chosen = [EpisodeJob(t.episode, t.plan, ORACLE_MODE, {name: 0.5}) for t in TASKS]
    jobs = confirm_jobs(TASKS, chosen, ("baseline", "refined"), range(3, 5))
    assert len(jobs) == len(TASKS) * 2 * 3
    for who, job in jobs:
        assert job.stream in (3, 4)
        if who == ORACLE_MODE:
            assert job.mode == ORACLE_MODE and job.pinned == {name: 0.5}
        else:
            assert job.mode == who and job.pinned is None  # the mode decides for itself
    assert {(job.episode, who, job.stream) for who, job in jobs} == {
        (t.episode, who, s) for t in TASKS for who in (ORACLE_MODE, "baseline", "refined") for s in (3, 4)}


def test_the_confirmation_charges_a_failure_its_time_plus_the_retry_penalty():
    task = TASKS[0]
    jobs = [(who, EpisodeJob(0, task.plan, who, stream=s)) for who in (ORACLE_MODE, "baseline") for s in (3, 4)]
    results = [(0, ORACLE_MODE, o) for o in (outcome(True, 2.0), outcome(False, 1.0),   # fast, but fails once
                                             outcome(True, 3.0), outcome(True, 3.4))]
    table = confirmed(jobs, results, retry_penalty_s=10.0).set_index("who")
    assert table.loc[ORACLE_MODE, "executions"] == 2
    assert table.loc[ORACLE_MODE, "success_rate"] == 0.5
    assert table.loc[ORACLE_MODE, "mean_successful_s"] == 2.0
    assert table.loc[ORACLE_MODE, "mean_cost_s"] == (2.0 + 11.0) / 2
    assert table.loc["baseline", "success_rate"] == 1.0 and table.loc["baseline", "mean_cost_s"] == 3.2


def test_the_oracles_choice_on_the_arm_stays_faster_than_stopping_at_every_waypoint_on_other_noise():
    setup, chosen = arm_oracle()
    jobs = confirm_jobs(TASKS, chosen, ("baseline",), range(3, 6))
    table = confirmed(jobs, run_parallel(setup, [job for _, job in jobs], LocalExecutor(1), "confirm", False), 5.0)
    cost = table.pivot(index="episode", columns="who", values="mean_cost_s")
    assert (table["success_rate"] == 1.0).all()
    assert (cost[ORACLE_MODE] < 0.95 * cost["baseline"]).all()
