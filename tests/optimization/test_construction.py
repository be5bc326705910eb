"""Constructor kwargs: validation, ``get_params``, ``_target_`` instantiation, grid limits."""

from __future__ import annotations

import numpy as np
import pytest

from hri_pipeline.optimization import OPTIMIZERS, Bounds, GeneticOptimizer, GridOptimizer

TARGETS = {
    "genetic": "hri_pipeline.optimization.genetic.GeneticOptimizer",
    "differential_evolution": "hri_pipeline.optimization.differential_evolution.DifferentialEvolutionOptimizer",
    "cmaes": "hri_pipeline.optimization.cmaes.CMAESOptimizer",
    "random_search": "hri_pipeline.optimization.random_search.RandomSearchOptimizer",
    "grid": "hri_pipeline.optimization.grid.GridOptimizer",
}


@pytest.mark.parametrize("name", sorted(OPTIMIZERS))
def test_params_are_scalars_and_roundtrip(name: str) -> None:
    opt = OPTIMIZERS[name]()
    params = opt.get_params()
    assert all(isinstance(v, (int, float, str)) for v in params.values())
    assert type(opt)(**params).get_params() == params
    assert name in repr(opt) or type(opt).__name__ in repr(opt)


@pytest.mark.parametrize("name", sorted(TARGETS))
def test_hydra_instantiate(name: str) -> None:
    hydra_utils = pytest.importorskip("hydra.utils")
    params = OPTIMIZERS[name]().get_params()
    opt = hydra_utils.instantiate({"_target_": TARGETS[name], **params})
    assert type(opt) is OPTIMIZERS[name] and opt.get_params() == params


@pytest.mark.parametrize(
    "kwargs",
    [{"population_size": 1}, {"n_elite": 40, "population_size": 40}, {"mutation_rate": 1.5}, {"patience": 0}],
)
def test_genetic_rejects_bad_kwargs(kwargs: dict) -> None:
    with pytest.raises(ValueError, match="GeneticOptimizer"):
        GeneticOptimizer(**kwargs)


def test_grid_refuses_too_many_points() -> None:
    opt = GridOptimizer(points_per_dim=21, max_points=10_000)
    with pytest.raises(ValueError, match=r"grid: 21\^4 = 194481 .*max_points=10000"):
        opt.minimize(lambda X: X.sum(axis=1), Bounds(np.zeros(4), np.ones(4)), np.random.default_rng(0))


def test_grid_is_exhaustive_and_batched() -> None:
    calls: list[int] = []

    def f(X: np.ndarray) -> np.ndarray:
        calls.append(X.shape[0])
        return np.abs(X[:, 0] - 0.25) + np.abs(X[:, 1] - 0.75)

    r = GridOptimizer(points_per_dim=5, batch_size=7).minimize(f, Bounds([0, 0], [1, 1]), np.random.default_rng(0))
    assert sum(calls) == 25 and max(calls) == 7 and r.n_iterations == len(calls)
    np.testing.assert_allclose(r.x, [0.25, 0.75])
    assert r.fun == 0.0


def test_package_does_not_import_heavy_or_foreign_modules() -> None:
    import subprocess
    import sys

    code = (
        "import sys, hri_pipeline.optimization as o;"
        "bad=[m for m in sys.modules if m.split('.')[0] in ('pybullet','mlflow','hydra','omegaconf','cma')"
        " or (m.startswith('hri_pipeline.') and not m.startswith('hri_pipeline.optimization'))];"
        "print(bad)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_genetic_single_population_and_islands_agree_on_sphere() -> None:
    b = Bounds(np.full(3, -3.0), np.full(3, 3.0))
    f = lambda X: np.sum((X - 0.5) ** 2, axis=1)  # noqa: E731
    for kwargs in ({"n_islands": 1}, {"n_islands": 3, "population_size": 60, "migration_interval": 5}):
        r = GeneticOptimizer(**kwargs).minimize(f, b, np.random.default_rng(3))
        assert r.fun < 1e-3, kwargs


def test_cmaes_reflection_maps_any_real_into_the_cube() -> None:
    from hri_pipeline.optimization.cmaes import reflect_into_unit

    y = np.array([-2.3, -0.2, 0.0, 0.4, 1.0, 1.3, 2.0, 7.9])
    np.testing.assert_allclose(reflect_into_unit(y), [0.3, 0.2, 0.0, 0.4, 1.0, 0.7, 0.0, 0.1], atol=1e-12)
