"""The benchmarks' problem families build from the pipeline's current parts (a feature space
that grows a column must not break them unnoticed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.fixture()
def kitchen_family(monkeypatch):
    monkeypatch.syspath_prepend(str(BENCHMARKS))
    import kitchen_family

    return kitchen_family


def test_kitchen_family_objective_prices_stand_poses_and_rejects_unreachable_ones(kitchen_family):
    models = kitchen_family.KitchenModels.train(np.random.default_rng(0))
    objective, bounds = kitchen_family.kitchen_objective(models, kitchen_family.kitchen_plan(kitchen_family.belief(np.random.default_rng(1))))
    rng = np.random.default_rng(2)
    X = bounds.low + rng.random((200, len(bounds.low))) * (bounds.high - bounds.low)
    cost = objective(X)
    assert cost.shape == (200,)
    finite = np.isfinite(cost)
    assert finite.any() and not finite.all()  # some stand poses pass every check, some do not
    # eight steps of at least a second each (synthetic durations are >= 1 s)
    assert (cost[finite] >= 8.0).all()


@pytest.fixture()
def energy_levers(monkeypatch):
    monkeypatch.syspath_prepend(str(BENCHMARKS))
    import bench_energy_levers

    return bench_energy_levers


def test_a_stretched_plan_takes_longer_and_the_planner_is_restored_after(energy_levers):
    import hri_pipeline.skills.joint_trajectory as joint_trajectory

    original = joint_trajectory.min_sync_time_s
    plain = energy_levers.letter_reaches(3)
    with energy_levers.stretched(0.1):
        slower = energy_levers.letter_reaches(3)
    assert joint_trajectory.min_sync_time_s is original
    assert len(plain) == len(slower) == 3
    for a, b in zip(plain, slower):
        assert b["duration_s"] > a["duration_s"]
        assert b["energy_j"] < a["energy_j"]  # the bang-bang profile shed some of its peak speed
