"""The pipeline runner: check the config, build the context, run the scenario's stages."""

from __future__ import annotations

import importlib
import sys
import tempfile
from pathlib import Path
from typing import Callable, Sequence

from omegaconf import DictConfig

from hri_pipeline.pipeline.config_checks import check_config
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.context_builder import build_context, flatten
from hri_pipeline.pipeline.errors import ConfigError, PipelineError, TrackingStoreError
from hri_pipeline.pipeline.run_identity import key_params, sweep_tags
from hri_pipeline.tracking import TrackingConfigError, TrackingUnavailableError

SCENARIO_KINDS = {
    "action_models": "hri_pipeline.pipeline.scenarios.action_models",
    "refinement": "hri_pipeline.pipeline.scenarios.refinement",
    "assertion": "hri_pipeline.pipeline.scenarios.assertion",
}


def scenario_handler(kind: str) -> Callable[[RunContext, Sequence[str]], None]:
    if kind not in SCENARIO_KINDS:
        raise ConfigError(f"scenario.kind={kind!r} is unknown; known kinds: {sorted(SCENARIO_KINDS)}")
    return importlib.import_module(SCENARIO_KINDS[kind]).run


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
    handler = scenario_handler(str(cfg.scenario.kind))
    stages = list(cfg.stages if cfg.stages is not None else cfg.scenario.stages)
    allowed = list(cfg.scenario.stages)
    unknown = [s for s in stages if s not in allowed]
    if unknown:
        raise ConfigError(f"stages {unknown} are not stages of scenario {cfg.scenario.name!r}; it has {allowed}")
    check_data_dir(str(cfg.data_dir))
    try:
        ctx = build_context(cfg)
    except (KeyError, ValueError, TypeError) as error:
        raise ConfigError(f"invalid configuration: {error}") from error
    except TrackingConfigError as error:
        raise ConfigError(str(error)) from error
    except TrackingUnavailableError as error:
        raise TrackingStoreError(str(error)) from error
    ctx.allow_training = "train" in stages
    stale = ctx.tracker.close_stale_runs()
    if stale:
        print(f"marked {len(stale)} run(s) of killed processes on this host as KILLED: {', '.join(stale)}", file=sys.stderr)
    identity = key_params(cfg)
    with ctx.executor, ctx.tracker.run(f"{ctx.robot}/{ctx.scenario}", tags={**identity, **sweep_tags()}):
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
