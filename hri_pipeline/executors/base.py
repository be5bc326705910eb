"""The executor interface: run independent calls of one function, yield results as they finish."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, Callable, Iterator, Sequence


class Executor(ABC):
    """Runs ``fn(*args)`` for each argument tuple, in parallel, in any order.

    Callers must not depend on the order of results (each result says what it is, e.g. its
    chunk index); an executor may run a call again after a worker died, so ``fn`` must be a
    pure function of its arguments. Use as a context manager to release workers at the end.
    """

    @abstractmethod
    def map_unordered(self, fn: Callable[..., Any], calls: Sequence[tuple]) -> Iterator[Any]:
        """Yield ``fn(*args)`` for every ``args`` in ``calls`` as each finishes."""

    def close(self) -> None:
        """Release the workers (a no-op unless the executor started any)."""

    def __enter__(self) -> "Executor":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
