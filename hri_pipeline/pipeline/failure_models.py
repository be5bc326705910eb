"""Failure prediction (paper Sec. II-C.2, Table II): a classifier of success learned from the
robot's own executions, tracked and reused like the duration models."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, Mapping

import numpy as np
import pandas as pd
from hydra.utils import instantiate
from sklearn.base import clone

from hri_pipeline.models import CompiledTrees, rules_text
from hri_pipeline.pipeline import failure_plots
from hri_pipeline.pipeline.action_models import find_model, model_identity, obtain_dataset, registered_name, require_training_allowed
from hri_pipeline.pipeline.context import ActionSpec, RunContext
from hri_pipeline.pipeline.locks import model_lock
from hri_pipeline.pipeline.reuse import Identity


@dataclass(frozen=True)
class SuccessPredictor:
    """Parameter columns -> True where the action is predicted to succeed (vectorised).

    With ``min_probability`` above 0.5 a point counts as a success only where the classifier
    is that sure (for a tree: the share of successes in its leaf). With ``margins`` (parameter
    -> +-delta) it must also be predicted to succeed with each of those parameters moved by
    its delta: a step starts wherever the previous one ended within its goal tolerance, so an
    optimised subgoal must not sit on the border of the predicted-success region. With
    ``laplace`` a tree's leaf share s/n becomes (s + 1) / (n + 2): a small pure leaf (5 of 5)
    is less sure than a large one (50 of 50), and an optimiser drawn to the region's border,
    where leaves are small, cannot lean on it."""

    model: Any
    features: Any
    min_probability: float = 0.5
    margins: Mapping[str, float] = field(default_factory=dict)
    laplace: bool = False
    failure_cost_s: float = 0.0
    """What a failure costs (s): ``assess`` prices a point at (1 - success probability) times
    this, so refinement weighs a faster but riskier subgoal against a safer one."""

    def relaxed(self, step: float = 0.1) -> "SuccessPredictor | None":
        """The next weaker check, for when no candidate passes this one: first without the
        margins, then ``step`` less sure at a time down to the classifier's plain verdict
        (which also drops the Laplace correction); None once it is plain."""
        if self.margins:
            return replace(self, margins={})
        if self.min_probability > 0.5 + 1e-9:
            return replace(self, min_probability=max(0.5, self.min_probability - step))
        if self.laplace:
            return replace(self, laplace=False)
        return None

    def __call__(self, columns: Mapping[str, np.ndarray]) -> np.ndarray:
        return self._passed_and_least_share(columns)[0]

    def assess(self, columns: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """The verdict and the expected seconds lost to failure (at the least sure margin; a
        rejected row's is priced at the point alone: refinement never runs it)."""
        passed, least = self._passed_and_least_share(columns)
        return passed, self.failure_cost_s * (1.0 - least)

    def _passed_and_least_share(self, columns: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """Per row: whether it passes at the point and at every margin, and its least success
        share. The margins are asked about only the rows that pass at the point (the others
        fail whatever the margins say), in one classifier call for all of them."""
        n = len(next(iter(columns.values())))
        point = {k: v if np.ndim(v) == 1 else np.broadcast_to(np.asarray(v, dtype=float), (n,)) for k, v in columns.items()}
        least = np.asarray(self._shares(point), dtype=float)
        passed = self._verdict(least)
        rows = np.flatnonzero(passed)
        if not self.margins or not len(rows):
            return passed, least
        shifts = [(name, sign * float(delta)) for name, delta in self.margins.items() for sign in (-1.0, 1.0)]
        m = len(rows)
        stacked = {k: np.tile(np.asarray(v[rows], dtype=float), len(shifts)) for k, v in point.items()}
        for i, (name, shift) in enumerate(shifts):
            stacked[name][i * m : (i + 1) * m] += shift
        shifted = np.asarray(self._shares(stacked), dtype=float).reshape(len(shifts), m)
        least[rows] = np.minimum(least[rows], shifted.min(axis=0))
        passed[rows] = self._verdict(shifted).all(axis=0)
        return passed, least

    def _verdict(self, share: np.ndarray) -> np.ndarray:
        if self.min_probability <= 0.5 and not self.laplace:
            return share > 0.5  # predict(): the first class (False) wins a tie
        return share >= self.min_probability

    def _shares(self, columns: Mapping[str, np.ndarray]) -> np.ndarray:
        """The classifier's success probability per row (a plain verdict as 0 / 1 where it
        has no probabilities or only its verdict is asked for)."""
        X = self.features.transform(columns)
        classes = list(self.model.classes_)
        if True not in classes:
            return np.zeros(len(X))
        trees = self._compiled
        if self.laplace and trees is None:
            raise TypeError(f"laplace success estimates need a decision tree or forest, not {type(self.model).__name__}")
        if trees is not None:  # the optimiser's hot path: the leaves read directly, as predict_proba would
            return trees.shares(X, self.laplace)
        if not hasattr(self.model, "predict_proba") or (self.min_probability <= 0.5 and not self.failure_cost_s):
            return np.asarray(self.model.predict(X)).astype(float)
        return self.model.predict_proba(X)[:, classes.index(True)]

    @cached_property
    def _compiled(self) -> CompiledTrees | None:
        """The model's trees compiled for the success class (None: not a tree or forest)."""
        return CompiledTrees.of(self.model, True)


@dataclass(frozen=True)
class TrainedClassifier:
    action: str
    model: Any
    features: Any
    version: str
    metrics: Mapping[str, float]
    reused: bool

    def predictor(
        self, min_probability: float = 0.5, margins: Mapping[str, float] | None = None, laplace: bool = False,
        failure_cost_s: float = 0.0,
    ) -> SuccessPredictor:
        return SuccessPredictor(self.model, self.features, min_probability, dict(margins or {}), laplace, failure_cost_s)

    def guard(self, settings: Any, priced: bool = True) -> SuccessPredictor:
        """The check refinement uses, from a scenario's ``CheckSettings``; without ``priced``
        it marks INVALID choices only, with it it also prices their risk."""
        return self.predictor(settings.min_success_probability, settings.margins, settings.laplace,
                              settings.failure_cost_s if priced else 0.0)


def confusion_table(observed_success: np.ndarray, predicted_success: np.ndarray) -> pd.DataFrame:
    """Table II: percentages of all test episodes, rows predicted, columns observed."""
    n = len(observed_success)
    cells = {}
    for p_name, p in (("Fail", False), ("Success", True)):
        cells[p_name] = {o_name: 100.0 * np.sum((predicted_success == p) & (observed_success == o)) / n
                         for o_name, o in (("Fail", False), ("Success", True))}
    table = pd.DataFrame(cells).T
    table.index.name = "predicted"
    table["total_predicted"] = table.sum(axis=1)
    table.loc["total_observed"] = table.sum(axis=0)
    return table.round(1).reset_index()


def classification_metrics(observed_success: np.ndarray, predicted_success: np.ndarray) -> dict[str, float]:
    fail_obs, fail_pred = ~observed_success, ~predicted_success
    true_fail = np.sum(fail_obs & fail_pred)
    return {
        "failure/accuracy": float(np.mean(observed_success == predicted_success)),
        "failure/precision_fail": float(true_fail / max(np.sum(fail_pred), 1)),
        "failure/recall_fail": float(true_fail / max(np.sum(fail_obs), 1)),
        "failure/observed_fail_rate": float(np.mean(fail_obs)),
        "failure/predicted_fail_rate": float(np.mean(fail_pred)),
    }


def failure_model_identity(ctx: RunContext, spec: ActionSpec) -> Identity:
    classifier = spec.classifier or ctx.classifier
    return model_identity(spec, {"n_train": spec.n_train, "n_test": spec.n_test, "features": spec.features,
                                      "classifier": classifier}, classifier)


def ensure_failure_model(ctx: RunContext, spec: ActionSpec) -> TrainedClassifier:
    """Load the tracked failure model of ``spec`` or collect, train, log and register it
    (once: a concurrent run on the same ``data_dir`` waits for it, then reuses it)."""
    with model_lock(ctx.data_dir, "failure", failure_model_identity(ctx, spec).key):
        return _ensure_failure_model(ctx, spec)


def fit_classifier(ctx: RunContext, spec: ActionSpec, train: pd.DataFrame) -> tuple[Any, Any]:
    """``spec``'s classifier (its own, else the run's) fitted on ``train``, and its feature space."""
    features = instantiate(dict(spec.features), _convert_="all")
    model = clone(instantiate(dict(spec.classifier or ctx.classifier), _convert_="all"))
    return model.fit(features.transform(train), train["success"].to_numpy(bool)), features


def _ensure_failure_model(ctx: RunContext, spec: ActionSpec) -> TrainedClassifier:
    name = registered_name(ctx, spec.name, "failure")
    classifier = spec.classifier or ctx.classifier
    identity = failure_model_identity(ctx, spec)
    key = identity.key
    found = find_model(ctx, name, identity)
    if found is not None:
        model, version, metrics = found
        return TrainedClassifier(spec.name, model, instantiate(dict(spec.features), _convert_="all"), version, metrics, reused=True)
    require_training_allowed(ctx, name, key)
    with ctx.tracker.run(f"{ctx.robot}.{spec.name} failure model", nested=True, tags={"action": spec.name, "robot": ctx.robot}):
        ctx.tracker.log_params({"action": spec.name, "n_train": spec.n_train, "n_test": spec.n_test,
                                "features": spec.features, "classifier": classifier})
        train, _ = obtain_dataset(ctx, spec, "train", spec.n_train)
        test, _ = obtain_dataset(ctx, spec, "test", spec.n_test)
        model, features = fit_classifier(ctx, spec, train)
        observed = test["success"].to_numpy(bool)
        predicted = np.asarray(model.predict(features.transform(test))).astype(bool)
        metrics = {**classification_metrics(observed, predicted), "collect/n_train": len(train), "collect/n_test": len(test)}
        ctx.tracker.log_metrics(metrics)
        table = confusion_table(observed, predicted)
        ctx.tracker.log_table(table, f"tables/table_II_{spec.name}.csv")
        if spec.plot.get("regions"):
            figure = failure_plots.regions_figure(SuccessPredictor(model, features), spec.plot["regions"], f"{ctx.robot} {spec.name}")
            ctx.tracker.log_figure(figure, f"figures/{spec.name}_failure_regions.png")
            failure_plots.close(figure)
        figure = failure_plots.confusion_figure(table, f"{spec.name}: {100 * metrics['failure/accuracy']:.1f} % correct")
        ctx.tracker.log_figure(figure, f"figures/{spec.name}_confusion.png")
        failure_plots.close(figure)
        version = ctx.tracker.log_model(model, name, key, list(features.names), rules_text(model, list(features.names)),
                                        metadata={"action": spec.name, "kind": "failure"},
                                        config_key=identity.config_key, code=identity.code)
    return TrainedClassifier(spec.name, model, features, version, metrics, reused=False)
