"""The pipeline runner: check the config, build the context, run the scenario's stages."""

from __future__ import annotations

import importlib
import sys
from typing import Callable, Sequence

from omegaconf import DictConfig, OmegaConf

from hri_pipeline.pipeline.config_checks import check_config
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.context_builder import build_context, flatten
from hri_pipeline.pipeline.errors import ConfigError, PipelineError
from hri_pipeline.pipeline.scenario_settings import load_scenario

SCENARIO_HANDLERS = {
    "action_models": "hri_pipeline.pipeline.scenarios.action_models",
    "execution": "hri_pipeline.pipeline.scenarios.execution",
}


def scenario_handler(kind: str) -> Callable[[RunContext, Sequence[str]], None]:
    return importlib.import_module(SCENARIO_HANDLERS[kind]).run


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
    try:
        ctx = build_context(cfg, scenario)
    except (KeyError, ValueError, TypeError) as error:
        raise ConfigError(f"invalid configuration: {error}") from error
    handler = scenario_handler(scenario.kind)
    ctx.allow_training = "train" in stages
    with ctx.tracker.run(f"{ctx.robot}/{ctx.scenario}", tags={"robot": ctx.robot, "scenario": ctx.scenario}):
        ctx.tracker.log_params(flatten(cfg))
        handler(ctx, stages)


def main(cfg: DictConfig) -> int:
    """Exit code for the CLI: 0 on success, the error's code (named on stderr) otherwise."""
    try:
        run(cfg)
    except PipelineError as error:
        print(f"error: {error}", file=sys.stderr)
        return error.exit_code
    return 0
