"""Bounds, OptimizeResult and the evaluation tracker."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hri_pipeline.optimization import INVALID, Bounds, EvaluationTracker


def test_bounds_converts_and_freezes() -> None:
    b = Bounds([0, -1], [1, 1], names=("phi", "v"))
    assert b.low.dtype == float and b.dim == 2 and b.names == ("phi", "v")
    np.testing.assert_array_equal(b.width, [1.0, 2.0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        b.low = np.zeros(2)  # type: ignore[misc]
    with pytest.raises(ValueError):
        b.low[0] = 5.0


def test_bounds_default_names_equality_and_mapping() -> None:
    b = Bounds([0.0, 0.0], [1.0, 2.0])
    assert b.names == ("x0", "x1")
    assert b == Bounds.from_mapping({"x0": (0, 1), "x1": (0, 2)})
    assert hash(b) == hash(Bounds([0.0, 0.0], [1.0, 2.0]))
    assert b != Bounds([0.0, 0.0], [1.0, 3.0])


@pytest.mark.parametrize(
    ("low", "high", "names", "match"),
    [
        ([0.0, 2.0], [1.0, 1.0], ("a", "v_g"), "'v_g'.*inverted"),
        ([0.0, np.nan], [1.0, 1.0], ("a", "phi"), "'phi'.*non-finite"),
        ([0.0, 0.0], [1.0, np.inf], ("a", "phi"), "'phi'.*non-finite"),
        ([0.0, 0.0], [1.0], ("a", "b"), "lengths differ"),
        ([0.0, 0.0], [1.0, 1.0], ("a",), "lengths differ"),
        ([0.0, 0.0], [1.0, 1.0], ("a", "a"), "duplicate"),
    ],
)
def test_bounds_rejects_bad_input(low, high, names, match) -> None:
    with pytest.raises(ValueError, match=match):
        Bounds(low, high, names=names)


def test_bounds_from_mapping_rejects_non_pairs() -> None:
    with pytest.raises(ValueError, match="'phi'"):
        Bounds.from_mapping({"phi": (0.0, 1.0, 2.0)})


def test_tracker_counts_keeps_best_and_fills_fixed() -> None:
    b = Bounds([0.0, 5.0, -1.0], [2.0, 5.0, 1.0], names=("a", "fixed", "c"))
    seen = []

    def f(X: np.ndarray) -> np.ndarray:
        seen.append(X.copy())
        return np.where(X[:, 0] < 0.5, INVALID, X[:, 0] + X[:, 2])

    t = EvaluationTracker(f, b, "test")
    assert t.n_free == 2
    t(np.array([[0.0, 0.0], [1.0, 0.5]]))  # a=0 INVALID; a=2, c=0 -> 2
    t(np.array([[0.5, 0.0]]))  # a=1, c=-1 -> 0
    t(np.array([[1.0, 1.0]]))  # worse: best stays
    assert t.n_evaluations == 4
    np.testing.assert_allclose(seen[0], [[0.0, 5.0, -1.0], [2.0, 5.0, 0.0]])
    r = t.result(n_iterations=3)
    assert r.valid and r.fun == 0.0 and r.optimizer == "test" and r.n_iterations == 3
    np.testing.assert_allclose(r.x, [1.0, 5.0, -1.0])
    assert r.as_dict() == {"a": 1.0, "fixed": 5.0, "c": -1.0}


def test_tracker_penalty_exceeds_all_valid_costs() -> None:
    b = Bounds([0.0], [1.0])
    t = EvaluationTracker(lambda X: np.where(X[:, 0] > 0.5, INVALID, 1e12 * X[:, 0]), b, "test")
    p = t.penalized(np.array([[0.9], [0.4]]))
    assert np.all(np.isfinite(p)) and p[0] > p[1]


@pytest.mark.parametrize(
    ("objective", "match"),
    [
        (lambda X: np.full(X.shape[0], np.nan), "my_opt.*NaN"),
        (lambda X: np.full(X.shape[0], -np.inf), "my_opt.*-inf"),
        (lambda X: np.zeros((X.shape[0], 1)), "my_opt.*shape"),
        (lambda X: np.zeros(X.shape[0] + 1), "my_opt.*shape"),
    ],
)
def test_tracker_rejects_broken_objectives(objective, match) -> None:
    t = EvaluationTracker(objective, Bounds([0.0], [1.0]), "my_opt")
    with pytest.raises(ValueError, match=match):
        t(np.array([[0.5], [0.2]]))


def test_tracker_requires_bounds() -> None:
    with pytest.raises(TypeError, match="Bounds"):
        EvaluationTracker(lambda X: X[:, 0], [(0, 1)], "my_opt")  # type: ignore[arg-type]
