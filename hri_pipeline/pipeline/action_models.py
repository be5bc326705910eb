"""Make sure the action models a scenario needs exist: reuse tracked ones, else collect and train.

A duration model is identified by a content key over everything that determines it (the
dataset's collection spec, sizes, feature space and learner). A second identical run finds the
registered model version with that key and loads it; a run with a new learner but the same data
reuses the tracked dataset and only trains.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np
import pandas as pd
from hydra.utils import instantiate

from hri_pipeline.models import rules_text
from hri_pipeline.pipeline import plots
from hri_pipeline.pipeline.code_fingerprint import fingerprints, target_modules
from hri_pipeline.pipeline.active_collection import active_spec, collect_active
from hri_pipeline.pipeline.collection import collect
from hri_pipeline.pipeline.episodes import CollectionSpec, content_key
from hri_pipeline.pipeline.context import ActionSpec, RunContext
from hri_pipeline.pipeline.errors import MissingModelError
from hri_pipeline.pipeline.locks import model_lock
from hri_pipeline.pipeline.reuse import Identity, reuse_tracked
from hri_pipeline.pipeline.training import (
    DurationScore,
    curve_sizes,
    fit_duration_model,
    has_stabilised,
    learning_curve,
    score_duration_model,
    successful,
)


@dataclass(frozen=True)
class TrainedModel:
    """A fitted duration model with its feature space and the figures of Table I."""

    action: str
    model: Any
    features: Any
    registered_name: str
    version: str
    metrics: Mapping[str, float]
    reused: bool

    def predictor(self, features: Any | None = None) -> "DurationPredictor":
        """A picklable callable: parameter columns -> predicted duration (vectorised)."""
        return DurationPredictor(self.model, features or self.features)


@dataclass(frozen=True)
class DurationPredictor:
    """Parameter columns -> predicted durations, through a feature space and a fitted model."""

    model: Any
    features: Any

    def __call__(self, columns: Mapping[str, np.ndarray]) -> np.ndarray:
        return np.asarray(self.model.predict(self.features.transform(columns)), dtype=float)


def model_identity(spec: ActionSpec, config: Mapping[str, Any], estimator: Mapping[str, Any]) -> Identity:
    """A model's identity: its dataset's configuration plus ``config``, and the code of its
    data, its feature space and its ``estimator`` (a learner or classifier config)."""
    code = {**spec.collection.code(), **fingerprints(target_modules({"features": spec.features, "estimator": estimator}))}
    return Identity(content_key({"dataset": spec.collection.config_key(), **config}), code)


def duration_model_identity(ctx: RunContext, spec: ActionSpec) -> Identity:
    """A duration model's identity; with ``collection.strategy=active`` its dataset's is the
    active collection's (strategy, settings, committee and their code)."""
    trained_on = dataclasses.replace(spec, collection=training_collection(ctx, spec, active=is_active(ctx)))
    return model_identity(trained_on, {"n_train": spec.n_train, "features": spec.features, "learner": ctx.learner,
                                       "until_stable": ctx.collection.until_stable and ctx.collection.identity()}, ctx.learner)


def is_active(ctx: RunContext) -> bool:
    return ctx.collection.strategy == "active"


def training_collection(ctx: RunContext, spec: ActionSpec, active: bool) -> CollectionSpec:
    """The collection of ``spec``'s training episodes: random, or active (a committee of the
    run's learner over the action's features chooses them)."""
    return active_spec(spec.collection, ctx.collection.active, ctx.learner, spec.features) if active else spec.collection


def find_model(ctx: RunContext, name: str, identity: Identity) -> tuple[Any, str, dict[str, float]] | None:
    """The tracked model ``collection.reuse`` lets this run use (saying why when it retrains)."""
    found, _ = reuse_tracked(ctx.collection.reuse, f"model {name}", identity,
                             lambda **key: ctx.tracker.find_model(name, **key),
                             lambda config_key: ctx.tracker.model_code(name, config_key), "training anew")
    return found


def registered_name(ctx: RunContext, action: str, kind: str = "duration") -> str:
    return f"{ctx.robot}-{action}-{kind}"


def require_training_allowed(ctx: RunContext, name: str, key: str) -> None:
    """A run without the ``train`` stage must not silently collect and train."""
    if not ctx.allow_training:
        raise MissingModelError(
            f"no tracked model {name!r} with key {key} at {ctx.tracker.tracking_uri}; "
            "run with the train stage (e.g. stages=[train,evaluate]) to learn it"
        )


def obtain_dataset(ctx: RunContext, spec: ActionSpec, split: str, n_episodes: int, active: bool = False) -> tuple[pd.DataFrame, bool]:
    """The first ``n_episodes`` of ``split``: from MLflow when tracked, else collected and logged.
    ``active``: training episodes chosen by active collection (``<action>_train_active``)."""
    if active and split != "train":
        raise ValueError(f"active collection chooses training episodes; the {split} split stays random")
    collection = training_collection(ctx, spec, active)
    name = f"{spec.name}_{split}" + ("_active" if active else "")
    identity = Identity(content_key({"collection": collection.config_key(), "split": split, "n": n_episodes}), collection.code())
    tracked, identity = reuse_tracked(ctx.collection.reuse, f"dataset {name}", identity,
                            lambda **key: ctx.tracker.find_dataset(name, **key),
                            lambda config_key: ctx.tracker.dataset_code(name, config_key), "collecting anew")
    collector = collect_active if active else collect
    frame = tracked if tracked is not None else collector(
        collection, split, n_episodes, ctx.data_dir, ctx.executor, ctx.show_progress, reuse_chunks=ctx.collection.reuse != "never")
    ctx.tracker.log_dataset(frame, name, identity.key, context="training" if split == "train" else split, target="duration_s",
                            config_key=identity.config_key, code=identity.code)
    return frame, tracked is not None


def _grow_until_stable(ctx: RunContext, spec: ActionSpec, learner: Any, features: Any, test: pd.DataFrame) -> tuple[pd.DataFrame, list[DurationScore]]:
    """The paper's protocol: add episodes until the test error stabilises (or n_train is reached)."""
    settings = ctx.collection
    scores: list[DurationScore] = []
    n = min(settings.batch_episodes, spec.n_train)
    fresh = settings.reuse == "never"  # chunks of this run's earlier rounds are reused
    while True:
        train = collect(spec.collection, "train", n, ctx.data_dir, ctx.executor, ctx.show_progress, reuse_chunks=not fresh)
        fresh = False
        scores.append(score_duration_model(fit_duration_model(learner, features, train), features, test, n))
        if n >= spec.n_train or has_stabilised([s.mae_s for s in scores], settings.tolerance, settings.patience):
            return train, scores
        n = min(n + settings.batch_episodes, spec.n_train)


def ensure_duration_model(ctx: RunContext, spec: ActionSpec) -> TrainedModel:
    """Load the tracked duration model for ``spec``, or collect, train, log and register it
    (once: a concurrent run on the same ``data_dir`` waits for it, then reuses it)."""
    with model_lock(ctx.data_dir, "duration", duration_model_identity(ctx, spec).key):
        return _ensure_duration_model(ctx, spec)


def _ensure_duration_model(ctx: RunContext, spec: ActionSpec) -> TrainedModel:
    features = instantiate(dict(spec.features), _convert_="all")
    name = registered_name(ctx, spec.name)
    identity = duration_model_identity(ctx, spec)
    key = identity.key
    found = find_model(ctx, name, identity)
    if found is not None:
        model, version, metrics = found
        return TrainedModel(spec.name, model, features, name, version, metrics, reused=True)
    require_training_allowed(ctx, name, key)

    learner = instantiate(dict(ctx.learner), _convert_="all")
    with ctx.tracker.run(f"{ctx.robot}.{spec.name} duration model", nested=True, tags={"action": spec.name, "robot": ctx.robot}):
        ctx.tracker.log_params({"action": spec.name, "n_train": spec.n_train, "features": spec.features, "learner": ctx.learner})
        test, _ = obtain_dataset(ctx, spec, "test", spec.n_test)
        if ctx.collection.until_stable:
            train, stable_scores = _grow_until_stable(ctx, spec, learner, features, test)
            ctx.tracker.log_dataset(train, f"{spec.name}_train", key, context="training", target="duration_s")
            for s in stable_scores:
                ctx.tracker.log_metrics({"collect/stability_mae_s": s.mae_s}, step=s.n_train)
        else:
            train, _ = obtain_dataset(ctx, spec, "train", spec.n_train, active=is_active(ctx))

        started = time.perf_counter()
        model = fit_duration_model(learner, features, train)
        fit_time_s = time.perf_counter() - started
        score = score_duration_model(model, features, test, len(train))
        curve = learning_curve(learner, features, train, test, curve_sizes(len(train)))
        metrics = {
            "collect/n_train": len(train),
            "collect/n_test": len(test),
            "collect/success_rate": float(train["success"].mean()),
            "collect/sim_time_s": float(train["duration_s"].sum()),
            "train/mean_duration_s": float(successful(train)["duration_s"].mean()),
            "train/test_mean_duration_s": score.mean_duration_s,
            "train/mae_s": score.mae_s,
            "train/relative_mae": score.relative_mae,
            "train/fit_time_s": fit_time_s,
        }
        ctx.tracker.log_metrics(metrics)
        for point in curve:
            ctx.tracker.log_metrics({"train/curve_mae_s": point.mae_s, "train/curve_relative_mae": point.relative_mae}, step=point.n_train)
        _log_model_figures(ctx, spec, model, features, test, curve, score)
        version = ctx.tracker.log_model(
            model, name, key, list(features.names), rules_text(model, list(features.names)), metadata={"action": spec.name},
            config_key=identity.config_key, code=identity.code,
        )
    return TrainedModel(spec.name, model, features, name, version, metrics, reused=False)


def _log_model_figures(ctx: RunContext, spec: ActionSpec, model: Any, features: Any, test: pd.DataFrame, curve: list[DurationScore], score: DurationScore) -> None:
    figure = plots.learning_curve_plot([c.n_train for c in curve], [c.mae_s for c in curve], score.mean_duration_s, f"{ctx.robot} {spec.name}: learning curve")
    ctx.tracker.log_figure(figure, f"figures/{spec.name}_learning_curve.png")
    plots.close(figure)
    rows = successful(test)
    observed = rows["duration_s"].to_numpy(float)
    predicted = np.asarray(model.predict(features.transform(rows)), dtype=float)
    figure = plots.predicted_vs_observed(observed, predicted, f"{spec.name}: test MAE {score.mae_s:.3f} s")
    ctx.tracker.log_figure(figure, f"figures/{spec.name}_predicted_vs_observed.png")
    plots.close(figure)
    if "vary" in spec.plot:  # a duration plot; `plot.regions` is the failure model's figure
        p = spec.plot
        figure = plots.prediction_over_parameter(
            DurationPredictor(model, features), p["vary"], float(p["low"]), float(p["high"]),
            dict(p.get("fixed", {})), f"{ctx.robot} {spec.name}", p.get("label"),
        )
        ctx.tracker.log_figure(figure, f"figures/{spec.name}_prediction_over_{p['vary']}.png")
        plots.close(figure)
