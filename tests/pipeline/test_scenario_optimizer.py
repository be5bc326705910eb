"""An execution scenario's optimizer_settings apply to the optimizer of the run, by name."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.execution_setup import scenario_optimizer

GENETIC = {"_target_": "hri_pipeline.optimization.genetic.GeneticOptimizer", "tol": 1e-6, "patience": 15}
CMAES = {"_target_": "hri_pipeline.optimization.cmaes.CMAESOptimizer", "sigma0": 0.3}


def optimizer(spec, settings):
    return scenario_optimizer(SimpleNamespace(optimizer=spec), SimpleNamespace(optimizer_settings=settings or {}))


def test_settings_of_the_runs_optimizer_are_applied():
    assert optimizer(GENETIC, {"genetic": {"tol": 0.01}, "cmaes": {"sigma0": 0.1}}) == {**GENETIC, "tol": 0.01}


def test_other_optimizers_and_scenarios_without_settings_are_unchanged():
    assert optimizer(CMAES, {"genetic": {"tol": 0.01}}) == CMAES
    assert optimizer(GENETIC, None) == GENETIC


def test_a_bad_setting_names_the_field():
    with pytest.raises(ConfigError, match="optimizer_settings.genetic"):
        optimizer(GENETIC, {"genetic": {"no_such_argument": 1}})
    with pytest.raises(ConfigError, match="optimizer_settings.genetic"):
        optimizer(GENETIC, {"genetic": {"tol": -1.0}})
    with pytest.raises(ConfigError, match="unknown optimizers .'genetc'."):
        optimizer(GENETIC, {"genetc": {"tol": 0.01}})
