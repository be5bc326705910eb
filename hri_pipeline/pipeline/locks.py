"""Inter-process locks in the chunk cache: concurrent runs on one ``data_dir`` that need the
same model train and register it once (the others wait, then reuse it)."""

from __future__ import annotations

from pathlib import Path

from filelock import FileLock


def model_lock(data_dir: str | Path, kind: str, key: str) -> FileLock:
    """The lock of the model with content ``key`` (``kind``: duration, failure)."""
    directory = Path(data_dir) / ".locks"
    directory.mkdir(parents=True, exist_ok=True)
    return FileLock(str(directory / f"{kind}-{key}.lock"))
