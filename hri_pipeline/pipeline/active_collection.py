"""Active experience collection: rounds of episodes where a committee of models disagrees.

Round 0 is the split's first ``initial_episodes`` random episodes (the random strategy's own
episodes 0, 1, ...). Every later round fits a committee of ``committee_size`` copies of the
action's learner, each on a bootstrap resample of the successful episodes so far (a bagged
ensemble, whose spread estimates the model's variance: query by committee), draws
``pool_size`` candidate task contexts from the action's sampler and runs ``batch_episodes`` of
them, chosen by the members' disagreement (the standard deviation of their predicted
durations). Candidates come from the sampler, so the data stays within the declared task
distribution; the test split stays random.

``selection: proportional`` (the default) draws the round's episodes with probability
proportional to the disagreement. The pool follows the task distribution p(x), so episodes are
then collected with density p(x) times the model's spread at x, as an optimal allocation of a
sampling budget to strata of unequal variance (Neyman) would. ``greedy`` takes the most
disagreed candidates; it concentrates every round where the durations are erratic (goto_pose:
short drives, whose error under a model of 750 random episodes was 4x the test set's) and
which are rare at test time, and did worse than random on goto_pose in development.

Determinism: candidate ``j`` of round ``r`` draws its task context and its execution noise from
one generator seeded by ``(seed, split, r, j, ACTIVE_STREAM)``; round ``r``'s bootstrap and
selection from one seeded by ``(seed, split, r, ROUND_STREAM)``. A round is chosen from the
data read back from the chunks of the rounds before it, so the dataset is the same for any
executor and number of workers. Each round's chunks are written as they finish (under the
dataset's key, which hashes the strategy, its settings and the committee's learner and
features, and their code); an interrupted run refits the same committees on the stored rounds,
chooses the same episodes and runs only the chunks that are missing.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Literal, Mapping, Protocol, Sequence

import numpy as np
import pandas as pd
from hydra.utils import instantiate
from sklearn.base import clone

from hri_pipeline.executors import Executor
from hri_pipeline.pipeline.code_fingerprint import target_modules
from hri_pipeline.pipeline.collection import ChunkStore, stale, write_chunks
from hri_pipeline.pipeline.episodes import CollectionSpec, Row, draw_contexts, episode_entropy, run_episodes
from hri_pipeline.pipeline.progress import Progress
from hri_pipeline.pipeline.sampling import SPLITS
from hri_pipeline.pipeline.settings import Interval, bounded
from hri_pipeline.pipeline.training import successful

ACTIVE_STREAM = 0xAC71
"""The last seed word of a candidate's generator: no random episode's generator has it."""
ROUND_STREAM = 0xC0111
"""The last seed word of a round's generator (its committee's bootstrap, then its selection)."""
STRATEGIES = ("random", "active")
CODE_MODULES = ("hri_pipeline.pipeline.active_collection",)
"""Modules whose code shapes an active dataset besides the skill's, the world's and the
committee's learner and features (and what they import)."""


@dataclass(frozen=True)
class ActiveSettings:
    """``collection.active``: how an active collection chooses its episodes."""

    initial_episodes: int = bounded(Interval(2), 50)
    """Random episodes the first committee is fitted on."""
    batch_episodes: int = bounded(Interval(1), 25)
    """Episodes chosen per round."""
    pool_size: int = bounded(Interval(1), 500)
    """Candidate task contexts drawn from the sampler per round."""
    committee_size: int = bounded(Interval(2), 8)
    """Bootstrap models whose disagreement ranks the candidates."""
    selection: Literal["proportional", "greedy"] = "proportional"
    """``proportional``: draw the round's episodes with probability proportional to the
    disagreement; ``greedy``: take the most disagreed candidates."""

    def __post_init__(self) -> None:
        if self.pool_size < self.batch_episodes:
            raise ValueError(
                f"pool_size ({self.pool_size}) must be >= batch_episodes ({self.batch_episodes}): "
                "a round chooses its episodes among the pool's candidates"
            )


class Predictor(Protocol):
    def predict(self, X: np.ndarray) -> np.ndarray: ...


def disagreement(committee: Sequence[Predictor], X: np.ndarray) -> np.ndarray:
    """Per row of ``X``: the standard deviation of the members' predictions."""
    predictions = np.stack([np.asarray(member.predict(X), dtype=float) for member in committee])
    return predictions.std(axis=0)


def select_by_disagreement(
    committee: Sequence[Predictor], X: np.ndarray, k: int, rng: np.random.Generator | None = None
) -> np.ndarray:
    """``k`` row indices of ``X``, in the order chosen.

    Without ``rng`` (``greedy``): the rows the committee disagrees on most, most disagreed
    first (ties: the lower index first). With ``rng`` (``proportional``): ``k`` rows drawn
    without replacement with probability proportional to the disagreement (Efraimidis-Spirakis
    keys ``u ** (1 / d)``, so the first ``j`` of ``k`` draws are the draws of ``j``); rows the
    committee agrees on come last."""
    if len(committee) < 2:
        raise ValueError(f"a committee needs at least 2 members to disagree, got {len(committee)}")
    spread = disagreement(committee, X)
    if rng is None:
        return np.argsort(-spread, kind="stable")[:k]
    with np.errstate(divide="ignore"):
        keys = np.where(spread > 0, np.log(rng.random(len(spread))) / spread, -np.inf)
    return np.argsort(-keys, kind="stable")[:k]


def fit_committee(learner: Any, features: Any, data: pd.DataFrame, size: int, rng: np.random.Generator, target: str = "duration_s") -> list[Any]:
    """``size`` clones of ``learner``, each fitted on a bootstrap resample of ``data``'s
    successful episodes."""
    rows = successful(data)
    if len(rows) < 2:
        raise ValueError(f"only {len(rows)} successful episodes: cannot fit a committee")
    X, y = features.transform(rows), rows[target].to_numpy(float)
    members = []
    for _ in range(size):
        sample = rng.integers(0, len(rows), size=len(rows))
        members.append(clone(learner).fit(X[sample], y[sample]))
    return members


def candidate_entropy(seed: int, split: str, round_: int, candidate: int) -> tuple[int, ...]:
    """The seed words of candidate ``candidate`` of round ``round_`` (round 0: the random
    episodes, so its candidates are the random strategy's episodes)."""
    if round_ == 0:
        return episode_entropy(seed, split, candidate)
    return (seed, SPLITS[split], round_, candidate, ACTIVE_STREAM)


def active_spec(spec: CollectionSpec, settings: ActiveSettings, learner: Mapping[str, Any], features: Mapping[str, Any]) -> CollectionSpec:
    """``spec`` for an active collection: its key hashes the strategy, its settings and the
    committee (learner, features) and their code, so it never shares chunks or datasets with
    a random collection or another active one."""
    committee = {"learner": dict(learner), "features": dict(features)}
    return dataclasses.replace(
        spec,
        extra={**spec.extra, "strategy": "active", "active": dataclasses.asdict(settings), "committee": committee},
        code_modules=tuple(spec.code_modules) + CODE_MODULES + tuple(target_modules(committee)),
    )


def collect_active(
    spec: CollectionSpec,
    split: str,
    n_episodes: int,
    data_dir: str | Path,
    executor: Executor,
    show_progress: bool = True,
    on_chunk: Callable[[int], None] | None = None,
    reuse_chunks: bool = True,
) -> pd.DataFrame:
    """``n_episodes`` episodes of ``split`` chosen round by round (``spec`` from ``active_spec``).

    The frame has the columns of a random collection, with ``episode`` the row's place in the
    dataset, plus ``round`` and ``candidate`` (which candidate of its round it was). The first
    n rows of a larger collection are the collection of n (a round cut short takes its most
    disagreed candidates first)."""
    if n_episodes < 1:
        raise ValueError(f"n_episodes must be >= 1, got {n_episodes}")
    settings = ActiveSettings(**spec.extra["active"])
    learner = instantiate(dict(spec.extra["committee"]["learner"]), _convert_="all")
    features = instantiate(dict(spec.extra["committee"]["features"]), _convert_="all")
    progress = Progress(f"collect {spec.action}/{split} (active)", total=n_episodes, enabled=show_progress)
    fresh = not reuse_chunks

    def run_round(round_: int, candidates: Sequence[int]) -> pd.DataFrame:
        frame = _collect_round(spec, split, round_, candidates, data_dir, executor, progress, on_chunk, fresh)
        return frame.assign(round=round_, candidate=frame["episode"])

    data = run_round(0, range(min(settings.initial_episodes, n_episodes)))
    round_ = 1
    while len(data) < n_episodes:
        k = min(settings.batch_episodes, n_episodes - len(data))
        round_rng = np.random.default_rng(np.random.SeedSequence([spec.seed, SPLITS[split], round_, ROUND_STREAM]))
        committee = fit_committee(learner, features, data, settings.committee_size, round_rng)
        pool = pd.DataFrame(draw_contexts(spec, [candidate_entropy(spec.seed, split, round_, j) for j in range(settings.pool_size)]))
        chosen = select_by_disagreement(committee, features.transform(pool), k, round_rng if settings.selection == "proportional" else None)
        data = pd.concat([data, run_round(round_, [int(j) for j in chosen])], ignore_index=True)
        round_ += 1
    progress.close()
    return data.assign(episode=np.arange(len(data)))


def _collect_round(
    spec: CollectionSpec,
    split: str,
    round_: int,
    candidates: Sequence[int],
    data_dir: str | Path,
    executor: Executor,
    progress: Progress,
    on_chunk: Callable[[int], None] | None,
    fresh: bool,
) -> pd.DataFrame:
    """Run (or read back) the ``candidates`` of one round, chunk by chunk, in their order."""
    store = ChunkStore(data_dir, spec, f"{split}/round_{round_:04d}")
    chunks = [list(candidates[i : i + spec.chunk_size]) for i in range(0, len(candidates), spec.chunk_size)]
    todo = [c for c, ids in enumerate(chunks) if fresh or stale(store, c, ids)]
    progress.advance(sum(len(ids) for c, ids in enumerate(chunks) if c not in todo))
    calls = [(spec, c, [(j, candidate_entropy(spec.seed, split, round_, j)) for j in chunks[c]]) for c in todo]
    if calls:
        write_chunks(store, executor.map_unordered(_indexed_episodes, calls), progress, on_chunk)
    return store.read(range(len(chunks)))


def _indexed_episodes(spec: CollectionSpec, chunk: int, episodes: Sequence[tuple[int, Sequence[int]]]) -> tuple[int, list[Row]]:
    return chunk, run_episodes(spec, episodes)

