"""Executing modes on the real PowerCube arm: same seed -> same result for any worker count."""

from dataclasses import replace

import numpy as np
import pandas as pd

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.pipeline.comparison import compare_modes
from hri_pipeline.pipeline.evaluation import EpisodeJob, ExecutionSetup, outcomes_table, run_parallel
from hri_pipeline.pipeline.execution import FirstDecision
from hri_pipeline.pipeline.modes import Mode
from hri_pipeline.pipeline.tasks import letter_plan


def profile_time(columns):
    """A stand-in duration model: per joint, distance at a cruise speed plus the time to brake
    from and accelerate to the waypoint velocities (both joints: the slower counts)."""
    out = []
    for j, (v, a) in enumerate(((0.9, 1.5), (1.2, 2.5)), start=1):
        dq = np.abs(np.asarray(columns[f"q{j}_g"]) - np.asarray(columns[f"q{j}"]))
        qd, qg = np.abs(np.asarray(columns[f"qd{j}"])), np.abs(np.asarray(columns[f"qd{j}_g"]))
        out.append(dq / v + (v - qd) ** 2 / (2 * a * v) + (v - qg) ** 2 / (2 * a * v))
    return np.maximum(*out)


SETUP = ExecutionSetup(
    world={"_target_": "hri_pipeline.sim.arm.PowerCubeArmWorld"},
    skills={"reach": {"_target_": "hri_pipeline.skills.reach.Reach"}},
    optimizer={"_target_": "hri_pipeline.optimization.genetic.GeneticOptimizer"},
    predictors={"reach": profile_time},
    modes={"baseline": Mode("baseline", "fixed", value=0.0), "refined": Mode("refined", "refined")},
    seed=3,
)
LETTERS = [
    letter_plan("L", [[0.0, 0.9], [0.0, 0.2], [0.0, -0.5], [0.8, -0.5]], [0.9, 1.2]),
    letter_plan("U", [[-0.6, 0.8], [-0.5, -0.4], [0.5, -0.4], [0.6, 0.8]], [0.9, 1.2]),
]


def jobs():
    out = []
    for i, plan in enumerate(LETTERS):
        out.append(EpisodeJob(i, plan, "baseline"))
        out.append(EpisodeJob(i, plan, "refined"))
    return out


def test_same_results_for_one_and_two_workers():
    one = outcomes_table(run_parallel(SETUP, jobs(), executor=LocalExecutor(1), label="t", show_progress=False, batch=1))
    two = outcomes_table(run_parallel(SETUP, jobs(), executor=LocalExecutor(2), label="t", show_progress=False, batch=1))
    pd.testing.assert_frame_equal(one.drop(columns="refine_wall_s"), two.drop(columns="refine_wall_s"))
    assert one["success"].all()
    steps = one.filter(like="_observed_j")  # every step's drives spent energy, summed per episode
    assert (steps.fillna(1.0).to_numpy() > 0).all() and np.allclose(steps.sum(axis=1), one["energy_j"])


def test_refined_waypoint_velocities_draw_faster_than_stopping():
    table = outcomes_table(run_parallel(SETUP, jobs(), executor=LocalExecutor(1), label="t", show_progress=False))
    comparison = compare_modes(table, "baseline", "refined", retry_penalty_s=5.0)
    assert comparison.n == comparison.n_paired == 2
    assert comparison.t_mode_s < comparison.t_baseline_s and comparison.improvement > 0
    baseline = table.loc[table["mode"] == "baseline"].filter(like="free.").to_numpy()
    assert (baseline[np.isfinite(baseline)] == 0.0).all()  # zero waypoint velocities
    refined = table[table["mode"] == "refined"]
    assert (refined.filter(like="free.").abs().to_numpy() > 0.05).any()


def flat(columns):
    """A duration model that rates every choice alike: the optimiser's pick is its draws'."""
    return np.ones(len(np.asarray(columns["q1"])))


def test_noise_streams_of_one_job_share_its_first_decision_and_replay_it_exactly():
    # in one batch the streams share the first decision (made once), in batches of one each
    # makes its own: the executions are the same, and so is the first step's choice on every
    # stream; on a flat model every choice is the optimiser's draws', and U's second step
    # refines v2 with the draws after the first decision's
    setup = replace(SETUP, predictors={"reach": flat})
    streams = [EpisodeJob(1, LETTERS[1], "refined", stream=s) for s in (0, 1, 2)]
    shared = run_parallel(setup, streams, executor=LocalExecutor(1), label="t", show_progress=False, batch=3)
    alone = run_parallel(setup, streams, executor=LocalExecutor(1), label="t", show_progress=False, batch=1)
    for (_, _, a), (_, _, b) in zip(shared, alone, strict=True):
        assert [s.parameters for s in a.steps] == [s.parameters for s in b.steps]
        assert [s.observed_s for s in a.steps] == [s.observed_s for s in b.steps]
    first = {name: v for name, v in shared[0][2].free_values.items() if name in LETTERS[1].steps[0].free.values()}
    assert first and all({n: o.free_values[n] for n in first} == first for _, _, o in shared)
    assert len({tuple(s.observed_s for s in o.steps) for _, _, o in shared}) == 3  # each stream its own noise


def test_a_first_decision_is_made_once_and_replayed_with_the_generator_state_after_it():
    calls = []

    def decide(rng):
        calls.append(1)
        return "plan", rng.random()

    memo = FirstDecision()
    a, b = (np.random.default_rng(5) for _ in range(2))
    made = memo.choose(a, lambda: decide(a))
    replayed = memo.choose(b, lambda: decide(b))
    assert replayed == made and len(calls) == 1
    assert a.random() == b.random()  # b continues where a's decision left its generator
