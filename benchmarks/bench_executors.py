"""Collection rate with executor=local (joblib processes) and executor=ray (Ray tasks on a local
Ray instance), side by side on the same episodes, rounds interleaved so machine load hits both.

    python benchmarks/bench_executors.py [--episodes 600] [--rounds 3] [--cpus 2] [--chunk-size 25]

Each round collects the same fresh episodes of the Pioneer's goto_pose (as the collection
stage does, default chunk size) into an empty data_dir with each executor. Worker start-up is
paid once, in a warm-up round, and reported separately (a lab's cluster is already up). The
overhead is 1 - rate(ray) / rate(local), from the median rates.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from hydra import compose, initialize_config_dir

from hri_pipeline.executors import Executor, LocalExecutor, RayExecutor
from hri_pipeline.pipeline.collection import collect
from hri_pipeline.pipeline.context_builder import action_specs

CONF = Path(__file__).resolve().parents[1] / "conf"


def collection_spec(chunk_size: int):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", ["robot=pioneer", f"collection.chunk_size={chunk_size}", "seed=54321"])
    return action_specs(cfg)["goto_pose"].collection


def timed_collection(spec, episodes: int, executor: Executor) -> tuple[float, float]:
    """(wall s, simulated s) of collecting ``episodes`` fresh episodes on ``executor``."""
    with tempfile.TemporaryDirectory() as data_dir:
        started = time.perf_counter()
        frame = collect(spec, "train", episodes, data_dir, executor, show_progress=False)
        return time.perf_counter() - started, float(frame["duration_s"].sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=600)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--cpus", type=int, default=2, help="local workers and Ray CPUs")
    parser.add_argument("--chunk-size", type=int, default=25)
    args = parser.parse_args()
    spec = collection_spec(args.chunk_size)
    executors = {"local": LocalExecutor(args.cpus), "ray": RayExecutor(address="local", num_cpus=args.cpus)}
    warm_up = {}
    for name, executor in executors.items():
        started = time.perf_counter()
        timed_collection(spec, 2 * args.cpus * args.chunk_size, executor)  # start workers, import, load worlds
        warm_up[name] = time.perf_counter() - started
    rates: dict[str, list[float]] = {name: [] for name in executors}
    sim_rates: dict[str, list[float]] = {name: [] for name in executors}
    print(f"{'round':>5} {'executor':>8} {'episodes':>8} {'wall s':>7} {'ep/s':>7} {'sim-s/s':>8}")
    for round_ in range(args.rounds):
        order = list(executors) if round_ % 2 == 0 else list(reversed(executors))
        for name in order:
            wall, simulated = timed_collection(spec, args.episodes, executors[name])
            rates[name].append(args.episodes / wall)
            sim_rates[name].append(simulated / wall)
            print(f"{round_:>5} {name:>8} {args.episodes:>8} {wall:>7.2f} {args.episodes / wall:>7.1f} {simulated / wall:>8.0f}")
    executors["ray"].close()
    print(f"\nmedian over {args.rounds} rounds ({args.cpus} CPUs, chunks of {args.chunk_size}):")
    print(f"{'executor':>8} {'ep/s':>7} {'sim-s/s':>8} {'warm-up s':>10}")
    for name in executors:
        print(f"{name:>8} {statistics.median(rates[name]):>7.1f} {statistics.median(sim_rates[name]):>8.0f} {warm_up[name]:>10.1f}")
    overhead = 1.0 - statistics.median(rates["ray"]) / statistics.median(rates["local"])
    print(f"Ray overhead: {100 * overhead:.1f} % of the local collection rate")


if __name__ == "__main__":
    main()
