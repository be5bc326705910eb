"""Ray tasks: a Ray instance started here, or a running cluster (the only module importing ray)."""

from __future__ import annotations

import logging
from collections import Counter
from typing import Any, Callable, Iterator, Sequence

from hri_pipeline.executors.base import Executor

_SCALARS = (bool, int, float, str, bytes, type(None))


class RayExecutor(Executor):
    """Each call is one Ray task (one CPU); a task whose worker dies is run again.

    ``address``: ``local`` starts a Ray instance in this process with ``num_cpus`` CPUs;
    ``auto`` or ``ray://host:10001`` joins a running cluster (every node needs this package
    installed). Inside a Ray job (e.g. a sweep job of Hydra's Ray launcher) the job's own
    connection is used. ``max_retries``: how often a task is re-run after its worker
    process died (a task that raises is not re-run: the error is the caller's).
    """

    def __init__(self, address: str = "local", num_cpus: int | None = None, max_retries: int = 3) -> None:
        if num_cpus is not None and (isinstance(num_cpus, bool) or not isinstance(num_cpus, int) or num_cpus < 1):
            raise ValueError(f"num_cpus must be an integer >= 1 or null, got {num_cpus!r}")
        if isinstance(max_retries, bool) or not isinstance(max_retries, int) or max_retries < 0:
            raise ValueError(f"max_retries must be an integer >= 0, got {max_retries!r}")
        if not address:
            raise ValueError("address must be 'local', 'auto' or a cluster address such as ray://host:10001")
        self.address = address
        self.num_cpus = num_cpus
        self.max_retries = max_retries
        self._connected_here = False

    def _connect(self) -> Any:
        import ray

        if not ray.is_initialized():
            options: dict[str, Any] = {"include_dashboard": False, "logging_level": logging.WARNING}
            if self.address == "local":
                ray.init(num_cpus=self.num_cpus, **options)
            else:
                ray.init(address=self.address, **options)
            self._connected_here = True
        return ray

    def map_unordered(self, fn: Callable[..., Any], calls: Sequence[tuple]) -> Iterator[Any]:
        if not calls:
            return iter(())
        ray = self._connect()
        task = ray.remote(num_cpus=1, max_retries=self.max_retries, retry_exceptions=False)(fn)
        args = _share_repeated_arguments(ray, calls)
        return _as_completed(ray, [task.remote(*a) for a in args])

    def close(self) -> None:
        if self._connected_here:
            import ray

            ray.shutdown()
            self._connected_here = False

    def __repr__(self) -> str:
        return f"RayExecutor(address={self.address!r}, num_cpus={self.num_cpus}, max_retries={self.max_retries})"


def _share_repeated_arguments(ray: Any, calls: Sequence[tuple]) -> list[tuple]:
    """Put an argument object that several calls share (e.g. an execution set-up with its
    models) into the object store once, instead of serialising it for every task."""
    uses = Counter(id(a) for args in calls for a in args if not isinstance(a, _SCALARS))
    refs: dict[int, Any] = {}

    def shared(a: Any) -> Any:
        if isinstance(a, _SCALARS) or uses[id(a)] < 2:
            return a
        if id(a) not in refs:
            refs[id(a)] = ray.put(a)
        return refs[id(a)]

    return [tuple(shared(a) for a in args) for args in calls]


def _as_completed(ray: Any, pending: list[Any]) -> Iterator[Any]:
    """Results in the order the tasks finish; unfinished tasks are cancelled if the consumer
    stops early (an error, an interrupt)."""
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])
    finally:
        for ref in pending:
            ray.cancel(ref)
