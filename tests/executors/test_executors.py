"""Executor construction and the local executor's contract."""

import pytest

from hri_pipeline.executors import LocalExecutor, RayExecutor


def _square(x: int) -> int:
    return x * x


@pytest.mark.parametrize("workers", [1, 2])
def test_local_executor_returns_every_result_once(workers):
    results = LocalExecutor(workers).map_unordered(_square, [(i,) for i in range(7)])
    assert sorted(results) == [i * i for i in range(7)]


def test_no_calls_no_results():
    assert list(LocalExecutor(2).map_unordered(_square, [])) == []


@pytest.mark.parametrize("kwargs,message", [
    ({"num_cpus": 0}, "num_cpus must be an integer >= 1"),
    ({"max_retries": -1}, "max_retries must be an integer >= 0"),
    ({"address": ""}, "address must be"),
])
def test_bad_ray_settings_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        RayExecutor(**kwargs)


@pytest.mark.parametrize("workers", [0, 1.5, True])
def test_bad_worker_counts_are_named(workers):
    with pytest.raises(ValueError, match="workers must be an integer >= 1"):
        LocalExecutor(workers)
