"""Online learning during an evaluation (beyond the paper): the robot keeps learning.

With ``online`` on, an execution scenario's episodes run in blocks. After each block the
steps its modes executed (start state, parameters, observed duration and success) are
appended to the training data of the duration model that predicts their skill; the model is
refitted with the run's learner and the same feature spaces, registered as a new version of
the same registered model and used by the next block. A step is featurised as its skill's
predictor featurises it (approach_ball's steps: goto_pose's features with the goal behind the
ball), so one model learns from the steps of every skill it predicts; as in collection, only
successful steps teach the duration.

Each block records, per skill, the MAE of the models it ran with on the steps it executed
(and of the initial models on the same steps), and each mode's comparison with the baseline
on the block's episodes. Episodes keep their ``(seed, episode)`` generators, and a block's
models depend only on the blocks before it, so the result does not depend on the executor.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Callable, Mapping, Sequence, TypeVar

import numpy as np
import pandas as pd
from hydra.utils import instantiate

from hri_pipeline.models import rules_text
from hri_pipeline.pipeline.action_models import DurationPredictor, TrainedModel, is_active, obtain_dataset
from hri_pipeline.pipeline.episodes import content_key
from hri_pipeline.pipeline.comparison import ModeComparison, compare_modes
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.evaluation import ExecutionSetup, episode_jobs, outcomes_table, run_parallel
from hri_pipeline.pipeline.execution import FAILURE_NO_VALID_CHOICE, ChainOutcome
from hri_pipeline.pipeline.refinement import Predictor
from hri_pipeline.pipeline.scenario_settings import ExecutionScenario
from hri_pipeline.pipeline.tasks import EpisodeTask
from hri_pipeline.pipeline.training import fit_duration_model, successful

T = TypeVar("T")

ONLINE_TAG = "hri.online_refit_of"
"""Model version tag of an online refit: ``<registered name>/<version>`` it was refitted from."""
STEP_COLUMNS = ("block", "episode", "mode", "step", "skill")


def block_split(items: Sequence[T], size: int) -> list[list[T]]:
    """``items`` in consecutive blocks of ``size`` (the last may be smaller)."""
    if size < 1:
        raise ValueError(f"block size must be >= 1, got {size}")
    return [list(items[i : i + size]) for i in range(0, len(items), size)]


def executed_steps(results: Sequence[tuple[int, str, ChainOutcome]], modes: Sequence[str], block: int) -> pd.DataFrame:
    """One row per step that ``modes`` executed (a step with no valid choice never ran): its
    parameters as it ran them (start state included) and its outcome, as collection records
    an episode (``duration_s``, ``success``, ``failure``, ``energy_j``)."""
    rows = [
        {"block": block, "episode": episode, "mode": mode, "step": r.step, "skill": r.skill, **dict(r.parameters),
         "duration_s": r.observed_s, "success": bool(r.success), "failure": r.failure, "energy_j": r.observed_j}
        for episode, mode, outcome in results if mode in modes
        for r in outcome.steps if r.failure != FAILURE_NO_VALID_CHOICE
    ]
    return pd.DataFrame(rows, columns=None if rows else [*STEP_COLUMNS, "duration_s", "success"])


class SkillFeatures:
    """A feature space over rows of several skills: each row (its ``skill`` column) through
    the feature space its skill is predicted with. All must name the same features."""

    def __init__(self, by_skill: Mapping[str, Any]) -> None:
        names = {tuple(f.names) for f in by_skill.values()}
        if len(names) != 1:
            raise ValueError(f"the skills {sorted(by_skill)} of one duration model have different features: {sorted(names)}")
        self.by_skill = dict(by_skill)
        self.names = names.pop()
        self.required_parameters = ("skill",)

    def transform(self, columns: Mapping[str, Any]) -> np.ndarray:
        skills = np.asarray(columns["skill"])
        out = np.empty((len(skills), len(self.names)))
        for skill in dict.fromkeys(skills.tolist()):
            if skill not in self.by_skill:
                raise KeyError(f"no feature space for steps of {skill!r} (known: {sorted(self.by_skill)})")
            mask = skills == skill
            out[mask] = self.by_skill[skill].transform({k: np.asarray(v)[mask] for k, v in columns.items()})
        return out


@dataclass(frozen=True)
class OnlineModel:
    """One duration model as it learns: its registered name and current version, the fitted
    model, the feature space of each skill it predicts, and its training data (the action's
    training episodes, ``block`` -1, then every block's executed steps)."""

    action: str
    registered_name: str
    version: str
    model: Any
    features: SkillFeatures
    data: pd.DataFrame

    def predictor(self, skill: str) -> DurationPredictor:
        return DurationPredictor(self.model, self.features.by_skill[skill])


def online_models(ctx: RunContext, trained: Mapping[str, tuple[TrainedModel, Any]]) -> dict[str, OnlineModel]:
    """Per duration model (by action), its starting point: the tracked model of each skill
    (``trained``: skill -> model and feature space) and the episodes it was trained on."""
    by_action: dict[str, dict[str, Any]] = {}
    first: dict[str, TrainedModel] = {}
    for skill, (model, features) in trained.items():
        first.setdefault(model.action, model)
        by_action.setdefault(model.action, {model.action: model.features})[skill] = features
    out = {}
    for action, model in first.items():
        spec = ctx.action(action)
        n_train = int(model.metrics.get("collect/n_train", spec.n_train))
        train, _ = obtain_dataset(ctx, spec, "train", n_train, active=is_active(ctx))
        data = train.assign(block=-1, skill=action)
        out[action] = OnlineModel(action, model.registered_name, model.version, model.model, SkillFeatures(by_action[action]), data)
    return out


def appended(model: OnlineModel, steps: pd.DataFrame) -> pd.DataFrame:
    """The model's training data with the steps of the skills it predicts appended."""
    mine = steps[steps["skill"].isin(list(model.features.by_skill))] if len(steps) else steps
    return pd.concat([model.data, mine], ignore_index=True) if len(mine) else model.data


def refit(ctx: RunContext, s: ExecutionScenario, model: OnlineModel, steps: pd.DataFrame, block: int) -> OnlineModel:
    """The model refitted on its data with ``steps`` appended (the run's learner), logged in a
    nested run with that data and registered as a new version of the same model."""
    data = appended(model, steps)
    fitted = fit_duration_model(instantiate(dict(ctx.learner), _convert_="all"), model.features, data)
    names = list(model.features.names)
    refit_of = f"{model.registered_name}/{model.version}"
    key = content_key({"online_refit_of": refit_of, "scenario": s.name, "seed": ctx.seed, "block": block, "n": len(data)})
    tags = {"action": model.action, "robot": ctx.robot, "online_block": str(block)}
    with ctx.tracker.run(f"{ctx.robot}.{model.action} duration model, online block {block}", nested=True, tags=tags):
        ctx.tracker.log_params({"action": model.action, "refit_of": refit_of, "block": block, "learner": ctx.learner})
        ctx.tracker.log_metrics({"online/n_train": len(successful(data)), "online/n_added": len(data) - len(model.data)})
        ctx.tracker.log_dataset(data, f"{model.action}_train_online", key, context="training", target="duration_s")
        version = ctx.tracker.log_model(fitted, model.registered_name, key, names, rules_text(fitted, names),
                                        metadata={"action": model.action, "online_block": block, "refit_of": refit_of},
                                        tags={ONLINE_TAG: refit_of, "hri.online_block": str(block)})
    return replace(model, version=version, model=fitted, data=data)


@dataclass(frozen=True)
class StepError:
    """A skill's executed, successful steps in one block and the duration models' error on them."""

    n: int
    mean_s: float
    mae_s: float
    initial_mae_s: float
    """The error of the models the evaluation started with, on the same steps."""


def step_errors(steps: pd.DataFrame, current: Mapping[str, Predictor], initial: Mapping[str, Predictor]) -> dict[str, StepError]:
    """Per skill, the MAE of ``current`` and ``initial`` predictors on the successful steps."""
    out = {}
    done = successful(steps) if len(steps) else steps
    for skill in sorted(set(done["skill"])) if len(done) else []:
        rows = done[done["skill"] == skill]
        observed = rows["duration_s"].to_numpy(float)

        def mae(predictors: Mapping[str, Predictor]) -> float:
            return float(np.mean(np.abs(np.asarray(predictors[skill](rows), dtype=float) - observed)))

        out[skill] = StepError(len(rows), float(observed.mean()), mae(current), mae(initial))
    return out


@dataclass(frozen=True)
class BlockRecord:
    """What one block of episodes showed: the models' error on its steps, each mode's success
    rate and each non-baseline mode's comparison with the baseline, and the versions it ran."""

    block: int
    episodes: tuple[int, ...]
    errors: Mapping[str, StepError]
    success: Mapping[str, float]
    comparisons: tuple[ModeComparison, ...]
    versions: Mapping[str, str]
    n_train: Mapping[str, int]
    """Per model, its training rows (all) after the refit that follows the block."""


@dataclass(frozen=True)
class OnlineRun:
    """All executions (in the order of the episodes' jobs), each episode's setup and the blocks."""

    results: list[tuple[int, str, ChainOutcome]]
    setups: dict[int, ExecutionSetup]
    blocks: list[BlockRecord]
    models: dict[str, OnlineModel]


def run_online(ctx: RunContext, s: ExecutionScenario, tasks: Sequence[EpisodeTask],
               trained: Mapping[str, tuple[TrainedModel, Any]],
               setup_with: Callable[[Mapping[str, Predictor]], ExecutionSetup]) -> OnlineRun:
    """Execute ``tasks`` in blocks, refitting the duration models after each (see the module
    docstring); ``setup_with(durations)`` is the execution setup with those duration
    predictors (per skill)."""
    online = s.online_settings
    learning = list(online.modes or s.modes)
    models = online_models(ctx, trained)
    model_of = {skill: model.action for skill, (model, _) in trained.items()}
    initial = {skill: models[model_of[skill]].predictor(skill) for skill in trained}
    current = dict(initial)
    results: list[tuple[int, str, ChainOutcome]] = []
    setups: dict[int, ExecutionSetup] = {}
    blocks = []
    for i, block in enumerate(block_split(list(tasks), online.block_episodes)):
        setup = setup_with(current)
        done = run_parallel(setup, episode_jobs(block, list(s.modes)), ctx.executor,
                            f"evaluate {ctx.scenario} (online block {i})", ctx.show_progress)
        results += done
        setups.update({t.episode: setup for t in block})
        steps = executed_steps(done, learning, i)
        versions = {action: m.version for action, m in models.items()}
        table = outcomes_table(done)
        comparisons = tuple(compare_modes(table, s.baseline, m, s.retry_penalty_s) for m in s.modes if m != s.baseline)
        success = {m: float(table.loc[table["mode"] == m, "success"].mean()) for m in s.modes}
        errors = step_errors(steps, current, initial)
        models = {action: refit(ctx, s, m, steps, i) for action, m in models.items()}
        current = {skill: models[model_of[skill]].predictor(skill) for skill in trained}
        blocks.append(BlockRecord(i, tuple(t.episode for t in block), errors, success, comparisons, versions,
                                  {action: len(m.data) for action, m in models.items()}))
    return OnlineRun(results, setups, blocks, models)
