"""The kitchen room layouts in layouts/scenario/ and those layouts/random_layouts.py writes: each
joins through hydra.searchpath as an execution scenario with kitchen_two_cups' modes, and every
layout its sampler can draw (the corners of its table ranges) is one the path planner accepts."""

from __future__ import annotations

import itertools
import subprocess
import sys

import numpy as np
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

from hri_pipeline.pipeline.context_builder import build_context
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.execution_setup import build_tasks
from hri_pipeline.pipeline.scenario_settings import ExecutionScenario, load_scenario
from hri_pipeline.pipeline.tasks import flatten_belief
from tests.conftest import REPO, compose_config

LAYOUTS = REPO / "layouts"
NAMES = sorted(p.stem for p in (LAYOUTS / "scenario").glob("*.yaml"))


@pytest.fixture(scope="module")
def planner():
    return instantiate(compose_config(["robot=b21"]).robot.navigation, _convert_="all")


def test_there_are_layouts():
    assert "kitchen_two_cups_behind" in NAMES


@pytest.mark.parametrize("name", NAMES)
def test_layout_is_an_execution_scenario_the_planner_accepts(name, planner):
    check_layout_scenario(name, LAYOUTS, planner)


def test_random_layouts_are_execution_scenarios_the_planner_accepts(tmp_path, planner):
    subprocess.run([sys.executable, str(LAYOUTS / "random_layouts.py"), str(tmp_path), "--count", "8", "--seed", "20261228"],
                   check=True, capture_output=True)
    names = sorted(p.stem for p in (tmp_path / "scenario").glob("*.yaml"))
    assert names == [f"kitchen_two_cups_random{i}" for i in range(8)]
    for name in names:
        check_layout_scenario(name, tmp_path, planner)


def check_layout_scenario(name, searchpath, planner):
    cfg = compose_config(["robot=b21", f"scenario={name}", f"hydra.searchpath=[file://{searchpath}]"])
    scenario = load_scenario(OmegaConf.to_container(cfg.scenario, resolve=True))
    base = load_scenario(OmegaConf.to_container(compose_config(["robot=b21", "scenario=kitchen_two_cups"]).scenario, resolve=True))
    assert isinstance(scenario, ExecutionScenario) and scenario.name == name
    assert scenario.modes == base.modes and scenario.baseline == base.baseline and scenario.checks == base.checks

    example = flatten_belief(scenario.task.example_belief)
    planner.check_layout(np.array([[example[f"{t}.x"], example[f"{t}.y"]] for t in ("table_a", "table_b")]))
    sampler = flatten_belief(scenario.task.belief_sampler)
    ranges = [(sampler[f"{t}.{a}"]["low"], sampler[f"{t}.{a}"]["high"]) for t in ("table_a", "table_b") for a in ("x", "y")]
    for corner in itertools.product(*ranges):
        planner.check_layout(np.reshape(corner, (2, 2)))
    for t in ("table_a", "table_b"):  # the example lies within its ranges
        for a in ("x", "y"):
            assert sampler[f"{t}.{a}"]["low"] <= example[f"{t}.{a}"] <= sampler[f"{t}.{a}"]["high"]


def test_a_sampler_that_can_draw_tables_too_close_is_an_error_naming_the_episode(tmp_path):
    """Table b's left edge lands 0.7-1.1 m right of table a's: the episodes whose tables come
    closer than the planner's 1 m are refused before any runs, with the scenario and episode."""
    (tmp_path / "scenario").mkdir()
    (tmp_path / "scenario" / "kitchen_two_cups_close.yaml").write_text(
        "defaults:\n  - kitchen_two_cups\n  - _self_\nname: kitchen_two_cups_close\n"
        "task:\n  belief_sampler:\n    table_a: {x: {low: -1.6, high: -1.4}, y: {low: 1.4, high: 1.5}}\n"
        "    table_b: {x: {low: 0.8, high: 1.0}, y: {low: 1.4, high: 1.5}}\n")
    cfg = compose_config(["robot=b21", "scenario=kitchen_two_cups_close", f"hydra.searchpath=[file://{tmp_path}]",
                          "scenario.episodes=20"])
    scenario = load_scenario(OmegaConf.to_container(cfg.scenario, resolve=True))
    with pytest.raises(ConfigError, match=r"scenario 'kitchen_two_cups_close', episode \d+ .*table_a at .* and table_b at "
                                          r".* are 0\.\d\d m apart; navigation needs at least 1 m"):
        build_tasks(build_context(cfg, scenario), scenario)
