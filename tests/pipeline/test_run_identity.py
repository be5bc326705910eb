"""A run's code key: the code it executes, not the whole package."""

from __future__ import annotations

import pytest

from hri_pipeline.pipeline import code_fingerprint
from hri_pipeline.pipeline.run_identity import config_key, identity_tags, run_code_key
from tests.conftest import compose_config

SOCCER = ["robot=pioneer", "scenario=soccer_approach_dribble"]


@pytest.fixture
def edited(monkeypatch):
    """``edited(module)``: pretend ``module``'s source was edited (its hash changes, no other)."""
    real = code_fingerprint.source_hash

    def edit(module: str) -> None:
        monkeypatch.setattr(code_fingerprint, "source_hash", lambda name: "edited" + real(name)[6:] if name == module else real(name))

    return edit


@pytest.mark.parametrize("module, changes", [
    ("hri_pipeline.skills.pose_control", True),   # the soccer robot's controller (a config target's import)
    ("hri_pipeline.pipeline.oracle", True),       # the execution scenario's handler imports it
    ("hri_pipeline.pipeline.runner", True),       # the entry point's
    ("hri_pipeline.sim.arm", False),              # the PowerCube's world: never imported by a soccer run
    ("hri_pipeline.skills.manipulation", False),  # the B21's arm skills
])
def test_a_runs_code_key_changes_with_the_code_it_runs_and_only_with_it(edited, module, changes):
    cfg = compose_config(SOCCER)
    before = run_code_key(cfg)
    edited(module)
    assert (run_code_key(cfg) != before) is changes


def test_where_and_how_a_run_runs_is_not_its_code():
    """Results do not depend on the executor or the worker count: neither key does."""
    local, ray = compose_config(SOCCER), compose_config([*SOCCER, "executor=ray", "workers=3"])
    assert identity_tags(local) == identity_tags(ray)


def test_another_scenario_kind_runs_other_code(edited):
    """An action-models run never imports the oracle; an execution run does."""
    models, soccer = compose_config(["robot=pioneer", "scenario=action_models"]), compose_config(SOCCER)
    before = run_code_key(models), run_code_key(soccer)
    edited("hri_pipeline.pipeline.oracle")
    assert run_code_key(models) == before[0] and run_code_key(soccer) != before[1]
    assert config_key(models) != config_key(soccer)
