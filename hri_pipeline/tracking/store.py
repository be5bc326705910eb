"""Checks and locks for a tracking store, before MLflow touches it.

- An HTTP tracking server must answer ``/health`` within seconds; otherwise the run stops with
  an error naming the URI, instead of MLflow retrying for minutes.
- A sqlite store must lie in an existing directory (MLflow would create it silently).
- A fresh sqlite store is initialised by MLflow's alembic migrations on first use; two
  processes doing that at once corrupt each other's schema. ``store_lock`` serialises that
  first use (and experiment creation) between processes through a lock file beside the db.
"""

from __future__ import annotations

from contextlib import nullcontext
from pathlib import Path
from typing import ContextManager
from urllib.parse import urlparse

import requests
from filelock import FileLock

from hri_pipeline.tracking.errors import TrackingConfigError, TrackingUnavailableError

HEALTH_TIMEOUT_S = (5.0, 10.0)
"""(connect, read) timeouts of the health probe: an unreachable server fails in seconds."""


def sqlite_path(uri: str) -> Path | None:
    """The database file of a ``sqlite:///`` URI (None for other stores or an in-memory db):
    ``sqlite:///mlflow.db`` is relative to the working directory, ``sqlite:////abs/x.db`` absolute."""
    if not uri.startswith("sqlite:///"):
        return None
    rest = uri[len("sqlite:///") :].split("?", 1)[0]
    return None if rest in ("", ":memory:") else Path(rest)


def check_store(uri: str) -> None:
    """Raise a ``TrackingError`` naming ``uri`` if the store cannot be used."""
    scheme = urlparse(uri).scheme
    if scheme in ("http", "https"):
        _check_server(uri)
    path = sqlite_path(uri)
    if path is not None and not path.parent.is_dir():
        raise TrackingConfigError(
            uri,
            f"tracking URI {uri}: directory {path.parent} does not exist "
            "(create it, or set tracking.tracking_uri / MLFLOW_TRACKING_URI to another store)",
        )


def _check_server(uri: str) -> None:
    health = uri.rstrip("/") + "/health"
    try:
        response = requests.get(health, timeout=HEALTH_TIMEOUT_S)
    except requests.RequestException as error:
        raise TrackingUnavailableError(
            uri, f"tracking server {uri} is not reachable ({type(error).__name__}: {error}); "
            "start it (README: Scale-out / lab set-up) or point tracking.tracking_uri / MLFLOW_TRACKING_URI elsewhere"
        ) from error
    if response.status_code != 200:
        raise TrackingUnavailableError(
            uri, f"tracking server {uri} answered {health} with HTTP {response.status_code}: is it an MLflow tracking server?"
        )


def store_lock(uri: str) -> ContextManager[object]:
    """An inter-process lock for first use of a sqlite store (a no-op for other stores)."""
    path = sqlite_path(uri)
    return nullcontext() if path is None else FileLock(str(path.with_name(path.name + ".lock")))
