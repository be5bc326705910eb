"""Every optimizer against known optima, INVALID regions, broken objectives, fixed parameters."""

from __future__ import annotations

import numpy as np
import pytest

from hri_pipeline.optimization import Bounds, Optimizer

from .functions import (
    SHIFT,
    all_invalid,
    nan_somewhere,
    rosenbrock,
    sphere,
    sphere_with_invalid_half,
    steps_and_lines,
)


def box(d: int, low: float = -3.0, high: float = 3.0) -> Bounds:
    return Bounds(np.full(d, low), np.full(d, high))


def minimize(opt: Optimizer, objective, bounds: Bounds, seed: int = 0):
    r = opt.minimize(objective, bounds, np.random.default_rng(seed))
    assert bounds.contains(r.x), f"{r.optimizer} returned a point outside the bounds: {r.x}"
    assert r.n_evaluations > 0 and r.wall_time_s >= 0.0
    return r


def test_protocol(any_optimizer) -> None:
    assert isinstance(any_optimizer, Optimizer)


def test_shifted_sphere_2d(any_optimizer) -> None:
    r = minimize(any_optimizer, sphere, box(2))
    assert r.valid
    # Grid of 41 points over [-3, 3] has spacing 0.15: its best is within half a step.
    np.testing.assert_allclose(r.x, SHIFT[:2], atol=0.08)
    assert r.fun == pytest.approx(float(sphere(r.x[None])[0]))


def test_shifted_sphere_5d(stochastic) -> None:
    r = minimize(stochastic, sphere, box(5))
    assert r.fun < 1e-2
    np.testing.assert_allclose(r.x, SHIFT, atol=0.1)


def test_steps_and_lines_finds_the_flat_valley(stochastic) -> None:
    r = minimize(stochastic, steps_and_lines, box(3))
    assert r.fun == pytest.approx(0.6, abs=1e-3)
    assert np.all(np.abs(r.x - 0.5) <= 0.1 + 1e-3)


def test_rosenbrock_loosely(stochastic) -> None:
    r = minimize(stochastic, rosenbrock, box(2, -2.0, 2.0))
    assert r.fun < 0.05
    np.testing.assert_allclose(r.x, [1.0, 1.0], atol=0.25)


def test_constrained_optimum_on_the_invalid_border(any_optimizer) -> None:
    r = minimize(any_optimizer, sphere_with_invalid_half, box(2, -2.0, 2.0))
    assert r.valid and np.isfinite(r.fun)
    assert r.x.sum() <= 1.0  # the returned point is valid
    loose = any_optimizer.name == "random_search"
    assert r.fun == pytest.approx(0.5, abs=0.06 if loose else 0.02)
    np.testing.assert_allclose(r.x, [0.5, 0.5], atol=0.15 if loose else 0.1)


def test_mostly_invalid_box(stochastic) -> None:
    """Only a small corner is valid: it must still be found."""

    def corner(X: np.ndarray) -> np.ndarray:
        ok = (X[:, 0] > 2.5) & (X[:, 1] > 2.5)
        return np.where(ok, sphere(X), np.inf)

    r = minimize(stochastic, corner, box(2))
    assert r.valid and r.fun == pytest.approx(sphere(np.array([[2.5, 2.5]]))[0], abs=0.05)


def test_all_invalid_gives_invalid_result(any_optimizer) -> None:
    b = box(2)
    r = minimize(any_optimizer, all_invalid, b)
    assert not r.valid and r.fun == np.inf
    np.testing.assert_array_equal(r.x, b.center)


def test_nan_raises_naming_the_optimizer(any_optimizer) -> None:
    with pytest.raises(ValueError, match=f"{any_optimizer.name}.*NaN"):
        any_optimizer.minimize(nan_somewhere, box(2), np.random.default_rng(0))


def test_fixed_parameters_respected(any_optimizer) -> None:
    b = Bounds([-3.0, 1.5, -3.0], [3.0, 1.5, 3.0], names=("a", "fixed", "c"))
    seen_fixed: list[np.ndarray] = []

    def f(X: np.ndarray) -> np.ndarray:
        seen_fixed.append(X[:, 1])
        return (X[:, 0] - 0.7) ** 2 + (X[:, 2] + 1.3) ** 2 + X[:, 1]

    r = minimize(any_optimizer, f, b)
    assert np.all(np.concatenate(seen_fixed) == 1.5)
    assert r.x[1] == 1.5
    np.testing.assert_allclose(r.x[[0, 2]], [0.7, -1.3], atol=0.08)


def test_all_parameters_fixed(any_optimizer) -> None:
    b = Bounds([1.0, 2.0], [1.0, 2.0])
    r = minimize(any_optimizer, sphere, b)
    assert r.valid and r.n_evaluations == 1
    np.testing.assert_array_equal(r.x, [1.0, 2.0])


def test_one_free_parameter(any_optimizer) -> None:
    r = minimize(any_optimizer, lambda X: np.abs(X[:, 0] - 0.7), box(1))
    assert r.fun < 0.08


def test_same_seed_same_result(stochastic) -> None:
    a = minimize(stochastic, steps_and_lines, box(3), seed=7)
    b = minimize(stochastic, steps_and_lines, box(3), seed=7)
    np.testing.assert_array_equal(a.x, b.x)
    assert (a.fun, a.n_evaluations, a.n_iterations) == (b.fun, b.n_evaluations, b.n_iterations)


def test_global_numpy_rng_untouched(stochastic) -> None:
    state = np.random.get_state()[1].copy()
    minimize(stochastic, sphere, box(2))
    np.testing.assert_array_equal(np.random.get_state()[1], state)


def test_results_stay_within_tight_bounds(any_optimizer) -> None:
    """Unconstrained optimum far outside the box: the answer is its corner."""
    b = Bounds([0.1, -0.2], [0.3, 0.0])
    r = minimize(any_optimizer, lambda X: -X[:, 0] - X[:, 1], b)
    np.testing.assert_allclose(r.x, [0.3, 0.0], atol=0.01 if any_optimizer.name == "random_search" else 1e-3)


def test_rejects_non_generator_rng(any_optimizer) -> None:
    with pytest.raises(TypeError, match="Generator"):
        any_optimizer.minimize(sphere, box(2), 0)  # type: ignore[arg-type]
