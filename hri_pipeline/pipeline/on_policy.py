"""On-policy experience for a failure model (beyond the paper): learn where the modes choose.

A failure model learned from random episodes is least reliable exactly where refinement looks:
the optimiser seeks out the choices the model wrongly accepts (the soccer approach guard:
refinement's extra collisions were all approaches it rated safe). With ``on_policy`` set,
before the evaluation, each of ``rounds`` rounds runs the scenario's modes on ``episodes``
training episodes of its own with the current models. Every executed step of ``skill`` is a
row of the model's training data as it ran, and is executed ``repeats - 1`` more times in a
fresh world of the model's own action, with its ``perturbation`` parameters moved by normal
noise (standard deviation per parameter; parameters in ``wrap`` are angles, the others are
clipped into the model's sampler range): data around the choices, where a wrong acceptance
costs a failure. The model is refitted on its random training episodes plus every round's
rows (same classifier and features); the next round, and then the evaluation and the oracle,
run with it (as DAgger does for policies).

Determinism: round ``r``'s episodes have ids ``ON_POLICY_FIRST_EPISODE + r * ROUND_SPAN + j``
(an evaluation never reaches them: ``scenario_settings`` forbids it), so their beliefs, noise
and optimiser draws come from ``(seed, id)`` as an evaluation episode's do; a rerun's noise
comes from ``(seed, PERTURB_STREAM, id, mode, step, k)``. The rows do not depend on the
executor or the number of workers. Each chunk of a round is written as it finishes, under a
key of the configuration and code that shape it; an interrupted run refits the same models on
the stored chunks and runs only the chunks that are missing.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import pandas as pd
from hydra.utils import instantiate

from hri_pipeline.pipeline.action_models import obtain_dataset
from hri_pipeline.pipeline.code_fingerprint import fingerprints, target_modules
from hri_pipeline.pipeline.collection import OUTCOME_COLUMNS
from hri_pipeline.pipeline.context import RunContext
from hri_pipeline.pipeline.episodes import CollectionSpec, content_key
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.evaluation import ExecutionSetup, episode_jobs, run_episodes
from hri_pipeline.pipeline.failure_models import TrainedClassifier, classification_metrics, fit_classifier
from hri_pipeline.pipeline.online import executed_steps
from hri_pipeline.pipeline.progress import Progress
from hri_pipeline.pipeline.scenario_settings import (
    ON_POLICY_FIRST_EPISODE, ROUND_SPAN, ExecutionScenario, FigureSettings, OnPolicySettings, OracleSettings,
)
from hri_pipeline.pipeline.tasks import EpisodeTask

PERTURB_STREAM = 0x0B01
"""The second seed word of a rerun's generator: no episode's or collection's generator has it."""
CODE_MODULES = ("hri_pipeline.pipeline.on_policy", "hri_pipeline.pipeline.scenarios.execution")


def round_episodes(settings: OnPolicySettings, r: int) -> range:
    """The episode ids of round ``r``."""
    start = ON_POLICY_FIRST_EPISODE + r * ROUND_SPAN
    return range(start, start + settings.episodes)


def perturbed(params: Mapping[str, float], settings: OnPolicySettings, bounds: Mapping[str, tuple[float, float]],
              rng: np.random.Generator) -> dict[str, float]:
    """``params`` with each ``perturbation`` parameter moved by N(0, sd): angles (``wrap``)
    wrapped into [-pi, pi), the others clipped into ``bounds``."""
    out = dict(params)
    for name, sd in settings.perturbation.items():
        value = out[name] + rng.normal(0.0, sd)
        if name in settings.wrap:
            value = (value + math.pi) % (2 * math.pi) - math.pi
        elif name in bounds:
            value = min(max(value, bounds[name][0]), bounds[name][1])
        out[name] = float(value)
    return out


def sampler_bounds(spec: CollectionSpec) -> dict[str, tuple[float, float]]:
    """The ``[low, high]`` range of every parameter the sampler draws uniformly."""
    return {name: (float(d["low"]), float(d["high"])) for name, d in spec.sampler.items()
            if isinstance(d, Mapping) and "low" in d and "high" in d and "plus" not in d}


def _round_chunk(index: int, setup: ExecutionSetup, jobs: Sequence[Any], model: CollectionSpec,
                 settings: OnPolicySettings, modes: Sequence[str]) -> tuple[int, pd.DataFrame]:
    """Run one chunk of a round's episodes; its rows: each executed step of ``settings.skill``
    as it ran, then ``repeats - 1`` perturbed reruns of it in the model's world."""
    steps = executed_steps(run_episodes(setup, jobs), modes, block=0)
    steps = steps[steps["skill"] == settings.skill] if len(steps) else steps
    world = instantiate(dict(model.world), _convert_="all")
    skill = instantiate(dict(model.skill), _convert_="all")
    names, bounds = tuple(skill.parameter_names), sampler_bounds(model)
    rows = []
    try:
        for step in steps.itertuples(index=False):
            ran = step._asdict()
            base = {name: float(ran[name]) for name in names}
            rows.append({"episode": ran["episode"], "mode": ran["mode"], "step": ran["step"], "k": 0, **base,
                         **{c: ran[c] for c in OUTCOME_COLUMNS}})
            for k in range(1, settings.repeats):
                words = [setup.seed, PERTURB_STREAM, int(ran["episode"]), list(modes).index(ran["mode"]), int(ran["step"]), k]
                rng = np.random.default_rng(np.random.SeedSequence(words))
                params = perturbed(base, settings, bounds, rng)
                skill.reset_to(world, params)
                if hasattr(skill, "start_is_valid") and not skill.start_is_valid(world):
                    continue
                outcome = skill.execute(world, params, rng)
                rows.append({"episode": ran["episode"], "mode": ran["mode"], "step": ran["step"], "k": k, **params,
                             "duration_s": outcome.duration_s, "success": bool(outcome.success),
                             "failure": outcome.failure or "", "energy_j": outcome.energy_j})
    finally:
        world.close()
    columns = ["episode", "mode", "step", "k", *names, *OUTCOME_COLUMNS]
    return index, pd.DataFrame(rows, columns=columns)


class RoundStore:
    """The chunks of one round on disk: ``<data_dir>/<model>/on_policy/<key>/chunk_00000.parquet``,
    each with a manifest of its episode ids and the sha256 of its bytes (a torn, truncated or
    foreign chunk is run again)."""

    def __init__(self, data_dir: str | Path, model: str, key: str) -> None:
        self.directory = Path(data_dir) / model / "on_policy" / key
        self.directory.mkdir(parents=True, exist_ok=True)

    def _paths(self, chunk: int) -> tuple[Path, Path]:
        path = self.directory / f"chunk_{chunk:05d}.parquet"
        return path, path.with_suffix(".json")

    def read(self, chunk: int, episodes: Sequence[int]) -> pd.DataFrame | None:
        """The stored chunk if it is the one of ``episodes`` and intact, else None."""
        path, manifest_path = self._paths(chunk)
        try:
            manifest = json.loads(manifest_path.read_text())
            data = path.read_bytes()
        except (OSError, ValueError):
            return None
        if manifest.get("episodes") != list(episodes) or manifest.get("sha256") != hashlib.sha256(data).hexdigest():
            return None
        return pd.read_parquet(path)

    def write(self, chunk: int, episodes: Sequence[int], frame: pd.DataFrame) -> None:
        """Write the chunk, then its manifest, each atomically."""
        path, manifest_path = self._paths(chunk)
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        frame.to_parquet(tmp, index=False)
        manifest = {"episodes": list(episodes), "sha256": hashlib.sha256(tmp.read_bytes()).hexdigest()}
        manifest_tmp = manifest_path.with_suffix(f".json.tmp{os.getpid()}")
        manifest_tmp.write_text(json.dumps(manifest))
        os.replace(tmp, path)
        os.replace(manifest_tmp, manifest_path)


def round_key(ctx: RunContext, s: ExecutionScenario, optimizer: Mapping[str, Any], r: int) -> str:
    """A hash of what shapes round ``r``'s rows: the seed, the scenario without its evaluation's
    episodes, oracle and figures, every action's data and model settings, the learner,
    classifier, optimizer and planner, and the code of all of them."""
    scenario = dataclasses.replace(s, episodes=None, first_episode=0, oracle=OracleSettings(), figures=FigureSettings(), paper={})
    actions = {name: {"collection": a.collection.config_key(), "features": a.features, "n_train": a.n_train,
                      "n_test": a.n_test, "classifier": a.classifier, "duration_model": a.duration_model}
               for name, a in ctx.actions.items()}
    config = {"round": r, "seed": ctx.seed, "scenario": dataclasses.asdict(scenario), "actions": actions,
              "learner": ctx.learner, "classifier": ctx.classifier, "optimizer": optimizer, "planner": ctx.planner,
              "world": ctx.world, "collection": ctx.collection.identity(), "strategy": ctx.collection.strategy}
    targets = {"world": ctx.world, "skills": [a.collection.skill for a in ctx.actions.values()],
               "learner": ctx.learner, "classifier": ctx.classifier, "optimizer": optimizer}
    code = fingerprints([*CODE_MODULES, *target_modules(targets)])
    return content_key({"config": config, "code": code})


def check_on_policy(ctx: RunContext, s: ExecutionScenario) -> None:
    """The model is a failure model of the robot whose skill runs ``skill``'s parameters."""
    settings = s.on_policy
    assert settings is not None
    spec = ctx.action(settings.model)
    if not spec.failure_model:
        raise ConfigError(f"scenario.on_policy.model {settings.model!r}: robot.actions.{settings.model} has no failure model")
    model_skill = instantiate(dict(spec.collection.skill), _convert_="all")
    step_skill = instantiate(dict(ctx.action(settings.skill).collection.skill), _convert_="all")
    missing = sorted(set(model_skill.parameter_names) - set(step_skill.parameter_names))
    if missing:
        raise ConfigError(f"scenario.on_policy: steps of {settings.skill!r} do not give {settings.model!r}'s parameters {missing}")
    unknown = sorted(set(settings.perturbation) - set(model_skill.parameter_names))
    if unknown:
        raise ConfigError(f"scenario.on_policy.perturbation names {unknown}, not parameters of {settings.model!r} "
                          f"{list(model_skill.parameter_names)}")


def learn_on_policy(
    ctx: RunContext,
    s: ExecutionScenario,
    models: Mapping[str, TrainedClassifier],
    tasks_for: Callable[[Sequence[int]], list[EpisodeTask]],
    setup_for: Callable[[Mapping[str, TrainedClassifier]], ExecutionSetup],
    optimizer: Mapping[str, Any],
) -> dict[str, TrainedClassifier]:
    """``models`` with ``s.on_policy.model`` refitted on its rounds of on-policy rows
    (``tasks_for``: the tasks of episode ids; ``setup_for``: the execution setup of models)."""
    settings = s.on_policy
    assert settings is not None
    check_on_policy(ctx, s)
    spec = ctx.action(settings.model)
    modes = list(settings.modes or s.modes)
    train, _ = obtain_dataset(ctx, spec, "train", spec.n_train)
    test, _ = obtain_dataset(ctx, spec, "test", spec.n_test)
    current, rows, summary = dict(models), [], []
    for r in range(settings.rounds):
        frame = _run_round(ctx, s, settings, r, modes, tasks_for, setup_for(current), spec, optimizer)
        rows.append(frame.assign(round=r))
        learned = pd.concat([train, *rows], ignore_index=True)
        model, features = fit_classifier(ctx, spec, learned)
        scores = classification_metrics(test["success"].to_numpy(bool), np.asarray(model.predict(features.transform(test))).astype(bool))
        reruns = frame[frame["k"] > 0]
        summary.append({"round": r, "episodes": settings.episodes, "executed_steps": int((frame["k"] == 0).sum()),
                        "executed_failures": int((~frame.loc[frame["k"] == 0, "success"].astype(bool)).sum()),
                        "reruns": len(reruns), "rerun_failures": int((~reruns["success"].astype(bool)).sum()),
                        "training_rows": len(learned), "test_accuracy": scores["failure/accuracy"]})
        base = models[settings.model]
        current[settings.model] = TrainedClassifier(spec.name, model, features, f"{base.version}+on_policy{r + 1}",
                                                    {**base.metrics, **scores, "collect/n_train": len(learned)}, reused=False)
    table = pd.DataFrame(summary)
    ctx.tracker.log_table(table, f"tables/on_policy_{settings.model}.csv")
    ctx.tracker.log_metrics({f"on_policy/{settings.model}.{c}": float(table[c].sum()) for c in
                             ("executed_steps", "executed_failures", "reruns", "rerun_failures")})
    print(f"On-policy data for {settings.model} ({settings.skill} steps of modes {modes}):\n{table.to_string(index=False)}")
    return current


def _run_round(ctx: RunContext, s: ExecutionScenario, settings: OnPolicySettings, r: int, modes: Sequence[str],
               tasks_for: Callable[[Sequence[int]], list[EpisodeTask]], setup: ExecutionSetup, spec: Any,
               optimizer: Mapping[str, Any]) -> pd.DataFrame:
    """Round ``r``'s rows: stored chunks read back, missing ones run on the executor."""
    store = RoundStore(ctx.data_dir, settings.model, round_key(ctx, s, optimizer, r))
    ids = list(round_episodes(settings, r))
    size = ctx.collection.chunk_size
    chunks = [ids[i : i + size] for i in range(0, len(ids), size)]
    parts = {c: store.read(c, episodes) for c, episodes in enumerate(chunks)}
    todo = [c for c, part in parts.items() if part is None]
    progress = Progress(f"on-policy {settings.model} round {r + 1}/{settings.rounds}", total=len(ids),
                        done=len(ids) - sum(len(chunks[c]) for c in todo), enabled=ctx.show_progress)
    if todo:
        tasks = tasks_for([e for c in todo for e in chunks[c]])
        by_episode = {t.episode: t for t in tasks}
        calls = [(c, setup, episode_jobs([by_episode[e] for e in chunks[c]], modes), spec.collection, settings, modes)
                 for c in todo]
        for c, frame in ctx.executor.map_unordered(_round_chunk, calls):
            store.write(c, chunks[c], frame)
            parts[c] = frame
            progress.advance(len(chunks[c]))
    progress.close()
    return pd.concat([parts[c] for c in range(len(chunks))], ignore_index=True)
