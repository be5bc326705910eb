"""Feature spaces: task context + action parameters -> feature matrix.

A feature space is vectorised: it takes a mapping of parameter name -> 1-D array (a
DataFrame works) and returns an ``(n, k)`` float array whose columns are ``names``.
The optimiser calls it on thousands of candidate parameter vectors at once.
"""

from __future__ import annotations

from typing import Mapping, Protocol, Sequence, runtime_checkable

import numpy as np

Columns = Mapping[str, np.ndarray]


@runtime_checkable
class FeatureSpace(Protocol):
    """Maps parameter columns to a feature matrix with named columns."""

    names: tuple[str, ...]
    required_parameters: tuple[str, ...]

    def transform(self, columns: Columns) -> np.ndarray: ...


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Wrap angles to [-pi, pi)."""
    return (np.asarray(angle, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi


def gather(columns: Columns, names: Sequence[str], space: str) -> list[np.ndarray]:
    """The named columns as float arrays; a ``KeyError`` names the feature space and the gaps."""
    missing = [name for name in names if name not in columns]
    if missing:
        raise KeyError(f"feature space {space!r} needs parameters {missing}")
    return [np.asarray(columns[name], dtype=float) for name in names]


class RawFeatures:
    """The parameters themselves as features (a baseline feature space)."""

    def __init__(self, parameters: Sequence[str]) -> None:
        self.required_parameters = tuple(parameters)
        self.names = tuple(parameters)

    def transform(self, columns: Columns) -> np.ndarray:
        return np.column_stack(gather(columns, self.required_parameters, "raw"))
