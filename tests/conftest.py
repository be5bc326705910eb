"""Shared fixtures: the repository's config directory and composition helper."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

REPO = Path(__file__).resolve().parents[1]
CONF = REPO / "conf"


def compose_config(overrides=()):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose(config_name="config", overrides=list(overrides))


@pytest.fixture
def tracking_overrides(tmp_path):
    """Overrides that keep MLflow, artifacts and chunk caches under pytest's tmp_path."""
    return [
        f"tracking.tracking_uri=sqlite:///{tmp_path / 'mlflow.db'}",
        f"tracking.artifact_root={tmp_path / 'mlartifacts'}",
        f"data_dir={tmp_path / 'data'}",
        "show_progress=false",
    ]


def subprocess_env(**extra: str) -> dict[str, str]:
    """This environment without the MLFLOW_TRACKING_URI that MLflow exports once a test in this
    process has set a URI (a child would otherwise log to that test's store)."""
    env = {k: v for k, v in os.environ.items() if k != "MLFLOW_TRACKING_URI"}
    return {**env, **extra}
