"""The pipeline runner: check the config, build the context, run the scenario's stages."""

from __future__ import annotations

import importlib
import sys
import tempfile
from pathlib import Path
from typing import Callable, Sequence

from omegaconf import DictConfig, OmegaConf

from hri_pipeline.pipeline.config_checks import check_config
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.context_builder import build_context, flatten
from hri_pipeline.pipeline.errors import ConfigError, PipelineError, TrackingStoreError
from hri_pipeline.pipeline.run_identity import identity_tags, key_params, sweep_tags
from hri_pipeline.pipeline.scenario_settings import load_scenario
from hri_pipeline.tracking import TrackingConfigError, TrackingUnavailableError

SCENARIO_HANDLERS = {
    "action_models": "hri_pipeline.pipeline.scenarios.action_models",
    "active_learning": "hri_pipeline.pipeline.scenarios.active_learning",
    "execution": "hri_pipeline.pipeline.scenarios.execution",
    "report": "hri_pipeline.pipeline.scenarios.report",
}


def scenario_handler(kind: str) -> Callable[[RunContext, Sequence[str]], None]:
    return importlib.import_module(SCENARIO_HANDLERS[kind]).run


def check_data_dir(path: str) -> None:
    """The chunk cache must be a writable directory (it is created if missing)."""
    try:
        Path(path).mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path):
            pass
    except OSError as error:
        raise ConfigError(f"data_dir={path} is not a writable directory: {error.strerror or error}") from error


def run(cfg: DictConfig) -> None:
    """Run one composed configuration; raises PipelineError subclasses for user errors."""
    check_config(cfg)
    scenario = load_scenario(OmegaConf.to_container(cfg.scenario, resolve=True))
    robot = str(cfg.robot.name)
    if scenario.robots is not None and robot not in scenario.robots:
        needed = " or ".join(f"robot={r}" for r in scenario.robots)
        raise ConfigError(f"scenario {scenario.name!r} needs {needed}, got robot={robot}")
    stages = list(cfg.stages if cfg.stages is not None else scenario.stages)
    unknown = [s for s in stages if s not in scenario.stages]
    if unknown:
        raise ConfigError(f"stages {unknown} are not stages of scenario {scenario.name!r}; it has {list(scenario.stages)}")
    check_data_dir(str(cfg.data_dir))
    try:
        ctx = build_context(cfg, scenario)
    except (KeyError, ValueError, TypeError) as error:
        raise ConfigError(f"invalid configuration: {error}") from error
    except TrackingConfigError as error:
        raise ConfigError(str(error)) from error
    except TrackingUnavailableError as error:
        raise TrackingStoreError(str(error)) from error
    handler = scenario_handler(scenario.kind)
    ctx.allow_training = "train" in stages
    stale = ctx.tracker.close_stale_runs()
    if stale:
        print(f"marked {len(stale)} run(s) of killed processes on this host as KILLED: {', '.join(stale)}", file=sys.stderr)
    identity = key_params(cfg)
    with ctx.executor, ctx.tracker.run(f"{ctx.robot}/{ctx.scenario}", tags={**identity, **identity_tags(cfg), **sweep_tags()}):
        ctx.tracker.log_params({**flatten(cfg), **identity})
        handler(ctx, stages)


def main(cfg: DictConfig) -> int:
    """Exit code for the CLI: 0 on success, the error's code (named on stderr) otherwise."""
    try:
        run(cfg)
    except PipelineError as error:
        print(f"error: {error}", file=sys.stderr)
        return error.exit_code
    return 0
