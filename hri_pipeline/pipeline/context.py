"""The plain values a run needs, read once from the config (below here nothing sees DictConfig)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

from hri_pipeline.executors import Executor
from hri_pipeline.pipeline.active_collection import ActiveSettings
from hri_pipeline.pipeline.episodes import CollectionSpec
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.tracking import Tracker


@dataclass(frozen=True)
class ActionSpec:
    """One action of a robot: how to run it, sample it, featurise it and how much data to use."""

    name: str
    collection: CollectionSpec
    features: Mapping[str, Any]
    n_train: int
    plot: Mapping[str, Any] = field(default_factory=dict)
    failure_model: bool = False
    duration_model: bool = True
    test_episodes: int | None = None
    classifier: Mapping[str, Any] | None = None
    """The action's own failure classifier (else the run's ``classifier``)."""

    @property
    def n_test(self) -> int:
        """The separate test set: ``test_episodes`` when given (Table II: as many as for
        training), else the paper's n/3 (Table I)."""
        return self.test_episodes or max(1, math.ceil(self.n_train / 3))


@dataclass(frozen=True)
class CollectionSettings:
    chunk_size: int = 25
    until_stable: bool = False
    batch_episodes: int = 100
    tolerance: float = 0.03
    patience: int = 2
    reuse: str = "auto"
    """``auto`` | ``never`` | ``any``: which tracked datasets and models a run reuses (``reuse``)."""
    strategy: str = "random"
    """``random`` | ``active``: how training episodes are chosen (the test split is always random)."""
    active: ActiveSettings = field(default_factory=ActiveSettings)

    def __post_init__(self) -> None:
        if self.strategy == "active" and self.until_stable:
            raise ValueError("collection.until_stable=true and collection.strategy=active cannot be combined: "
                             "active collection grows its training set in its own rounds")

    def identity(self) -> dict[str, Any]:
        """The settings that shape a duration model trained with ``until_stable`` (as before
        strategies existed, so a random strategy's model keys stay the same)."""
        return {k: v for k, v in vars(self).items() if k not in ("reuse", "strategy", "active")}


@dataclass
class RunContext:
    """Shared by all stages of one run."""

    robot: str
    scenario: str
    seed: int
    executor: Executor
    data_dir: str
    show_progress: bool
    actions: Mapping[str, ActionSpec]
    learner: Mapping[str, Any]
    classifier: Mapping[str, Any]
    optimizer: Mapping[str, Any]
    planner: str
    world: Mapping[str, Any]
    scenario_settings: Any
    """The typed scenario (``scenario_settings.ActionModelsScenario``, ``ActiveLearningScenario`` or ``ExecutionScenario``)."""
    collection: CollectionSettings
    tracker: Tracker
    allow_training: bool = True
    robot_label: str = "simulated"
    """How the robot's figures are labelled (``robot.label``), e.g. as a simulated proxy."""

    def action(self, name: str) -> ActionSpec:
        if name not in self.actions:
            raise ConfigError(
                f"robot {self.robot!r} has no action {name!r} (conf/robot/{self.robot}.yaml lists {sorted(self.actions)})"
            )
        return self.actions[name]
