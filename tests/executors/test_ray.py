"""executor=ray on a local Ray instance (2 CPUs): the same datasets as executor=local, and a
worker killed mid-chunk costs nothing but time."""

from __future__ import annotations

import os
import signal
import time

import pandas as pd
import psutil
import pytest

from hri_pipeline.executors import LocalExecutor, RayExecutor
from hri_pipeline.pipeline.collection import collect
from tests.pipeline.test_collection import SPEC

pytestmark = pytest.mark.ray

CHUNK_TASK = "ray::_indexed_chunk"


@pytest.fixture(scope="module")
def ray_executor():
    with RayExecutor(address="local", num_cpus=2) as executor:
        yield executor


def test_ray_collects_the_same_100_episodes_as_local(tmp_path, ray_executor):
    spec = SPEC.__class__(**{**SPEC.__dict__, "chunk_size": 10})
    local = collect(spec, "train", 100, tmp_path / "local", LocalExecutor(2), show_progress=False)
    ray = collect(spec, "train", 100, tmp_path / "ray", ray_executor, show_progress=False)
    assert ray["episode"].tolist() == list(range(100))
    pd.testing.assert_frame_equal(local, ray)


def _kill_a_busy_worker(timeout_s: float = 10.0) -> int:
    """SIGKILL one Ray worker process while it executes a collection chunk; its pid."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for process in psutil.process_iter(["cmdline"]):
            cmdline = process.info["cmdline"] or []
            if cmdline and cmdline[0].startswith(CHUNK_TASK):
                os.kill(process.pid, signal.SIGKILL)
                return process.pid
        time.sleep(0.05)
    raise AssertionError("no Ray worker was running a chunk")


def test_a_killed_worker_loses_no_episode(tmp_path, ray_executor):
    spec = SPEC.__class__(**{**SPEC.__dict__, "chunk_size": 4})
    reference = collect(spec, "train", 40, tmp_path / "local", LocalExecutor(1), show_progress=False)
    killed: list[int] = []

    def kill_once(chunk: int) -> None:
        if not killed:
            killed.append(_kill_a_busy_worker())

    collected = []
    frame = collect(spec, "train", 40, tmp_path / "ray", ray_executor, show_progress=False,
                    on_chunk=lambda c: (collected.append(c), kill_once(c)))
    assert killed and (not psutil.pid_exists(killed[0]) or psutil.Process(killed[0]).status() == psutil.STATUS_ZOMBIE)
    assert sorted(collected) == list(range(10))  # every chunk arrived exactly once
    pd.testing.assert_frame_equal(frame, reference)


def _fails(x: int) -> int:
    raise ValueError(f"bad input {x}")


def test_a_task_error_reaches_the_caller_without_retries(ray_executor):
    with pytest.raises(ValueError, match="bad input 3"):
        list(ray_executor.map_unordered(_fails, [(3,)]))
