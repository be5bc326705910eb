"""Experience collection: run random episodes of one action in simulation, in chunks.

Episodes are grouped into fixed-size chunks; each chunk runs on the run's executor (a local
worker process or a Ray task) with its own world and is written to disk as soon as it is done
(atomically), so an interrupted collection resumes at the first missing chunk and loses at
most the chunks in flight. Episode ``i`` is seeded by ``(seed, split, i)`` only, so the dataset
is the same for any executor and number of workers.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import pandas as pd
from hydra.utils import get_class, instantiate

from hri_pipeline.executors import Executor
from hri_pipeline.pipeline.progress import Progress
from hri_pipeline.pipeline.sampling import Distribution, episode_rng, parse_sampler, sample_parameters

MAX_DRAWS = 1000

OUTCOME_COLUMNS = ("duration_s", "success", "failure")


@dataclass(frozen=True)
class CollectionSpec:
    """Everything that determines a dataset: world, skill, sampler, seed and chunking."""

    action: str
    world: Mapping[str, Any]
    skill: Mapping[str, Any]
    sampler: Mapping[str, Mapping[str, Any]]
    seed: int
    chunk_size: int = 50
    extra: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.chunk_size < 1:
            raise ValueError(f"collection.chunk_size must be >= 1, got {self.chunk_size}")

    def key(self) -> str:
        """A content hash: same spec -> same key -> the same tracked dataset."""
        payload = json.dumps(
            {
                "action": self.action,
                "world": self.world,
                "skill": self.skill,
                "sampler": self.sampler,
                "seed": self.seed,
                "chunk_size": self.chunk_size,
                "extra": self.extra,
                **({"valid_starts": True} if hasattr(get_class(self.skill["_target_"]), "start_is_valid") else {}),
            },
            sort_keys=True,
            default=str,
        )
        return hashlib.sha256(payload.encode()).hexdigest()[:16]


def run_chunk(spec: CollectionSpec, split: str, chunk: int, n_episodes: int) -> pd.DataFrame:
    """Execute the episodes of one chunk in a fresh world; one row per episode."""
    world = instantiate(dict(spec.world), _convert_="all")
    skill = instantiate(dict(spec.skill), _convert_="all")
    distributions = parse_sampler(spec.sampler, tuple(skill.parameter_names))
    start = chunk * spec.chunk_size
    stop = min(start + spec.chunk_size, n_episodes)
    rows = []
    try:
        for index in range(start, stop):
            rng = episode_rng(spec.seed, split, index)
            params = draw_episode(skill, world, distributions, rng)
            outcome = skill.execute(world, params, rng)
            rows.append(
                {
                    "episode": index,
                    **params,
                    "duration_s": outcome.duration_s,
                    "success": bool(outcome.success),
                    "failure": outcome.failure or "",
                }
            )
    finally:
        world.close()
    return pd.DataFrame(rows)


def draw_episode(skill: Any, world: Any, distributions: tuple[Distribution, ...], rng: np.random.Generator) -> dict[str, float]:
    """Sample a task context and ``reset_to`` it; a skill with ``start_is_valid`` rejects
    impossible starts, which are redrawn from the same generator (so episode ``i`` stays a
    function of its seed)."""
    for _ in range(MAX_DRAWS):
        params = sample_parameters(distributions, rng)
        skill.reset_to(world, params)
        if not hasattr(skill, "start_is_valid") or skill.start_is_valid(world):
            return params
    raise RuntimeError(f"sampler of {skill.name!r}: no valid start in {MAX_DRAWS} draws (is the ball always inside the robot?)")


def draw_episodes(spec: CollectionSpec, split: str, ids: Sequence[int]) -> list[dict[str, float]]:
    """The task contexts of episodes ``ids`` of ``split``, drawn as collection draws them
    (valid starts only), without running them: e.g. the evaluation's random approaches."""
    world = instantiate(dict(spec.world), _convert_="all")
    skill = instantiate(dict(spec.skill), _convert_="all")
    distributions = parse_sampler(spec.sampler, tuple(skill.parameter_names))
    try:
        return [draw_episode(skill, world, distributions, episode_rng(spec.seed, split, i)) for i in ids]
    finally:
        world.close()


class ChunkStore:
    """Chunks of one dataset split on disk: ``<root>/<action>/<key>/<split>/chunk_00000.parquet``."""

    def __init__(self, root: str | Path, spec: CollectionSpec, split: str) -> None:
        self.directory = Path(root) / spec.action / spec.key() / split
        self.directory.mkdir(parents=True, exist_ok=True)

    def path(self, chunk: int) -> Path:
        return self.directory / f"chunk_{chunk:05d}.parquet"

    def has(self, chunk: int, expected_rows: int) -> bool:
        path = self.path(chunk)
        if not path.exists():
            return False
        try:
            return len(pd.read_parquet(path, columns=["episode"])) == expected_rows
        except Exception:  # a torn or foreign file: collect that chunk again
            return False

    def write(self, chunk: int, frame: pd.DataFrame) -> None:
        tmp = self.path(chunk).with_suffix(f".tmp{os.getpid()}")
        frame.to_parquet(tmp, index=False)
        os.replace(tmp, self.path(chunk))

    def read(self, chunks: range) -> pd.DataFrame:
        return pd.concat([pd.read_parquet(self.path(c)) for c in chunks], ignore_index=True)


def collect(
    spec: CollectionSpec,
    split: str,
    n_episodes: int,
    data_dir: str | Path,
    executor: Executor,
    show_progress: bool = True,
    on_chunk: Callable[[int], None] | None = None,
) -> pd.DataFrame:
    """Collect ``n_episodes`` episodes of ``split`` on ``executor`` (resuming from stored chunks)."""
    if n_episodes < 1:
        raise ValueError(f"n_episodes must be >= 1, got {n_episodes}")
    store = ChunkStore(data_dir, spec, split)
    chunks = range(math.ceil(n_episodes / spec.chunk_size))

    def rows_in(chunk: int) -> int:
        return min(spec.chunk_size, n_episodes - chunk * spec.chunk_size)

    # A chunk that was stored for a smaller n (the last, partial one) is collected again.
    todo = [c for c in chunks if not store.has(c, rows_in(c))]
    progress = Progress(
        f"collect {spec.action}/{split}",
        total=n_episodes,
        done=n_episodes - sum(rows_in(c) for c in todo),
        enabled=show_progress,
    )
    started = time.perf_counter()
    simulated_s = 0.0
    if todo:
        for chunk, frame in executor.map_unordered(_indexed_chunk, [(spec, split, c, n_episodes) for c in todo]):
            store.write(chunk, frame)
            simulated_s += float(frame["duration_s"].sum())
            progress.advance(len(frame), f"{simulated_s / max(time.perf_counter() - started, 1e-9):.0f} sim-s/s")
            if on_chunk is not None:
                on_chunk(chunk)
    progress.close()
    return store.read(chunks).sort_values("episode", ignore_index=True)


def _indexed_chunk(spec: CollectionSpec, split: str, chunk: int, n_episodes: int) -> tuple[int, pd.DataFrame]:
    return chunk, run_chunk(spec, split, chunk, n_episodes)
