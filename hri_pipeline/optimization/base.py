"""Shared parts of all optimizers: bounds, results, the evaluation wrapper, a base class.

An objective maps a batch of parameter vectors ``X`` of shape ``(n, d)`` to costs of shape
``(n,)``. ``INVALID`` (``+inf``) marks points the action models reject (paper, Section V);
NaN or ``-inf`` means a broken model and raises ``ValueError``.

Every optimizer searches the unit cube of the *free* parameters (those with non-zero
width); :class:`EvaluationTracker` maps unit points to parameter space, fills in the fixed
parameters, counts evaluations and keeps the best valid point ever evaluated, so each
optimizer returns the best point it saw whatever its own bookkeeping does.
"""

from __future__ import annotations

import inspect
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np

INVALID: float = float(np.inf)
"""Objective value of a point that the action models flag as INVALID."""

Objective = Callable[[np.ndarray], np.ndarray]
"""Vectorised cost: ``objective(X) -> costs`` with ``X.shape == (n, d)``, costs ``(n,)``."""


@dataclass(frozen=True, eq=False)
class Bounds:
    """Box bounds of the free parameters; ``low == high`` fixes a parameter."""

    low: np.ndarray
    high: np.ndarray
    names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        low = np.array(self.low, dtype=float).reshape(-1)
        high = np.array(self.high, dtype=float).reshape(-1)
        names = tuple(str(n) for n in self.names) or tuple(f"x{i}" for i in range(low.size))
        if low.size != high.size or len(names) != low.size:
            raise ValueError(
                f"Bounds: lengths differ: low {low.size}, high {high.size}, names {len(names)} "
                f"({', '.join(names)})"
            )
        if len(set(names)) != len(names):
            raise ValueError(f"Bounds: duplicate parameter names in {names}")
        for name, lo, hi in zip(names, low, high):
            if not (np.isfinite(lo) and np.isfinite(hi)):
                raise ValueError(f"Bounds: parameter '{name}' has a non-finite bound [{lo}, {hi}]")
            if lo > hi:
                raise ValueError(f"Bounds: parameter '{name}' has inverted bounds: low {lo} > high {hi}")
        low.setflags(write=False)
        high.setflags(write=False)
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        object.__setattr__(self, "names", names)

    @classmethod
    def from_mapping(cls, ranges: Mapping[str, Sequence[float]]) -> Bounds:
        """Build from ``{name: (low, high)}`` (insertion order is the parameter order)."""
        pairs = [tuple(r) for r in ranges.values()]
        for name, pair in zip(ranges, pairs):
            if len(pair) != 2:
                raise ValueError(f"Bounds: parameter '{name}' needs (low, high), got {pair}")
        return cls(
            low=np.array([p[0] for p in pairs], dtype=float),
            high=np.array([p[1] for p in pairs], dtype=float),
            names=tuple(ranges),
        )

    @property
    def dim(self) -> int:
        """Number of parameters, fixed ones included."""
        return int(self.low.size)

    @property
    def width(self) -> np.ndarray:
        """``high - low`` per parameter."""
        return self.high - self.low

    @property
    def free(self) -> np.ndarray:
        """Boolean mask of the parameters with non-zero width."""
        return self.high > self.low

    @property
    def center(self) -> np.ndarray:
        """Midpoint of the box."""
        return 0.5 * (self.low + self.high)

    def contains(self, X: np.ndarray) -> np.ndarray:
        """Per row of ``X`` (or for one point): is it inside the box?"""
        X = np.asarray(X, dtype=float)
        return np.all((X >= self.low) & (X <= self.high), axis=-1)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Bounds):
            return NotImplemented
        return (
            self.names == other.names
            and np.array_equal(self.low, other.low)
            and np.array_equal(self.high, other.high)
        )

    def __hash__(self) -> int:
        return hash((self.names, self.low.tobytes(), self.high.tobytes()))


@dataclass(frozen=True)
class OptimizeResult:
    """Outcome of one minimisation; ``valid`` is False when no valid point was found."""

    x: np.ndarray
    fun: float
    n_evaluations: int
    n_iterations: int
    wall_time_s: float
    optimizer: str
    valid: bool
    names: tuple[str, ...] = field(default=())

    def as_dict(self) -> dict[str, float]:
        """``{parameter name: value}`` of the returned point."""
        return {name: float(v) for name, v in zip(self.names, self.x)}


@runtime_checkable
class Optimizer(Protocol):
    """Anything that minimises a vectorised objective over box bounds."""

    def minimize(
        self, objective: Objective, bounds: Bounds, rng: np.random.Generator
    ) -> OptimizeResult:
        """Return the best point found; seeded only by ``rng``."""
        ...


class EvaluationTracker:
    """Counts, checks and remembers evaluations of ``objective`` made by one optimizer.

    Points are given in the unit cube of the free parameters (``U.shape == (n, n_free)``).
    """

    def __init__(
        self,
        objective: Objective,
        bounds: Bounds,
        optimizer: str,
        invalid_penalty: float = 1e9,
    ) -> None:
        if not isinstance(bounds, Bounds):
            raise TypeError(f"{optimizer}: bounds must be a Bounds, got {type(bounds).__name__}")
        self.objective = objective
        self.bounds = bounds
        self.optimizer = optimizer
        self.invalid_penalty = float(invalid_penalty)
        self._free = np.flatnonzero(bounds.free)
        self._all_free = self._free.size == bounds.dim
        self._free_low = bounds.low[self._free]
        self._free_width = bounds.width[self._free]
        self.n_evaluations = 0
        self.best_fun = INVALID
        self.best_x: np.ndarray | None = None
        self._worst_valid = -np.inf
        self._start = time.perf_counter()

    @property
    def n_free(self) -> int:
        """Dimension of the search space (free parameters only)."""
        return int(self._free.size)

    def to_params(self, U: np.ndarray) -> np.ndarray:
        """Map unit-cube points of the free parameters to full parameter vectors."""
        U = np.atleast_2d(np.asarray(U, dtype=float))
        if U.ndim != 2 or U.shape[1] != self.n_free:
            raise ValueError(f"{self.optimizer}: expected points of shape (n, {self.n_free}), got {U.shape}")
        free = self._free_low + np.clip(U, 0.0, 1.0) * self._free_width
        b = self.bounds
        if self._all_free:
            X = free
        else:
            X = np.repeat(b.low[None, :], U.shape[0], axis=0)
            X[:, self._free] = free
        return np.clip(X, b.low, b.high)

    def __call__(self, U: np.ndarray) -> np.ndarray:
        """Costs of the unit-cube points ``U``; INVALID points are ``inf``."""
        X = self.to_params(U)
        n = X.shape[0]
        if n == 0:
            return np.empty(0)
        f = np.asarray(self.objective(X), dtype=float)
        if f.shape != (n,):
            raise ValueError(
                f"{self.optimizer}: objective returned shape {f.shape} for {n} points, expected ({n},)"
            )
        if not (f > -np.inf).all():  # NaN or -inf somewhere
            bad = X[np.flatnonzero(~(f > -np.inf))[0]]
            raise ValueError(
                f"{self.optimizer}: objective returned NaN or -inf (a broken model?) at "
                f"{dict(zip(self.bounds.names, bad.round(6).tolist()))}"
            )
        self.n_evaluations += n
        i = int(np.argmin(f))
        if f[i] < self.best_fun:  # never an INVALID point
            self.best_fun = float(f[i])
            self.best_x = X[i].copy()
        if f[i] < INVALID:  # some point is valid
            top = f.max()
            self._worst_valid = max(self._worst_valid, float(top if top < INVALID else f[np.isfinite(f)].max()))
        return f

    def penalty(self) -> float:
        """A finite cost above every valid cost seen so far (never decreases)."""
        if not np.isfinite(self._worst_valid):
            return self.invalid_penalty
        return max(self.invalid_penalty, 10.0 * abs(self._worst_valid) + 1.0)

    def penalized(self, U: np.ndarray) -> np.ndarray:
        """Costs of ``U`` with INVALID replaced by :meth:`penalty` (for DE, CMA-ES)."""
        f = self(U)
        return np.where(np.isfinite(f), f, self.penalty())

    def result(self, n_iterations: int) -> OptimizeResult:
        """The best valid point seen, or the box center with ``valid=False``."""
        found = self.best_x is not None
        x = self.best_x if found else self.bounds.center.copy()
        return OptimizeResult(
            x=x,
            fun=self.best_fun,
            n_evaluations=self.n_evaluations,
            n_iterations=int(n_iterations),
            wall_time_s=time.perf_counter() - self._start,
            optimizer=self.optimizer,
            valid=found,
            names=self.bounds.names,
        )


class StallCounter:
    """Counts iterations in which the best cost improved by less than ``tol``.

    Nothing counts as a stall before the first valid point: an optimizer keeps looking for
    one until its budget is spent.
    """

    def __init__(self, tol: float, patience: int) -> None:
        self.tol = tol
        self.patience = patience
        self._best = INVALID
        self.stalled = 0

    def update(self, best: float) -> bool:
        """Record this iteration's best; True when ``patience`` is exhausted."""
        improved = not np.isfinite(best) or not np.isfinite(self._best) or best < self._best - self.tol
        self.stalled = 0 if improved else self.stalled + 1
        self._best = min(self._best, best)
        return self.stalled >= self.patience


class BaseOptimizer(ABC):
    """Template for the optimizers: validates inputs, handles fixed-only problems.

    Subclasses implement :meth:`_search` over the unit cube of the free parameters and
    take only scalar constructor kwargs, stored as attributes of the same name.
    """

    name: ClassVar[str] = "base"
    invalid_penalty: float = 1e9

    def minimize(
        self, objective: Objective, bounds: Bounds, rng: np.random.Generator
    ) -> OptimizeResult:
        """Minimise ``objective`` over ``bounds``; the best valid point ever evaluated wins."""
        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"{self.name}: rng must be a numpy.random.Generator, got {type(rng).__name__}")
        tracker = EvaluationTracker(objective, bounds, self.name, self.invalid_penalty)
        if tracker.n_free == 0:
            tracker(np.empty((1, 0)))
            return tracker.result(n_iterations=0)
        n_iterations = self._search(tracker, rng)
        return tracker.result(n_iterations)

    @abstractmethod
    def _search(self, evaluate: EvaluationTracker, rng: np.random.Generator) -> int:
        """Search ``[0, 1]^evaluate.n_free`` through ``evaluate``; return the iteration count."""

    def get_params(self) -> dict[str, Any]:
        """Constructor kwargs as set (for logging and ``_target_`` configs)."""
        sig = inspect.signature(type(self).__init__)
        return {p: getattr(self, p) for p in sig.parameters if p != "self"}

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items())
        return f"{type(self).__name__}({args})"


def check_int(owner: str, name: str, value: int, minimum: int = 1) -> int:
    """Validate an integer constructor kwarg."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{owner}: {name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def check_float(
    owner: str, name: str, value: float, low: float = 0.0, high: float = np.inf
) -> float:
    """Validate a float constructor kwarg lies in ``[low, high]``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{owner}: {name} must be a number, got {value!r}") from None
    if not (low <= v <= high):
        raise ValueError(f"{owner}: {name} must be in [{low}, {high}], got {value!r}")
    return v
