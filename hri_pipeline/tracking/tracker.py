"""MLflow tracking: runs, metrics, tables, figures, datasets and registered models.

This is the only module that imports mlflow. Everything here takes plain Python values.
Reuse works through tags: a dataset or model logged with a content key can be found again by
that key, so a second identical run loads instead of collecting or training.
"""

from __future__ import annotations

import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator, Mapping
from urllib.parse import urlparse

import logging
import warnings

import mlflow
import pandas as pd
from mlflow.entities import RunStatus
from mlflow.exceptions import MlflowException
from mlflow.tracking import MlflowClient

from hri_pipeline.tracking.liveness import is_dead_here, process_tags
from hri_pipeline.tracking.store import check_store, store_lock

DATASET_KEY_TAG = "hri.dataset_key"
MODEL_KEY_TAG = "hri.model_key"
REUSED_FROM_TAG = "hri.reused_from"
"""``hri.reused_from.<registered model>``: the run that trained a model this run reused (where
that model's figures are)."""
CONFIG_KEY_TAG = {"dataset": "hri.dataset_config_key", "model": "hri.model_config_key"}
"""The hash of the configuration alone (a key also covers the code)."""
CODE_TAG = {"dataset": "hri.dataset_code", "model": "hri.model_code"}
"""JSON: module -> fingerprint of the code that made the dataset or model."""
ENV_TRACKING_URI = "MLFLOW_TRACKING_URI"
EXPERIMENT_KIND_TAG = "mlflow.experimentKind"
EXPERIMENT_KIND = "custom_model_development"
"""MLflow 3's UI opens an experiment of this kind on its (training) runs, not the GenAI overview."""

logging.getLogger("mlflow").setLevel(logging.ERROR)
warnings.filterwarnings("ignore", module="mlflow")
os.environ.setdefault("MLFLOW_ENABLE_ARTIFACTS_PROGRESS_BAR", "false")


_URIS_SET_HERE: set[str] = set()
"""URIs this process passed to ``mlflow.set_tracking_uri``, which MLflow also exports as
``MLFLOW_TRACKING_URI``: such a value is ours, not the user's, and must not override config."""


def resolve_tracking_uri(configured: str) -> str:
    """The user's ``MLFLOW_TRACKING_URI`` wins over the configured URI; never leave it unset."""
    from_env = os.environ.get(ENV_TRACKING_URI)
    if from_env and from_env not in _URIS_SET_HERE:
        return from_env
    return configured


class Tracker:
    """A thin, explicit wrapper around one MLflow tracking URI and experiment."""

    def __init__(self, tracking_uri: str, experiment: str, artifact_root: str = "mlartifacts") -> None:
        """Connect to the store; raises ``TrackingError`` (naming the URI) if it cannot be used."""
        self.tracking_uri = resolve_tracking_uri(tracking_uri)
        check_store(self.tracking_uri)
        _URIS_SET_HERE.add(self.tracking_uri)
        mlflow.set_tracking_uri(self.tracking_uri)
        with store_lock(self.tracking_uri):  # a fresh sqlite store migrates its schema on first use
            self.client = MlflowClient(self.tracking_uri)
            self._experiment_id = self._ensure_experiment(experiment, artifact_root)
            self.client.search_registered_models(max_results=1)  # the registry's first use, too
        mlflow.set_experiment(experiment_id=self._experiment_id)
        self.experiment = experiment

    def _ensure_experiment(self, name: str, artifact_root: str) -> str:
        """The experiment's id, created (typed for training runs) unless it exists; another
        process creating it at the same moment is fine."""
        found = self.client.get_experiment_by_name(name)
        if found is None:
            # An explicit artifact root keeps artifacts out of ./mlruns, which MLflow would
            # otherwise mistake for a legacy file store. With a server, its own (proxied)
            # artifact destination is used.
            location = None if self._is_server() else Path(artifact_root).resolve().as_uri()
            try:
                experiment_id = self.client.create_experiment(name, artifact_location=location)
            except MlflowException:  # created meanwhile by a concurrent run
                found = self.client.get_experiment_by_name(name)
                if found is None:
                    raise
                experiment_id = found.experiment_id
        else:
            experiment_id = found.experiment_id
        if (found.tags if found else {}).get(EXPERIMENT_KIND_TAG) != EXPERIMENT_KIND:
            self.client.set_experiment_tag(experiment_id, EXPERIMENT_KIND_TAG, EXPERIMENT_KIND)
        return experiment_id

    def _is_server(self) -> bool:
        return self.tracking_uri.startswith(("http://", "https://"))

    # ---------------------------------------------------------------- runs
    @contextmanager
    def run(self, name: str, tags: Mapping[str, str] | None = None, nested: bool = False) -> Iterator[str]:
        """Start a (possibly nested) run; yields its id. A failure marks the run FAILED. The
        run is tagged with this process, so a later run can tell if it was killed."""
        with mlflow.start_run(run_name=name, nested=nested, tags={**process_tags(), **dict(tags or {})}) as active:
            yield active.info.run_id

    def close_stale_runs(self) -> list[str]:
        """Mark RUNNING runs of this host whose process has died (killed, e.g. by SIGKILL) as
        KILLED; returns their ids. Runs of other hosts are left alone: their liveness cannot
        be seen from here."""
        stale = [
            run.info.run_id
            for run in self.client.search_runs([self._experiment_id], filter_string="attributes.status = 'RUNNING'")
            if is_dead_here(run.data.tags)
        ]
        for run_id in stale:
            self.client.set_terminated(run_id, status=RunStatus.to_string(RunStatus.KILLED))
        return stale

    def parent_runs(self, tags: Mapping[str, str]) -> list[Any]:
        """Top-level runs of the experiment carrying all ``tags`` (oldest first)."""
        condition = " and ".join(f"tags.`{k}` = '{v}'" for k, v in tags.items())
        runs = self.client.search_runs([self._experiment_id], filter_string=condition, order_by=["attributes.start_time ASC"])
        return [r for r in runs if "mlflow.parentRunId" not in r.data.tags]

    def log_params(self, params: Mapping[str, Any]) -> None:
        """Log flattened parameters (values longer than MLflow's limit are truncated)."""
        clean = {k: str(v)[:6000] for k, v in params.items()}
        items = list(clean.items())
        for start in range(0, len(items), 100):
            mlflow.log_params(dict(items[start : start + 100]))

    def log_metrics(self, metrics: Mapping[str, float], step: int | None = None) -> None:
        mlflow.log_metrics({k: float(v) for k, v in metrics.items()}, step=step)

    def set_tags(self, tags: Mapping[str, str]) -> None:
        mlflow.set_tags(dict(tags))

    def log_text(self, text: str, artifact_file: str) -> None:
        mlflow.log_text(text, artifact_file)

    def log_dict(self, data: Mapping[str, Any], artifact_file: str) -> None:
        mlflow.log_dict(dict(data), artifact_file)

    def log_table(self, table: pd.DataFrame, artifact_file: str) -> None:
        """Log a table as CSV (readable anywhere) and as MLflow's JSON table (shown in the UI)."""
        mlflow.log_text(table.to_csv(index=False), artifact_file)
        mlflow.log_table(table, artifact_file.rsplit(".", 1)[0] + ".json")

    def log_figure(self, figure: Any, artifact_file: str) -> None:
        mlflow.log_figure(figure, artifact_file)

    def log_artifacts(self, local_dir: str | Path, artifact_path: str | None = None) -> None:
        """Log every file under ``local_dir`` (e.g. a report and its figures)."""
        mlflow.log_artifacts(str(local_dir), artifact_path)

    def child_runs(self, run_id: str) -> list[Any]:
        """The runs nested in ``run_id`` (oldest first)."""
        return self.client.search_runs([self._experiment_id], filter_string=f"tags.`mlflow.parentRunId` = '{run_id}'",
                                       order_by=["attributes.start_time ASC"])

    def reused_model_runs(self, run_id: str) -> list[str]:
        """The runs that trained the models ``run_id`` reused (its ``hri.reused_from.*`` tags)."""
        tags = self.client.get_run(run_id).data.tags
        return sorted({v for t, v in tags.items() if t.startswith(f"{REUSED_FROM_TAG}.")})

    def artifact_paths(self, run_id: str, folder: str) -> list[str]:
        """The artifact files of ``run_id`` directly in ``folder``."""
        return [f.path for f in self.client.list_artifacts(run_id, folder) if not f.is_dir]

    def download_artifact(self, run_id: str, path: str, destination: str | Path) -> Path:
        """Copy one artifact of ``run_id`` into the directory ``destination``; returns its local path."""
        return Path(self.client.download_artifacts(run_id, path, str(destination)))

    # ------------------------------------------------------------ datasets
    def log_dataset(
        self, frame: pd.DataFrame, name: str, key: str, context: str, target: str | None = None,
        config_key: str | None = None, code: Mapping[str, str] | None = None,
    ) -> None:
        """Log ``frame`` as a Parquet artifact and as an MLflow input dataset tagged with ``key``
        (and, when given, its ``config_key`` and the ``code`` fingerprints that made it)."""
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / f"{name}.parquet"
            frame.to_parquet(path, index=False)
            mlflow.log_artifact(str(path), artifact_path="datasets")
        source = self._dataset_source(f"{mlflow.get_artifact_uri('datasets')}/{name}.parquet")
        dataset = mlflow.data.from_pandas(frame, source=source, name=name, targets=target)
        mlflow.log_input(dataset, context=context, tags={DATASET_KEY_TAG: key})
        mlflow.set_tag(f"{DATASET_KEY_TAG}.{name}", key)
        mlflow.set_tags(_identity_tags("dataset", config_key, code, suffix=f".{name}"))

    def _dataset_source(self, artifact_uri: str) -> Any:
        """Where a logged dataset can be read: the artifact's file URI, or, for artifacts proxied
        by a tracking server (``mlflow-artifacts:``, which MLflow's dataset sources do not
        resolve), the server's HTTP address of that artifact."""
        if not artifact_uri.startswith("mlflow-artifacts:"):
            return artifact_uri
        from mlflow.data.http_dataset_source import HTTPDatasetSource

        parsed = urlparse(artifact_uri)
        server = f"http://{parsed.netloc}" if parsed.netloc else self.tracking_uri.rstrip("/")
        return HTTPDatasetSource(f"{server}/api/2.0/mlflow-artifacts/artifacts/{parsed.path.lstrip('/')}")

    def find_dataset(self, name: str, key: str | None = None, config_key: str | None = None) -> pd.DataFrame | None:
        """The newest tracked dataset ``name`` logged with ``key`` (or with ``config_key``,
        whatever its code), or ``None``."""
        run = self._dataset_run(name, key, config_key)
        if run is None:
            return None
        with tempfile.TemporaryDirectory() as tmp:
            local = self.client.download_artifacts(run.info.run_id, f"datasets/{name}.parquet", tmp)
            return pd.read_parquet(local)

    def dataset_code(self, name: str, config_key: str) -> dict[str, str] | None:
        """The code fingerprints of the newest dataset ``name`` with ``config_key`` ({} if it
        recorded none), or ``None`` if there is no such dataset."""
        run = self._dataset_run(name, None, config_key)
        return None if run is None else json.loads(run.data.tags.get(f"{CODE_TAG['dataset']}.{name}", "{}"))

    def _dataset_run(self, name: str, key: str | None, config_key: str | None) -> Any:
        tag, value = (f"{DATASET_KEY_TAG}.{name}", key) if key is not None else (f"{CONFIG_KEY_TAG['dataset']}.{name}", config_key)
        runs = self.client.search_runs(
            [self._experiment_id],
            filter_string=f"tags.`{tag}` = '{value}' and attributes.status = 'FINISHED'",
            order_by=["attributes.start_time DESC"],
            max_results=1,
        )
        return runs[0] if runs else None

    # -------------------------------------------------------------- models
    def log_model(
        self,
        model: Any,
        registered_name: str,
        key: str,
        feature_names: list[str],
        rules_text: str,
        metadata: Mapping[str, Any] | None = None,
        config_key: str | None = None,
        code: Mapping[str, str] | None = None,
        tags: Mapping[str, str] | None = None,
    ) -> str:
        """Log and register a fitted scikit-learn-compatible model, tagged with ``key`` (and,
        when given, its ``config_key``, ``code`` fingerprints and further version ``tags``);
        returns the version."""
        import mlflow.sklearn  # imported lazily: it is slow to import

        info = mlflow.sklearn.log_model(
            model,
            name="model",
            registered_model_name=registered_name,
            pip_requirements=["scikit-learn", "numpy"],
            serialization_format="cloudpickle",
            metadata={"feature_names": feature_names, **dict(metadata or {})},
        )
        mlflow.log_text(rules_text, "model_rules.txt")
        mlflow.log_dict({"feature_names": feature_names}, "feature_names.json")
        version = str(info.registered_model_version)
        self.client.set_model_version_tag(registered_name, version, MODEL_KEY_TAG, key)
        self.client.set_model_version_tag(registered_name, version, "feature_names", json.dumps(feature_names))
        for tag, value in {**_identity_tags("model", config_key, code), **dict(tags or {})}.items():
            self.client.set_model_version_tag(registered_name, version, tag, value)
        mlflow.set_tag(MODEL_KEY_TAG, key)
        return version

    def find_model(
        self, registered_name: str, key: str | None = None, config_key: str | None = None
    ) -> tuple[Any, str, dict[str, float]] | None:
        """Load the newest registered version of ``registered_name`` tagged with ``key`` (or
        with ``config_key``, whatever its code), with the metrics of the run that trained it; the
        active run is tagged ``hri.reused_from.<registered_name>`` with that run."""
        import mlflow.sklearn

        newest = self._model_version(registered_name, key, config_key)
        if newest is None:
            return None
        model = mlflow.sklearn.load_model(f"models:/{registered_name}/{newest.version}")
        metrics = dict(self.client.get_run(newest.run_id).data.metrics) if newest.run_id else {}
        if newest.run_id and mlflow.active_run() is not None:
            mlflow.set_tag(f"{REUSED_FROM_TAG}.{registered_name}", newest.run_id)
        return model, str(newest.version), metrics

    def model_code(self, registered_name: str, config_key: str) -> dict[str, str] | None:
        """The code fingerprints of the newest version with ``config_key`` ({} if it recorded
        none), or ``None`` if there is no such version."""
        newest = self._model_version(registered_name, None, config_key)
        return None if newest is None else json.loads(newest.tags.get(CODE_TAG["model"], "{}"))

    def _model_version(self, registered_name: str, key: str | None, config_key: str | None) -> Any:
        tag, value = (MODEL_KEY_TAG, key) if key is not None else (CONFIG_KEY_TAG["model"], config_key)
        try:
            versions = self.client.search_model_versions(f"name = '{registered_name}' and tags.`{tag}` = '{value}'")
        except MlflowException:
            return None
        return max(versions, key=lambda v: int(v.version)) if versions else None


def _identity_tags(kind: str, config_key: str | None, code: Mapping[str, str] | None, suffix: str = "") -> dict[str, str]:
    tags = {}
    if config_key is not None:
        tags[CONFIG_KEY_TAG[kind] + suffix] = config_key
    if code is not None:
        tags[CODE_TAG[kind] + suffix] = json.dumps(dict(code), sort_keys=True)
    return tags
