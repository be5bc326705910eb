"""What a collection worker runs: the episodes of a ``CollectionSpec`` in a fresh world, as
plain rows (one dict per episode).

It imports no pandas, so that a worker process starts sooner (pandas is a third of a worker's
imports); ``collection`` turns the rows into tables and stores them.
"""

from __future__ import annotations

import hashlib
import json
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Iterator, Mapping, Sequence

import numpy as np
from hydra.utils import get_class, instantiate

from hri_pipeline.pipeline.code_fingerprint import fingerprints, target_modules
from hri_pipeline.pipeline.sampling import SPLITS, Distribution, parse_sampler, sample_parameters

MAX_DRAWS = 1000

Row = dict[str, Any]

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


def run_chunk(spec: CollectionSpec, split: str, chunk: int, n_episodes: int) -> list[Row]:
    """Execute the episodes of one chunk in a fresh world; one row per episode."""
    start = chunk * spec.chunk_size
    stop = min(start + spec.chunk_size, n_episodes)
    return run_episodes(spec, [(index, episode_entropy(spec.seed, split, index)) for index in range(start, stop)])


def episode_entropy(seed: int, split: str, index: int) -> tuple[int, ...]:
    """The seed words of episode ``index`` of ``split`` (``episode_rng``'s generator)."""
    return (seed, SPLITS[split], index)


def run_episodes(spec: CollectionSpec, episodes: Sequence[tuple[int, Sequence[int]]]) -> list[Row]:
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
    return rows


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


def _indexed_chunk(spec: CollectionSpec, split: str, chunk: int, n_episodes: int) -> tuple[int, list[Row]]:
    """The executor's task: chunk ``chunk`` of ``split``, with its index."""
    return chunk, run_chunk(spec, split, chunk, n_episodes)
