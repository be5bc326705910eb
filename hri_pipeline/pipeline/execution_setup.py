"""What an execution scenario needs before its episodes run, built from its typed settings:
the episodes' tasks, the duration predictors, the failure checks and the execution modes."""

from __future__ import annotations

from typing import Any, Callable, Mapping, Sequence

from hydra.utils import get_class, instantiate

from hri_pipeline.optimization import OPTIMIZERS
from hri_pipeline.pipeline.action_models import TrainedModel, ensure_duration_model
from hri_pipeline.pipeline.energy_models import ensure_energy_model
from hri_pipeline.pipeline.objective import weighted_predictors
from hri_pipeline.pipeline.episodes import draw_episodes
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.failure_models import TrainedClassifier, ensure_failure_model
from hri_pipeline.pipeline.modes import Assertion, Mode
from hri_pipeline.pipeline.planning_stage import plan_task
from hri_pipeline.pipeline.refinement import Predictor, Validity
from hri_pipeline.pipeline.scenario_settings import (
    DURATION_ONLY, AssertionSettings, CheckSettings, ExecutionScenario, ModelSettings, subgoal_model_key,
)
from hri_pipeline.pipeline.tasks import EpisodeTask, bound_plan, flatten_belief, letter_plan, letter_waypoints, sample_beliefs


def episode_ids(s: ExecutionScenario) -> range:
    return range(s.first_episode, s.first_episode + s.n_episodes)


def skill_parameters(ctx: RunContext, skill: str) -> tuple[str, ...]:
    return tuple(get_class(ctx.action(skill).collection.skill["_target_"]).parameter_names)


def build_tasks(ctx: RunContext, s: ExecutionScenario, episodes: Sequence[int] | None = None) -> list[EpisodeTask]:
    """One task per evaluation episode, or per id of ``episodes`` (letters: one per letter)."""
    ids = episode_ids(s) if episodes is None else episodes
    task = s.task
    if task.letters is not None:
        letters = task.letters
        return [EpisodeTask(i, letter_plan(name, letter_waypoints(stroke, letters.space), letters.velocity_limits))
                for i, (name, stroke) in enumerate(letters.strokes.items())]
    if task.action is not None:
        spec = ctx.action(task.action)
        order = skill_parameters(ctx, task.action)
        drawn = draw_episodes(spec.collection, "eval", ids)
        return [EpisodeTask(i, bound_plan(task.action, params, order), setup=(task.action, params))
                for i, params in zip(ids, drawn)]
    planned = plan_task(ctx, task.pddl, flatten_belief(task.example_belief or {}))  # search once; the structure is belief-free
    starts = None if task.apply_belief else PhysicalStarts(ctx, planned.instantiate_for)
    try:
        beliefs = sample_beliefs(task.belief_sampler or {}, ctx.seed, ids, starts)
    finally:
        if starts is not None:
            starts.close()
    tasks = [EpisodeTask(i, planned.instantiate_for(b), belief=b if task.apply_belief else None)
            for i, b in zip(ids, beliefs)]
    check_step_contexts(ctx, s, tasks)
    return tasks


def check_step_contexts(ctx: RunContext, s: ExecutionScenario, tasks: Sequence[EpisodeTask]) -> None:
    """Every step of every episode whose skill checks the context the belief binds
    (``check_context``: navigate's table layout) accepts it, else a ``ConfigError`` naming the
    scenario and the episode: a belief sampler that can draw a room the skill refuses is bad
    input, not a failed execution. The tasks share one plan structure."""
    names = {step.skill for t in tasks[:1] for step in t.plan.steps}
    checks = {name: build_skill(ctx, name).check_context for name in names
              if hasattr(get_class(ctx.action(name).collection.skill["_target_"]), "check_context")}
    if not checks:
        return
    for t in tasks:
        low, high = t.plan.bounds
        for step, params in zip(t.plan.steps, t.plan.parameters_for((low + high) / 2.0)):
            if step.skill not in checks:
                continue
            try:
                checks[step.skill](params)
            except ValueError as error:
                raise ConfigError(f"scenario {s.name!r}, episode {t.episode} (task.belief_sampler draws it): {error}") from error


def build_skill(ctx: RunContext, name: str) -> Any:
    """The skill of action ``name``, as its collection config builds it."""
    return instantiate(dict(ctx.action(name).collection.skill), _convert_="all")


class PhysicalStarts:
    """Belief -> whether the first step starts from a physical state: its skill's
    ``start_is_valid`` after ``reset_to`` (the ball inside the robot is none); a skill without
    that hook accepts every start."""

    def __init__(self, ctx: RunContext, instantiate_for: Callable[[Mapping[str, float]], Any]) -> None:
        self.ctx, self.instantiate_for = ctx, instantiate_for
        self.skills: dict[str, Any] = {}
        self.world: Any = None

    def __call__(self, belief: Mapping[str, float]) -> bool:
        plan = self.instantiate_for(belief)
        first = plan.steps[0].skill
        if first not in self.skills:
            self.skills[first] = build_skill(self.ctx, first)
        skill = self.skills[first]
        if not hasattr(skill, "start_is_valid"):
            return True
        if self.world is None:
            self.world = instantiate(dict(self.ctx.world), _convert_="all")
        low, high = plan.bounds
        skill.reset_to(self.world, plan.parameters_for((low + high) / 2.0)[0])
        return bool(skill.start_is_valid(self.world))

    def close(self) -> None:
        if self.world is not None:
            self.world.close()


def trained_for(ctx: RunContext, s: ExecutionScenario, skills: Sequence[str],
                ensure: Callable[[RunContext, Any], TrainedModel] = ensure_duration_model) -> dict[str, tuple[TrainedModel, Any]]:
    """Per skill, the trained model that predicts it (``ensure``: duration, or another
    criterion's models) and the feature space it predicts with: ``models`` may let one
    action's model predict another skill (approach_ball is goto_pose towards the ball) with
    feature overrides."""
    return {skill: _trained(ctx, skill, s.models.get(skill), ensure) for skill in skills}


def _trained(ctx: RunContext, skill: str, entry: ModelSettings | None,
             ensure: Callable[[RunContext, Any], TrainedModel]) -> tuple[TrainedModel, Any]:
    """The model that predicts ``skill`` (``entry``: another action's, with feature overrides)
    and its feature space."""
    trained = ensure(ctx, ctx.action(entry.action if entry else skill))
    features = trained.features
    if entry is not None and entry.features:
        features = instantiate({**dict(ctx.action(trained.action).features), **dict(entry.features)}, _convert_="all")
    return trained, features


def subgoal_predictors(ctx: RunContext, s: ExecutionScenario,
                       ensure: Callable[[RunContext, Any], TrainedModel] = ensure_duration_model) -> dict[str, Predictor]:
    """The predictors of steps that start at an asserted subgoal, by key (``s.subgoal_models``);
    they are not refitted online."""
    out = {}
    for key, entry in s.subgoal_models().items():
        model, features = _trained(ctx, key, entry, ensure)
        out[key] = model.predictor(features)
    return out


def predictors_for(ctx: RunContext, s: ExecutionScenario, skills: Sequence[str],
                   ensure: Callable[[RunContext, Any], TrainedModel] = ensure_duration_model) -> dict[str, Predictor]:
    """Duration predictor per skill (``ensure``: another criterion's models), see ``trained_for``,
    and of the steps that start at asserted subgoals (``subgoal_predictors``)."""
    own = {skill: trained.predictor(features) for skill, (trained, features) in trained_for(ctx, s, skills, ensure).items()}
    return {**own, **subgoal_predictors(ctx, s, ensure)}


CRITERION_MODELS: dict[str, Callable[[RunContext, Any], TrainedModel]] = {
    "duration_s": ensure_duration_model, "energy_j": ensure_energy_model,
}


def criterion_predictors(ctx: RunContext, s: ExecutionScenario, skills: Sequence[str]) -> dict[str, dict[str, Predictor]]:
    """Per criterion other than the duration that a mode's objective weighs, its predictor
    per skill (criterion models trained or reused as needed)."""
    wanted = {c for mode in s.modes for c in s.mode_objective(mode)} - {"duration_s"}
    return {c: predictors_for(ctx, s, skills, CRITERION_MODELS[c]) for c in sorted(wanted)}


def mode_predictors(s: ExecutionScenario, durations: Mapping[str, Predictor],
                    others: Mapping[str, Mapping[str, Predictor]]) -> dict[str, dict[str, Predictor]]:
    """The predictors of every mode whose objective is not the duration alone, from the
    duration predictors and the other criteria's (``criterion_predictors``)."""
    by_criterion = {"duration_s": dict(durations), **others}
    objectives = {mode: s.mode_objective(mode) for mode in s.modes}
    return {mode: weighted_predictors(by_criterion, weights) for mode, weights in objectives.items()
            if weights != DURATION_ONLY}


def scenario_skills(tasks: Sequence[EpisodeTask], s: ExecutionScenario) -> list[str]:
    """Every skill an episode may run: the tasks' and the asserted subgoals' legs."""
    skills = {step.skill for t in tasks for step in t.plan.steps}
    for name, mode in s.modes.items():
        if mode.assertion is not None:
            a = s.assertions[mode.assertion]
            skills |= {a.subgoal.skill} | ({a.leg_subgoal.skill} if a.leg_subgoal else set())
    return sorted(skills)


def failure_checks(ctx: RunContext, s: ExecutionScenario, report: Callable[[TrainedClassifier], None]) -> dict[str, TrainedClassifier]:
    """The tracked (or newly trained) failure model of every check of the scenario, by the
    action it models; ``report`` sees each once."""
    models: dict[str, TrainedClassifier] = {}
    settings = list(s.checks.values()) + [c for a in s.assertions.values() for c in a.checks_from_subgoal.values()]
    for check in settings:
        if check.model not in models:
            models[check.model] = ensure_failure_model(ctx, ctx.action(check.model))
            report(models[check.model])
    return models


def _guard(models: Mapping[str, TrainedClassifier], check: CheckSettings, priced: bool) -> Validity:
    return models[check.model].guard(check, priced)


def _assertion(ctx: RunContext, name: str, a: AssertionSettings, models: Mapping[str, TrainedClassifier],
               priced: bool) -> Assertion:
    leg = a.leg_subgoal
    return Assertion(
        before=a.before,
        subgoal=a.subgoal,
        subgoal_parameters=skill_parameters(ctx, a.subgoal.skill),
        leg_subgoal=leg,
        leg_parameters=skill_parameters(ctx, leg.skill) if leg is not None else (),
        leg_subgoals=a.leg_subgoals,
        checks_from_subgoal={skill: _guard(models, c, priced) for skill, c in a.checks_from_subgoal.items()},
        models_from_subgoal={skill: subgoal_model_key(name, skill) for skill in a.models_from_subgoal},
        starts=dict(a.starts),
    )


def build_modes(ctx: RunContext, s: ExecutionScenario, models: Mapping[str, TrainedClassifier]) -> dict[str, Mode]:
    """The scenario's execution modes, with their failure checks priced or not."""
    modes = {}
    for name, m in s.modes.items():
        priced = m.failures == "priced"
        checks = {skill: _guard(models, c, priced) for skill, c in s.checks.items()}
        assertion = _assertion(ctx, m.assertion, s.assertions[m.assertion], models, priced) if m.assertion else None
        modes[name] = Mode(name, m.parameters, checks, assertion, m.value, m.risk_over_greedy_s)
    return modes


def scenario_optimizer(ctx: RunContext, s: ExecutionScenario) -> dict[str, Any]:
    """The run's optimizer config with the scenario's settings for that optimizer
    (``optimizer_settings``: optimizer name -> constructor arguments)."""
    unknown = sorted(set(s.optimizer_settings) - set(OPTIMIZERS))
    if unknown:
        raise ConfigError(f"scenario.optimizer_settings names unknown optimizers {unknown}; known: {sorted(OPTIMIZERS)}")
    name = getattr(get_class(ctx.optimizer["_target_"]), "name", "")
    spec = {**ctx.optimizer, **dict(s.optimizer_settings.get(name) or {})}
    if name in s.optimizer_settings:
        try:
            instantiate(spec)
        except Exception as error:  # hydra wraps the constructor's TypeError/ValueError
            raise ConfigError(f"scenario.optimizer_settings.{name}: {error}") from error
    return spec
