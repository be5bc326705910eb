"""Read a composed DictConfig into a RunContext of plain values."""

from __future__ import annotations

from typing import Any

from hydra.utils import get_class, instantiate
from omegaconf import DictConfig, OmegaConf

from hri_pipeline.pipeline.active_collection import ActiveSettings
from hri_pipeline.pipeline.episodes import CollectionSpec
from hri_pipeline.pipeline.context import ActionSpec, CollectionSettings, RunContext
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.sampling import parse_sampler
from hri_pipeline.pipeline.settings import load
from hri_pipeline.tracking import Tracker


def _plain(node: Any) -> Any:
    return OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else node


def action_specs(cfg: DictConfig) -> dict[str, ActionSpec]:
    """One ActionSpec per entry of ``robot.actions``."""
    specs = {}
    for name, action in (cfg.robot.get("actions") or {}).items():
        action = _plain(action)
        if action.get("name", name) != name:
            raise ValueError(f"robot.actions.{name}.name is {action['name']!r}: the key and the name must agree")
        try:
            parse_sampler(action["sampler"], tuple(get_class(action["skill"]["_target_"]).parameter_names))
        except (KeyError, ValueError) as error:
            raise ConfigError(f"robot.actions.{name}.{error.args[0]}") from error
        collection = CollectionSpec(
            action=name,
            world=_plain(cfg.robot.world),
            skill=action["skill"],
            sampler=action["sampler"],
            seed=int(cfg.seed),
            chunk_size=int(cfg.collection.chunk_size),
        )
        specs[name] = ActionSpec(
            name=name,
            collection=collection,
            features=action["features"],
            n_train=int(action.get("n_train", 1)),
            plot=action.get("plot") or {},
            failure_model=bool(action.get("failure_model", False)),
            duration_model=bool(action.get("duration_model", True)),
            test_episodes=int(action["n_test"]) if action.get("n_test") else None,
            classifier=action.get("classifier"),
        )
    return specs


def build_context(cfg: DictConfig, scenario: Any) -> RunContext:
    """The run's context; ``scenario`` is the typed scenario (``scenario_settings.load_scenario``)."""
    tracking = cfg.tracking
    return RunContext(
        robot=str(cfg.robot.name),
        scenario=str(cfg.scenario.name),
        seed=int(cfg.seed),
        executor=instantiate(_plain(cfg.executor), _convert_="all"),
        data_dir=str(cfg.data_dir),
        show_progress=bool(cfg.show_progress),
        actions=action_specs(cfg),
        learner=_plain(cfg.learner),
        classifier=_plain(cfg.classifier),
        optimizer=_plain(cfg.optimizer),
        planner=str(cfg.planner.name),
        world=_plain(cfg.robot.world),
        scenario_settings=scenario,
        collection=CollectionSettings(
            chunk_size=int(cfg.collection.chunk_size),
            until_stable=bool(cfg.collection.until_stable),
            batch_episodes=int(cfg.collection.batch_episodes),
            tolerance=float(cfg.collection.tolerance),
            patience=int(cfg.collection.patience),
            reuse=str(cfg.collection.reuse),
            strategy=str(cfg.collection.get("strategy", "random")),
            active=load(ActiveSettings, _plain(cfg.collection.get("active")) or {}, "collection.active"),
        ),
        tracker=Tracker(str(tracking.tracking_uri), str(tracking.experiment), str(tracking.artifact_root)),
        robot_label=str(cfg.robot.get("label", "simulated")),
    )


def flatten(cfg: DictConfig) -> dict[str, Any]:
    """Config paths -> values, for MLflow params."""
    out: dict[str, Any] = {}

    def walk(node: Any, prefix: str) -> None:
        if isinstance(node, dict):
            for key, value in node.items():
                walk(value, f"{prefix}.{key}" if prefix else str(key))
        else:
            out[prefix] = node

    walk(OmegaConf.to_container(cfg, resolve=True), "")
    return out
