"""What identifies a run in MLflow: its key params (robot, scenario, learner, optimizer, seed,
...) as short params and tags; the keys of its whole configuration and of the code it runs (a
report reuses a finished run only if both match); and, in a ``--multirun``, the sweep it
belongs to."""

from __future__ import annotations

import hashlib
import json
from typing import Any

from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

KEY_GROUPS = ("learner", "classifier", "optimizer", "executor")
SWEEP_TAG = "hri.sweep"
SWEEP_JOB_TAG = "hri.sweep_job"
OVERRIDES_TAG = "hri.overrides"
CONFIG_KEY_TAG = "hri.config_key"
CODE_KEY_TAG = "hri.code_key"
RUN_ENVIRONMENT = ("tracking", "data_dir", "workers", "executor", "show_progress", "collection.reuse")
"""Config paths that say where and how a run runs, not what it computes (results do not
depend on them: same seed, same result, whatever the executor)."""


def config_key(cfg: DictConfig) -> str:
    """A short hash of the resolved configuration, without its ``RUN_ENVIRONMENT``."""
    from hri_pipeline.pipeline.context_builder import flatten

    kept = {k: v for k, v in flatten(cfg).items() if not any(k == e or k.startswith(f"{e}.") for e in RUN_ENVIRONMENT)}
    return hashlib.sha256(json.dumps(kept, sort_keys=True, default=str).encode()).hexdigest()[:16]


ENTRY_MODULE = "hri_pipeline.__main__"
CONFIG_FILES_ENTRY = "hri_pipeline configs and PDDL"


def run_code_key(cfg: DictConfig) -> str:
    """A short hash of the code a run of ``cfg`` executes: the fingerprints (``code_fingerprint``)
    of the entry point, of its scenario kind's handler and of every module a ``_target_`` of the
    configuration names (without its ``RUN_ENVIRONMENT``: results do not depend on the
    executor), each with what it imports of the package; and a hash of the package's configs and
    PDDL files, which a run may read by path. An edit to a module the run never imports (another
    robot's world or skill) leaves it unchanged."""
    from hri_pipeline.pipeline.code_fingerprint import CONFIG_FILES, fingerprints, package_hash, target_modules
    from hri_pipeline.pipeline.runner import SCENARIO_HANDLERS

    what = {k: v for k, v in OmegaConf.to_container(cfg, resolve=False).items() if k not in RUN_ENVIRONMENT}
    handler = SCENARIO_HANDLERS.get(str(OmegaConf.select(cfg, "scenario.kind", default="")))
    entries = fingerprints([ENTRY_MODULE, *([handler] if handler else []), *target_modules(what)])
    entries[CONFIG_FILES_ENTRY] = package_hash(patterns=CONFIG_FILES)
    return hashlib.sha256(json.dumps(entries, sort_keys=True).encode()).hexdigest()[:16]


def identity_tags(cfg: DictConfig) -> dict[str, str]:
    """The run's configuration key and the key of the code it runs."""
    return {CONFIG_KEY_TAG: config_key(cfg), CODE_KEY_TAG: run_code_key(cfg)}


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
