"""Time subgoal refinement (``Mode.choose``) on fixed episodes of the soccer and kitchen chains,
the code of a baseline git revision against this checkout's, in one process, interleaved.

The action models are the pipeline's own: composed from the Hydra config and loaded from (or
trained into) an MLflow store by ``execution_setup`` exactly as a scenario run builds them.
Each episode is replayed without physics: at every step the mode chooses, the chosen free
values are pinned and the next step starts where the plan says the previous one ended.

The baseline (``--baseline``, a git revision; default: where this branch left ``main``) is
extracted with ``git archive`` and imported under the same package name: each variant's
modules are imported, its models and modes built, then its modules are taken out of
``sys.modules`` so that the next variant imports its own; the objects keep their code. Both
variants replay the same decisions with the same seeds, and every choice is compared.

Without ``--store-<chain>`` small models are trained once into ``--cache`` (a few minutes of
simulation); ``--store-<chain> DIR`` reuses the models of a finished run (``DIR/mlflow.db``:
pass a copy, with ``collection.reuse=any``).

Usage: ``python benchmarks/bench_refinement.py [--chains soccer,kitchen] [--episodes 10]
[--baseline REV] [--store-soccer DIR] [--store-kitchen DIR] [--oracle-episodes N] [--profile]``
(``--oracle-episodes N``: also the oracle's decisions at every point of its grid on the first N
episodes, where most approaches are asserted and the subgoal's checks do most of the work; only
for a chain whose scenario declares an oracle: soccer.)
"""

from __future__ import annotations

import argparse
import cProfile
import importlib
import pstats
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

REPO = Path(__file__).resolve().parents[1]

SMALL_MODELS = {  # n_train (and n_test) overrides: small but trained by the pipeline's own code
    "soccer": ["robot.actions.goto_pose.n_train=120", "robot.actions.dribble_ball.n_train=120",
               "robot.actions.approach_ball.n_train=200", "robot.actions.approach_ball.n_test=40",
               "robot.actions.goto_pose_near_ball.n_train=120", "robot.actions.goto_pose_near_ball.n_test=40",
               "robot.actions.approach_ball_from_subgoal.n_train=120", "robot.actions.approach_ball_from_subgoal.n_test=40",
               "robot.actions.approach_ball_guard.n_train=400", "robot.actions.approach_ball_guard.n_test=40"],
    "kitchen": ["robot.actions.navigate.n_train=150", "robot.actions.pick_up.n_train=120", "++robot.actions.pick_up.n_test=40",
                "robot.actions.put_down.n_train=120", "++robot.actions.put_down.n_test=40", "robot.actions.reach.n_train=60"],
}
CHAINS = {"soccer": ("pioneer", "soccer_approach_dribble"), "kitchen": ("b21", "kitchen_two_cups")}


@dataclass
class Bench:
    """One chain's episodes, models, modes and optimizer, as a scenario run builds them, with
    the ``ExecutionPlan`` class of the code that built them."""

    name: str
    tasks: list[Any]
    predictors: Mapping[str, Any]
    modes: Mapping[str, Any]
    optimizer: Any
    seed: int
    execution_plan: Any
    oracle_jobs: list[Any]
    """The oracle's grid (``EpisodeJob``: episode, pinned values) on the first ``--oracle-episodes``."""


def purge_package() -> None:
    for name in [m for m in sys.modules if m == "hri_pipeline" or m.startswith("hri_pipeline.")]:
        del sys.modules[name]


def build(code: Path, chain: str, seed: int, episodes: int, store: str | None, cache: str, oracle_episodes: int) -> Bench:
    """The chain's bench as the code at ``code`` builds it (imported afresh, then dropped from
    ``sys.modules``)."""
    purge_package()
    sys.path.insert(0, str(code))
    try:
        from hydra import compose, initialize_config_dir
        from hydra.utils import instantiate
        from omegaconf import OmegaConf

        setup = importlib.import_module("hri_pipeline.pipeline.execution_setup")
        context_builder = importlib.import_module("hri_pipeline.pipeline.context_builder")
        settings = importlib.import_module("hri_pipeline.pipeline.scenario_settings")
        assertion = importlib.import_module("hri_pipeline.pipeline.assertion")
        oracle = importlib.import_module("hri_pipeline.pipeline.oracle")
        assert Path(setup.__file__).is_relative_to(code), f"imported {setup.__file__}, not from {code}"
        robot, scenario = CHAINS[chain]
        root = Path(store or f"{cache}/{chain}").resolve()
        root.mkdir(parents=True, exist_ok=True)  # a fresh cache: its store is created on first use
        overrides = [f"robot={robot}", f"scenario={scenario}", f"seed={seed}", f"scenario.episodes={episodes}",
                     f"tracking.tracking_uri=sqlite:///{root}/mlflow.db", f"tracking.artifact_root={root}/mlartifacts",
                     f"data_dir={root}/data", "show_progress=false", "workers=1"]
        overrides += ["collection.reuse=any"] if store else ["collection.reuse=any", *SMALL_MODELS[chain]]
        with initialize_config_dir(config_dir=str(code / "conf"), version_base="1.3"):
            cfg = compose(config_name="config", overrides=overrides)
        s = settings.load_scenario(OmegaConf.to_container(cfg.scenario, resolve=True))
        ctx = context_builder.build_context(cfg, s)
        ctx.allow_training = store is None
        with ctx.executor:
            tasks = setup.build_tasks(ctx, s)
            predictors = setup.predictors_for(ctx, s, setup.scenario_skills(tasks, s))
            models = setup.failure_checks(ctx, s, lambda trained: None)
        modes = setup.build_modes(ctx, s, models)
        jobs = []
        if oracle_episodes and s.oracle.episodes:  # only a scenario that declares an oracle has its grid
            modes[oracle.ORACLE_MODE] = oracle.oracle_mode(modes[s.oracle.like])
            jobs = oracle.grid_jobs(tasks[:oracle_episodes], s.oracle.points_per_parameter, 1)
        optimizer = instantiate(setup.scenario_optimizer(ctx, s), _convert_="all")
        return Bench(chain, tasks, predictors, modes, optimizer, seed, assertion.ExecutionPlan, jobs)
    finally:
        sys.path.remove(str(code))
        purge_package()


def baseline_code(revision: str, cache: str) -> Path:
    """The tree of ``revision`` extracted under ``cache`` (once per commit)."""
    sha = subprocess.run(["git", "-C", str(REPO), "rev-parse", revision], check=True, capture_output=True, text=True).stdout.strip()
    out = Path(cache) / f"code-{sha[:12]}"
    if not (out / "hri_pipeline").is_dir():
        out.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "-C", str(REPO), "archive", sha], check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(out)], input=archive, check=True)
    return out


@dataclass(frozen=True)
class Decision:
    """One ``Mode.choose`` of a replayed episode."""

    episode: int
    mode: str
    step: int
    choose_s: float
    """Wall time of the whole decision (assertion's refinements included)."""
    refinement: Any

    @property
    def cost(self) -> float:
        """The optimiser's objective at its choice (nan: nothing was chosen)."""
        result = self.refinement.result
        return float(result.fun) if result is not None else float("nan")


def replay(bench: Bench, task: Any, mode_name: str, pinned: Mapping[str, float] | None = None) -> list[Decision]:
    """Every decision of ``mode_name`` on ``task`` with the episode's optimizer seed, each step
    starting where the plan says (no physics); ``pinned``: free values fixed beforehand (the
    oracle's grid point)."""
    mode = bench.modes[mode_name]
    rng = np.random.default_rng(np.random.SeedSequence([bench.seed, 8, task.episode]))
    current = bench.execution_plan.of(task.plan)
    fixed = {**mode.fixed_values(task.plan), **dict(pinned or {})}
    out = []
    k = 0
    while k < len(current.plan.steps):
        started = time.perf_counter()
        current, choice = mode.choose(current, k, bench.predictors, bench.optimizer, rng, fixed, lambda skill: {})
        out.append(Decision(task.episode, mode_name, k, time.perf_counter() - started, choice))
        if not choice.valid:
            break
        step = current.plan.steps[k]
        fixed.update({n: float(choice.values[j]) for j, n in enumerate(current.plan.free_names) if n in step.free.values()})
        k += 1
    return out


def figures(decisions: Sequence[Decision]) -> str:
    """Refinement wall time (as the pipeline reports it: optimisations only) and whole decisions."""
    walls = np.array([d.refinement.wall_time_s for d in decisions if d.refinement.wall_time_s > 0]) * 1e3
    chooses = np.array([d.choose_s for d in decisions]) * 1e3
    return (f"{len(walls):>6}{np.median(walls):>10.1f}{np.percentile(walls, 95):>10.1f}"
            f"{np.median(chooses):>12.1f}{np.percentile(chooses, 95):>12.1f}")


def compare(old: Sequence[Decision], new: Sequence[Decision]) -> str:
    """How many decisions chose the same point, and the largest difference in predicted cost."""
    if len(old) != len(new):
        return f"  decision sequences differ in length: {len(old)} vs {len(new)}"
    same = sum(np.array_equal(a.refinement.values, b.refinement.values) and a.step == b.step for a, b in zip(old, new))
    finite = [(a.cost, b.cost) for a, b in zip(old, new) if np.isfinite(a.cost) and np.isfinite(b.cost)]
    change = np.array([100.0 * (b - a) / abs(a) for a, b in finite]) if finite else np.zeros(1)
    validity = sum(a.refinement.valid != b.refinement.valid for a, b in zip(old, new))
    return (f"  identical choices: {same} of {len(old)}; predicted cost new vs old: median {np.median(change):+.4f} %, "
            f"worst {change.max():+.4f} %, best {change.min():+.4f} %, > +1 %: {int((change > 1.0).sum())}; "
            f"validity differs: {validity}")


def run_chain(benches: Mapping[str, Bench], profile: str | None) -> dict[str, list[Decision]]:
    """Replay every episode and mode in every variant, interleaved (the order of the variants
    alternates per episode), optionally under cProfile for the variant ``profile``."""
    decisions: dict[str, list[Decision]] = {v: [] for v in benches}
    profiler = cProfile.Profile() if profile else None
    first = next(iter(benches.values()))
    modes = [m for m in first.modes if first.modes[m].parameters != "fixed"]
    for b in benches.values():  # warm-up: lazy imports, caches
        replay(b, b.tasks[0], modes[0])
    for i, task in enumerate(first.tasks):
        order = list(benches) if i % 2 == 0 else list(benches)[::-1]
        for mode in modes:
            for variant in order:
                bench = benches[variant]
                if profiler and variant == profile:
                    profiler.enable()
                decisions[variant] += replay(bench, bench.tasks[i], mode)
                if profiler and variant == profile:
                    profiler.disable()
    for i, job in enumerate(first.oracle_jobs):  # the oracle's grid: the same points in every variant
        for variant in (list(benches) if i % 2 == 0 else list(benches)[::-1]):
            bench = benches[variant]
            task = next(t for t in bench.tasks if t.episode == job.episode)
            if profiler and variant == profile:
                profiler.enable()
            decisions[variant] += replay(bench, task, job.mode, job.pinned)
            if profiler and variant == profile:
                profiler.disable()
    if profiler:
        pstats.Stats(profiler).sort_stats("cumulative").print_stats(30)
        pstats.Stats(profiler).sort_stats("tottime").print_stats(20)
    return decisions


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--chains", default="soccer,kitchen")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--baseline", default="main", help="git revision to compare with ('none': this checkout only); "
                        "default: the merge base of HEAD and main")
    parser.add_argument("--store-soccer", default=None)
    parser.add_argument("--store-kitchen", default=None)
    parser.add_argument("--cache", default="/tmp/bench_refinement")
    parser.add_argument("--oracle-episodes", type=int, default=0,
                        help="also replay the oracle's grid on this many episodes (0: none)")
    parser.add_argument("--profile", choices=["old", "new"], default=None)
    parser.add_argument("--new-optimizer", default="", help="constructor arguments of the new variant's optimizer "
                        "over the scenario's, e.g. patience=5,population_size=60 (its choices then differ)")
    args = parser.parse_args()
    changed = {k: float(v) if "." in v else int(v) for k, v in (kv.split("=") for kv in args.new_optimizer.split(",") if kv)}
    code = {"new": REPO}
    if args.baseline != "none":
        revision = args.baseline
        if revision == "main":
            revision = subprocess.run(["git", "-C", str(REPO), "merge-base", "HEAD", "main"], check=True,
                                      capture_output=True, text=True).stdout.strip()
        code = {"old": baseline_code(revision, args.cache), **code}
        print(f"old: {revision[:12]} ({code['old']}), new: {REPO}")
    for chain in args.chains.split(","):
        benches = {v: build(path, chain, args.seed, args.episodes, getattr(args, f"store_{chain}"), args.cache,
                            args.oracle_episodes) for v, path in code.items()}
        if changed:
            optimizer = benches["new"].optimizer
            benches["new"].optimizer = type(optimizer)(**{**optimizer.get_params(), **changed})
            print(f"new optimizer: {benches['new'].optimizer!r}")
        decisions = run_chain(benches, args.profile)
        first = next(iter(benches.values()))
        modes = [m for m in first.modes if first.modes[m].parameters != "fixed"]
        modes += sorted({job.mode for job in first.oracle_jobs})
        print(f"\n{chain}: {len(first.tasks)} episodes (seed {args.seed}), modes {modes}; ms per refinement "
              f"(optimisation only, as the pipeline reports) and per decision (Mode.choose)")
        print(f"  {'variant':<8}{'mode':<10}{'n':>6}{'med ms':>10}{'p95 ms':>10}{'choose med':>12}{'choose p95':>12}")
        for variant, mine in decisions.items():
            for mode in modes + ["all"]:
                part = [d for d in mine if mode == "all" or d.mode == mode]
                print(f"  {variant:<8}{mode:<10}{figures(part)}")
        if "old" in decisions:
            print(compare(decisions["old"], decisions["new"]))


if __name__ == "__main__":
    main()
