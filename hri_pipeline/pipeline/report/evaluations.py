"""The runs a report stands on: one per evaluation and seed. A finished MLflow run of the same
configuration and code (``run_identity``) is reused; otherwise the evaluation runs as a child
process, ``python -m hri_pipeline robot=... scenario=... seed=...``, logging to the same store."""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import HydraException
from omegaconf import DictConfig
from omegaconf.errors import OmegaConfBaseException

import hri_pipeline
from hri_pipeline.pipeline.errors import ConfigError, PipelineError
from hri_pipeline.pipeline.run_identity import identity_tags
from hri_pipeline.pipeline.scenario_settings import ReportEvaluation

CONF_DIR = Path(hri_pipeline.__file__).resolve().parent / "conf"
OWN_OVERRIDES = ("robot", "scenario", "seed", "stages")
"""Overrides of the report's own command line that an evaluation does not inherit."""


class EvaluationFailed(PipelineError):
    """An evaluation the report needs exited with an error (its own message is above)."""

    exit_code = 7


@dataclass(frozen=True)
class EvaluationRun:
    """The finished run of one evaluation for one seed."""

    evaluation: str
    seed: int
    run_id: str
    reused: bool
    metrics: Mapping[str, float]
    params: Mapping[str, str]
    wall_s: float = float("nan")
    """How long the run took (its MLflow start to end), whenever it ran."""


def inherited(overrides: Sequence[str]) -> list[str]:
    """The report's command-line overrides that every evaluation inherits (where results go,
    how they are computed: tracking, data_dir, workers, executor, searchpath, ...)."""
    def key(override: str) -> str:
        return override.lstrip("+~").split("=", 1)[0]

    return [o for o in overrides if not any(key(o) == k or key(o).startswith(f"{k}.") for k in OWN_OVERRIDES)]


def evaluation_overrides(evaluation: ReportEvaluation, seed: int, inherit: Sequence[str]) -> list[str]:
    return [f"robot={evaluation.robot}", f"scenario={evaluation.scenario}", f"seed={seed}", *inherit, *evaluation.overrides]


def compose_config(name: str, overrides: Sequence[str]) -> DictConfig:
    """The configuration ``python -m hri_pipeline <overrides>`` runs with (an override that
    does not apply is a ``ConfigError`` naming the evaluation)."""
    try:
        if GlobalHydra.instance().is_initialized():
            return compose(config_name="config", overrides=list(overrides))
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return compose(config_name="config", overrides=list(overrides))
    except (HydraException, OmegaConfBaseException) as error:
        raise ConfigError(f"report evaluation {name!r} ({' '.join(overrides)}): {error}") from error


def finished_run(tracker: Any, tags: Mapping[str, str]) -> Any | None:
    """The latest FINISHED top-level run carrying ``tags``, if any."""
    runs = [r for r in tracker.parent_runs(tags) if r.info.status == "FINISHED"]
    return runs[-1] if runs else None


def run_child(overrides: Sequence[str]) -> None:
    """Run one evaluation in a child process (its output shows as it runs)."""
    command = [sys.executable, "-m", "hri_pipeline", *overrides]
    print(f"report: running {' '.join(overrides)}", flush=True)
    code = subprocess.run(command, env={**os.environ, "PYTHONHASHSEED": "0"}).returncode
    if code:
        raise EvaluationFailed(f"the evaluation `python -m hri_pipeline {' '.join(overrides)}` exited with {code}")


def obtain(tracker: Any, name: str, evaluation: ReportEvaluation, seed: int, inherit: Sequence[str]) -> EvaluationRun:
    """The evaluation's finished run for ``seed``: reused if the store has one of this
    configuration and code, else run now."""
    overrides = evaluation_overrides(evaluation, seed, inherit)
    tags = identity_tags(compose_config(name, overrides))
    run = finished_run(tracker, tags)
    reused = run is not None
    if run is None:
        run_child(overrides)
        run = finished_run(tracker, tags)
        if run is None:
            raise EvaluationFailed(f"the evaluation `python -m hri_pipeline {' '.join(overrides)}` finished without a "
                                   f"run of its configuration and code in {tracker.tracking_uri}")
    wall_s = (run.info.end_time - run.info.start_time) / 1000.0 if run.info.end_time else float("nan")
    return EvaluationRun(name, seed, run.info.run_id, reused, dict(run.data.metrics), dict(run.data.params), wall_s)
