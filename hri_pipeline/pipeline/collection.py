"""Experience collection: run random episodes of one action in simulation, in chunks.

Episodes are grouped into fixed-size chunks; each chunk runs on the run's executor (a local
worker process or a Ray task) with its own world and is written to disk as soon as it is done
(atomically), so an interrupted collection resumes at the first missing chunk and loses at
most the chunks in flight. Episode ``i`` is seeded by ``(seed, split, i)`` only, so the dataset
is the same for any executor and number of workers. What a worker runs is in ``episodes``.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import Callable, Iterable, Mapping, Sequence

import pandas as pd

from hri_pipeline.executors import Executor
from hri_pipeline.pipeline.episodes import CollectionSpec, Row, _indexed_chunk
from hri_pipeline.pipeline.progress import Progress

OUTCOME_COLUMNS = ("duration_s", "success", "failure", "energy_j")

MISSING = "missing"
PARTIAL = "partial: the last chunk of a smaller dataset"


class ChunkStore:
    """Chunks of one dataset split on disk: ``<root>/<action>/<key>/<split>/chunk_00000.parquet``,
    each with a manifest ``chunk_00000.json`` of its episode ids and the sha256 of its bytes.

    A chunk is accepted only if it holds exactly the episode ids asked for and its bytes hash
    to what its manifest recorded when it was written; a chunk copied over another, truncated,
    torn or without a manifest is collected again."""

    def __init__(self, root: str | Path, spec: CollectionSpec, split: str) -> None:
        self.chunk_size = spec.chunk_size
        self.directory = Path(root) / spec.action / spec.key() / split
        self.directory.mkdir(parents=True, exist_ok=True)

    def path(self, chunk: int) -> Path:
        return self.directory / f"chunk_{chunk:05d}.parquet"

    def manifest_path(self, chunk: int) -> Path:
        return self.path(chunk).with_suffix(".json")

    def episodes(self, chunk: int, n_episodes: int) -> range:
        """The episode ids chunk ``chunk`` holds in a dataset of ``n_episodes``."""
        start = chunk * self.chunk_size
        return range(start, min(start + self.chunk_size, n_episodes))

    def problem(self, chunk: int, episodes: Sequence[int]) -> str | None:
        """Why the stored chunk cannot be used for ``episodes``: None if it can, ``MISSING``,
        ``PARTIAL`` (the last chunk of a smaller dataset) or what is wrong with it."""
        path = self.path(chunk)
        if not path.exists():
            return MISSING
        try:
            manifest = json.loads(self.manifest_path(chunk).read_text())
        except (OSError, ValueError):
            return "no readable manifest"
        if manifest.get("sha256") != _file_sha256(path):
            return "its content does not match the hash recorded when it was written"
        try:
            held = pd.read_parquet(path, columns=["episode"])["episode"].tolist()
        except Exception as error:  # a file that hashes right but is no chunk of ours
            return f"unreadable ({type(error).__name__})"
        if manifest.get("episodes") == held and held == list(episodes)[: len(held)] and len(held) < len(episodes):
            return PARTIAL
        if held != list(episodes) or manifest.get("episodes") != held:
            return f"it holds episodes {_span(held)}, expected {_span(list(episodes))}"
        return None

    def has(self, chunk: int, episodes: Sequence[int]) -> bool:
        return self.problem(chunk, episodes) is None

    def write(self, chunk: int, frame: pd.DataFrame) -> None:
        """Write the chunk and then its manifest, each atomically (a crash between the two
        leaves a chunk whose hash does not match, which is collected again)."""
        tmp = self.path(chunk).with_suffix(f".tmp{os.getpid()}")
        frame.to_parquet(tmp, index=False)
        manifest = {"episodes": [int(e) for e in frame["episode"]], "sha256": _file_sha256(tmp)}
        manifest_tmp = self.manifest_path(chunk).with_suffix(f".json.tmp{os.getpid()}")
        manifest_tmp.write_text(json.dumps(manifest))
        os.replace(tmp, self.path(chunk))
        os.replace(manifest_tmp, self.manifest_path(chunk))

    def read(self, chunks: range) -> pd.DataFrame:
        return pd.concat([pd.read_parquet(self.path(c)) for c in chunks], ignore_index=True)


def _file_sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _span(ids: Sequence[int]) -> str:
    if not ids:
        return "none"
    if list(ids) == list(range(ids[0], ids[0] + len(ids))):
        return f"{ids[0]}-{ids[-1]}"
    return ", ".join(map(str, ids[:8])) + (", ..." if len(ids) > 8 else "")


def collect(
    spec: CollectionSpec,
    split: str,
    n_episodes: int,
    data_dir: str | Path,
    executor: Executor,
    show_progress: bool = True,
    on_chunk: Callable[[int], None] | None = None,
    reuse_chunks: bool = True,
) -> pd.DataFrame:
    """Collect ``n_episodes`` episodes of ``split`` on ``executor``, resuming from the stored
    chunks that pass their checks (all are collected again without ``reuse_chunks``); a stored
    chunk that fails them is named in a warning on stderr and collected again."""
    if n_episodes < 1:
        raise ValueError(f"n_episodes must be >= 1, got {n_episodes}")
    store = ChunkStore(data_dir, spec, split)
    chunks = range(math.ceil(n_episodes / spec.chunk_size))
    todo = list(chunks) if not reuse_chunks else [c for c in chunks if stale(store, c, store.episodes(c, n_episodes))]
    progress = Progress(
        f"collect {spec.action}/{split}",
        total=n_episodes,
        done=n_episodes - sum(len(store.episodes(c, n_episodes)) for c in todo),
        enabled=show_progress,
    )
    if todo:
        write_chunks(store, executor.map_unordered(_indexed_chunk, [(spec, split, c, n_episodes) for c in todo]), progress, on_chunk)
    progress.close()
    return store.read(chunks).sort_values("episode", ignore_index=True)


def write_chunks(
    store: ChunkStore, results: Iterable[tuple[int, Sequence[Row]]], progress: Progress, on_chunk: Callable[[int], None] | None = None
) -> None:
    """Write each ``(chunk, rows)`` as a table as it finishes, advancing ``progress`` (with the
    simulated seconds per wall second) and calling ``on_chunk`` after each."""
    started = time.perf_counter()
    simulated_s = 0.0
    for chunk, rows in results:
        frame = pd.DataFrame(rows)
        store.write(chunk, frame)
        simulated_s += float(frame["duration_s"].sum())
        progress.advance(len(frame), f"{simulated_s / max(time.perf_counter() - started, 1e-9):.0f} sim-s/s")
        if on_chunk is not None:
            on_chunk(chunk)


def stale(store: ChunkStore, chunk: int, episodes: Sequence[int]) -> bool:
    """True if the chunk must be collected (again); warns unless it is missing or partial."""
    problem = store.problem(chunk, episodes)
    if problem not in (None, MISSING, PARTIAL):
        print(f"warning: chunk {store.path(chunk)}: {problem}; collecting it again", file=sys.stderr)
    return problem is not None

