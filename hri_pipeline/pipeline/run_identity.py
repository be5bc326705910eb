"""What identifies a run in MLflow: its key params (robot, scenario, learner, optimizer, seed,
...) as short params and tags, and, in a ``--multirun``, the sweep it belongs to."""

from __future__ import annotations

import json
from typing import Any

from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

KEY_GROUPS = ("learner", "classifier", "optimizer", "executor")
SWEEP_TAG = "hri.sweep"
SWEEP_JOB_TAG = "hri.sweep_job"
OVERRIDES_TAG = "hri.overrides"


def key_params(cfg: DictConfig) -> dict[str, str]:
    """Short names of the run's components: the config group's choice (``learner=model_tree``)
    when run by Hydra, else the class the group builds."""
    choices = dict(HydraConfig.get().runtime.choices) if HydraConfig.initialized() else {}
    params = {"robot": str(cfg.robot.name), "scenario": str(cfg.scenario.name), "seed": str(cfg.seed)}
    for group in KEY_GROUPS:
        node: Any = cfg.get(group)
        if node is not None:
            params[group] = str(choices.get(group) or str(node.get("_target_", "")).rsplit(".", 1)[-1])
    return params


def sweep_tags() -> dict[str, str]:
    """The run's overrides; in a ``--multirun`` also the sweep (its output directory, shared by
    all its jobs) and the job's number."""
    if not HydraConfig.initialized():
        return {}
    hydra = HydraConfig.get()
    tags = {OVERRIDES_TAG: json.dumps(list(hydra.overrides.task))}
    if hydra.mode == RunMode.MULTIRUN:
        tags[SWEEP_TAG] = str(hydra.sweep.dir)
        tags[SWEEP_JOB_TAG] = str(hydra.job.num)
    return tags


def overrides_of(tags: dict[str, str]) -> dict[str, str]:
    """``key -> value`` of the overrides a run was started with (its ``hri.overrides`` tag)."""
    pairs = (o.split("=", 1) for o in json.loads(tags.get(OVERRIDES_TAG, "[]")))
    return {p[0]: (p[1] if len(p) > 1 else "") for p in pairs}
