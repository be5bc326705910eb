"""Random task contexts: per-parameter distributions declared in config.

A sampler spec maps each skill parameter to a distribution::

    x: {low: -4.5, high: 4.5}        # uniform
    v: {value: 0.0}                  # fixed
    phi_g: {low: -3.1416, high: 3.1416}
    x_g: {like: x}                   # same distribution as another parameter
    cup1.x: {plus: table_a.x, low: -0.3, high: 0.3}   # another value plus a uniform offset

Episode ``i`` of split ``s`` draws its parameters and its execution noise from one generator
seeded by ``(seed, split, i)``, so the dataset does not depend on how episodes are spread over
worker processes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

SPLITS = {"train": 0, "test": 1, "eval": 2}
DISTRIBUTION_KEYS = frozenset({"low", "high", "value", "like", "plus"})
"""The keys of one parameter's distribution."""


@dataclass(frozen=True)
class Distribution:
    """Uniform on [low, high] (``low == high``: a fixed value), plus the value of ``plus``."""

    name: str
    low: float
    high: float
    plus: str | None = None

    def __post_init__(self) -> None:
        if not (np.isfinite(self.low) and np.isfinite(self.high)):
            raise ValueError(f"sampler.{self.name}: bounds must be finite, got [{self.low}, {self.high}]")
        if self.low > self.high:
            raise ValueError(f"sampler.{self.name}: inverted bounds low={self.low} > high={self.high}")


def parse_sampler(spec: Mapping[str, Mapping[str, Any]], parameters: tuple[str, ...]) -> tuple[Distribution, ...]:
    """Build one distribution per skill parameter, in the skill's parameter order."""
    unknown = sorted(set(spec) - set(parameters))
    if unknown:
        raise KeyError(f"sampler names parameters the skill does not have: {unknown} (skill has {list(parameters)})")
    missing = [p for p in parameters if p not in spec]
    if missing:
        raise KeyError(f"sampler has no distribution for parameters {missing}")

    def resolve(name: str, seen: tuple[str, ...] = ()) -> Distribution:
        entry = spec[name]
        if not isinstance(entry, Mapping) or set(entry) - DISTRIBUTION_KEYS:
            raise KeyError(f"sampler.{name} must be a distribution with keys among {sorted(DISTRIBUTION_KEYS)}, got {entry!r}")
        if "like" in entry:
            other = str(entry["like"])
            if other in seen or other not in spec:
                raise KeyError(f"sampler.{name}.like refers to {other!r}, which is missing or circular")
            base = resolve(other, seen + (name,))
            return Distribution(name, base.low, base.high)
        plus = entry.get("plus")
        if plus is not None and (plus not in spec or plus == name):
            raise KeyError(f"sampler.{name}.plus refers to {plus!r}, which is not sampled")
        if "value" in entry:
            return Distribution(name, float(entry["value"]), float(entry["value"]), plus)
        if "low" not in entry or "high" not in entry:
            raise KeyError(f"sampler.{name} needs low/high, value or like; got {dict(entry)}")
        return Distribution(name, float(entry["low"]), float(entry["high"]), plus)

    return _dependency_order(tuple(resolve(p) for p in parameters))


def _dependency_order(distributions: tuple[Distribution, ...]) -> tuple[Distribution, ...]:
    """Parameters that others are relative to come first; a cycle is an error."""
    by_name = {d.name: d for d in distributions}
    ordered: list[Distribution] = []
    visiting: set[str] = set()

    def visit(d: Distribution) -> None:
        if d in ordered:
            return
        if d.name in visiting:
            raise KeyError(f"sampler.{d.name}: circular 'plus' references")
        visiting.add(d.name)
        if d.plus is not None:
            visit(by_name[d.plus])
        ordered.append(d)

    for d in distributions:
        visit(d)
    return tuple(ordered)


def episode_rng(seed: int, split: str, index: int) -> np.random.Generator:
    """The generator for one episode: its parameters and its execution noise."""
    return np.random.default_rng(np.random.SeedSequence([seed, SPLITS[split], index]))


def sample_parameters(distributions: tuple[Distribution, ...], rng: np.random.Generator) -> dict[str, float]:
    """One task context: a value per parameter."""
    values: dict[str, float] = {}
    for d in distributions:
        draw = float(rng.uniform(d.low, d.high)) if d.high > d.low else d.low
        values[d.name] = draw + (values[d.plus] if d.plus is not None else 0.0)
    return values
