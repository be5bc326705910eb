"""Local worker processes through joblib (the default executor)."""

from __future__ import annotations

from typing import Any, Callable, Iterator, Sequence

from joblib import Parallel, delayed

from hri_pipeline.executors.base import Executor


class LocalExecutor(Executor):
    """``workers`` joblib processes on this machine (one: in this process)."""

    def __init__(self, workers: int = 1) -> None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
        self.workers = workers

    def map_unordered(self, fn: Callable[..., Any], calls: Sequence[tuple]) -> Iterator[Any]:
        if not calls:
            return iter(())
        parallel = Parallel(n_jobs=min(self.workers, len(calls)), return_as="generator_unordered")
        return parallel(delayed(fn)(*args) for args in calls)

    def __repr__(self) -> str:
        return f"LocalExecutor(workers={self.workers})"
