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
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Mapping, Sequence

import numpy as np
import pandas as pd
from hydra.utils import get_class, instantiate

from hri_pipeline.executors import Executor
from hri_pipeline.pipeline.code_fingerprint import fingerprints, target_modules
from hri_pipeline.pipeline.progress import Progress
from hri_pipeline.pipeline.sampling import SPLITS, Distribution, parse_sampler, sample_parameters

MAX_DRAWS = 1000

OUTCOME_COLUMNS = ("duration_s", "success", "failure", "energy_j")

MISSING = "missing"
PARTIAL = "partial: the last chunk of a smaller dataset"

DATA_MODULES = ("hri_pipeline.pipeline.sampling",)
"""Modules that shape every dataset besides the skill's and the world's (with their imports)."""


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
    code_modules: tuple[str, ...] = ()
    """Further modules whose code shapes the dataset (e.g. active collection's committee)."""

    def __post_init__(self) -> None:
        if self.chunk_size < 1:
            raise ValueError(f"collection.chunk_size must be >= 1, got {self.chunk_size}")

    def config_key(self) -> str:
        """A hash of the configuration alone (what ``collection.reuse=any`` matches on)."""
        return content_key(
            {
                "action": self.action,
                "world": self.world,
                "skill": self.skill,
                "sampler": self.sampler,
                "seed": self.seed,
                "chunk_size": self.chunk_size,
                "extra": self.extra,
                **({"valid_starts": True} if hasattr(get_class(self.skill["_target_"]), "start_is_valid") else {}),
            }
        )

    def code(self) -> dict[str, str]:
        """Fingerprints of the code that produces the episodes: the skill's and the world's
        modules, the sampler and what they import of hri_pipeline (noise, controllers, ...)."""
        return fingerprints(target_modules({"world": self.world, "skill": self.skill}) + list(DATA_MODULES) + list(self.code_modules))

    def key(self) -> str:
        """A content hash of configuration and code: same spec and code -> same key -> the same
        tracked dataset; a changed controller gives a new key, hence fresh data."""
        return content_key({"config": self.config_key(), "code": self.code()})


def content_key(payload: Mapping[str, Any]) -> str:
    """A short, stable hash of a JSON-able payload (dataset and model identities)."""
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()[:16]


def run_chunk(spec: CollectionSpec, split: str, chunk: int, n_episodes: int) -> pd.DataFrame:
    """Execute the episodes of one chunk in a fresh world; one row per episode."""
    start = chunk * spec.chunk_size
    stop = min(start + spec.chunk_size, n_episodes)
    return run_episodes(spec, [(index, episode_entropy(spec.seed, split, index)) for index in range(start, stop)])


def episode_entropy(seed: int, split: str, index: int) -> tuple[int, ...]:
    """The seed words of episode ``index`` of ``split`` (``episode_rng``'s generator)."""
    return (seed, SPLITS[split], index)


def run_episodes(spec: CollectionSpec, episodes: Sequence[tuple[int, Sequence[int]]]) -> pd.DataFrame:
    """Execute ``(episode id, seed words)`` pairs in a fresh world, one row per episode: each
    episode's task context and noise come from one generator seeded by its words."""
    rows = []
    with _world_and_skill(spec) as (world, skill, distributions):
        for index, entropy in episodes:
            rng = np.random.default_rng(np.random.SeedSequence(list(entropy)))
            params = draw_episode(skill, world, distributions, rng)
            outcome = skill.execute(world, params, rng)
            rows.append(
                {
                    "episode": index,
                    **params,
                    "duration_s": outcome.duration_s,
                    "success": bool(outcome.success),
                    "failure": outcome.failure or "",
                    "energy_j": outcome.energy_j,
                }
            )
    return pd.DataFrame(rows)


@contextmanager
def _world_and_skill(spec: CollectionSpec) -> Iterator[tuple[Any, Any, tuple[Distribution, ...]]]:
    """A fresh world, the skill and its sampler's distributions; the world is closed after."""
    world = instantiate(dict(spec.world), _convert_="all")
    skill = instantiate(dict(spec.skill), _convert_="all")
    try:
        yield world, skill, parse_sampler(spec.sampler, tuple(skill.parameter_names))
    finally:
        world.close()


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
    return draw_contexts(spec, [episode_entropy(spec.seed, split, i) for i in ids])


def draw_contexts(spec: CollectionSpec, entropies: Sequence[Sequence[int]]) -> list[dict[str, float]]:
    """The task contexts that generators seeded by ``entropies`` draw (valid starts only), as
    ``run_episodes`` draws them before executing."""
    with _world_and_skill(spec) as (world, skill, distributions):
        return [draw_episode(skill, world, distributions, np.random.default_rng(np.random.SeedSequence(list(e)))) for e in entropies]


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
    store: ChunkStore, results: Iterable[tuple[int, pd.DataFrame]], progress: Progress, on_chunk: Callable[[int], None] | None = None
) -> None:
    """Write each ``(chunk, frame)`` as it finishes, advancing ``progress`` (with the simulated
    seconds per wall second) and calling ``on_chunk`` after each."""
    started = time.perf_counter()
    simulated_s = 0.0
    for chunk, frame in results:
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


def _indexed_chunk(spec: CollectionSpec, split: str, chunk: int, n_episodes: int) -> tuple[int, pd.DataFrame]:
    return chunk, run_chunk(spec, split, chunk, n_episodes)
