"""Energy models: an action's energy (``energy_j``, the work of its drives, ``sim.energy``)
learned like its duration: from the same training and test episodes, with the same feature
space and learner (a model tree by default), on successful episodes. Tracked and reused like
a duration model (registered as ``<robot>-<action>-energy``)."""

from __future__ import annotations

from hydra.utils import instantiate

from hri_pipeline.models import rules_text
from hri_pipeline.pipeline.action_models import (
    TrainedModel, duration_model_identity, find_model, is_active, obtain_dataset, registered_name, require_training_allowed,
)
from hri_pipeline.pipeline.episodes import content_key
from hri_pipeline.pipeline.context import ActionSpec, RunContext
from hri_pipeline.pipeline.locks import model_lock
from hri_pipeline.pipeline.reuse import Identity
from hri_pipeline.pipeline.training import fit_duration_model, score_duration_model, successful

TARGET = "energy_j"


def energy_model_identity(ctx: RunContext, spec: ActionSpec) -> Identity:
    """The duration model's identity with the energy as its target."""
    duration = duration_model_identity(ctx, spec)
    return Identity(content_key({"duration_model": duration.config_key, "target": TARGET}), duration.code)


def ensure_energy_model(ctx: RunContext, spec: ActionSpec) -> TrainedModel:
    """Load the tracked energy model for ``spec``, or fit, log and register it on the
    duration model's datasets (collected if they are not tracked yet)."""
    identity = energy_model_identity(ctx, spec)
    with model_lock(ctx.data_dir, "energy", identity.key):
        features = instantiate(dict(spec.features), _convert_="all")
        name = registered_name(ctx, spec.name, "energy")
        found = find_model(ctx, name, identity)
        if found is not None:
            model, version, metrics = found
            return TrainedModel(spec.name, model, features, name, version, metrics, reused=True)
        require_training_allowed(ctx, name, identity.key)
        learner = instantiate(dict(ctx.learner), _convert_="all")
        with ctx.tracker.run(f"{ctx.robot}.{spec.name} energy model", nested=True, tags={"action": spec.name, "robot": ctx.robot}):
            test, _ = obtain_dataset(ctx, spec, "test", spec.n_test)
            train, _ = obtain_dataset(ctx, spec, "train", spec.n_train, active=is_active(ctx))
            model = fit_duration_model(learner, features, train, target=TARGET)
            score = score_duration_model(model, features, test, len(train), target=TARGET)
            metrics = {
                "energy/n_train": len(train),
                "energy/mean_j": float(successful(train)[TARGET].mean()),
                "energy/test_mean_j": score.mean_duration_s,
                "energy/mae_j": score.mae_s,
                "energy/relative_mae": score.relative_mae,
            }
            ctx.tracker.log_metrics(metrics)
            version = ctx.tracker.log_model(
                model, name, identity.key, list(features.names), rules_text(model, list(features.names)),
                metadata={"action": spec.name, "target": TARGET}, config_key=identity.config_key, code=identity.code,
            )
        return TrainedModel(spec.name, model, features, name, version, metrics, reused=False)
