"""Collection rate with executor=local (joblib processes) and executor=ray (Ray tasks on a local
Ray instance), side by side on the same episodes, rounds interleaved so machine load hits both.

    python benchmarks/bench_executors.py [--episodes 600] [--rounds 5] [--cpus 2] [--chunk-size 25]

Each round collects the same fresh episodes of the Pioneer's goto_pose (as the collection
stage does, default chunk size) into an empty data_dir with each executor, in alternating
order. Worker start-up is paid once, in a warm-up round, and reported separately (a lab's
cluster is already up). The overhead is 1 - rate(ray) / rate(local), from the median rates.
On a machine shared with other jobs the wall-clock rates move with their load; the CPU time
per episode of this process and all its descendants (joblib workers; Ray's workers and
daemons) does not, and shows what Ray itself costs.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import psutil
from hydra import compose, initialize_config_dir

from hri_pipeline.executors import Executor, LocalExecutor, RayExecutor
from hri_pipeline.pipeline.collection import collect
from hri_pipeline.pipeline.context_builder import action_specs

CONF = Path(__file__).resolve().parents[1] / "conf"


def collection_spec(chunk_size: int):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", ["robot=pioneer", f"collection.chunk_size={chunk_size}", "seed=54321"])
    return action_specs(cfg)["goto_pose"].collection


def process_tree_cpu_s() -> dict[int, float]:
    """CPU seconds (user + system) of this process and each of its descendants, by pid."""
    me = psutil.Process()
    out = {}
    for process in [me, *me.children(recursive=True)]:
        try:
            times = process.cpu_times()
        except psutil.Error:
            continue
        out[process.pid] = times.user + times.system
    return out


def timed_collection(spec, episodes: int, executor: Executor) -> tuple[float, float, float]:
    """(wall s, CPU s of all processes involved, simulated s) of collecting ``episodes`` fresh
    episodes on ``executor``."""
    with tempfile.TemporaryDirectory() as data_dir:
        before = process_tree_cpu_s()
        started = time.perf_counter()
        frame = collect(spec, "train", episodes, data_dir, executor, show_progress=False)
        wall = time.perf_counter() - started
        after = process_tree_cpu_s()
    cpu = sum(t - before.get(pid, 0.0) for pid, t in after.items())
    return wall, cpu, float(frame["duration_s"].sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=600)
    parser.add_argument("--rounds", type=int, default=5)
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
    cpu_per_episode: dict[str, list[float]] = {name: [] for name in executors}
    print(f"{'round':>5} {'executor':>8} {'episodes':>8} {'wall s':>7} {'ep/s':>7} {'sim-s/s':>8} {'CPU ms/ep':>9}")
    for round_ in range(args.rounds):
        order = list(executors) if round_ % 2 == 0 else list(reversed(executors))
        for name in order:
            wall, cpu, simulated = timed_collection(spec, args.episodes, executors[name])
            rates[name].append(args.episodes / wall)
            sim_rates[name].append(simulated / wall)
            cpu_per_episode[name].append(1000 * cpu / args.episodes)
            print(f"{round_:>5} {name:>8} {args.episodes:>8} {wall:>7.2f} {args.episodes / wall:>7.1f} "
                  f"{simulated / wall:>8.0f} {cpu_per_episode[name][-1]:>9.1f}")
    executors["ray"].close()
    median = {name: {"rate": statistics.median(rates[name]), "sim": statistics.median(sim_rates[name]),
                     "cpu": statistics.median(cpu_per_episode[name])} for name in executors}
    print(f"\nmedian over {args.rounds} rounds ({args.cpus} CPUs, chunks of {args.chunk_size}):")
    print(f"{'executor':>8} {'ep/s':>7} {'sim-s/s':>8} {'CPU ms/ep':>9} {'warm-up s':>10}")
    for name, m in median.items():
        print(f"{name:>8} {m['rate']:>7.1f} {m['sim']:>8.0f} {m['cpu']:>9.1f} {warm_up[name]:>10.1f}")
    overhead = 1.0 - median["ray"]["rate"] / median["local"]["rate"]
    cpu_overhead = median["ray"]["cpu"] / median["local"]["cpu"] - 1.0
    print(f"Ray overhead: {100 * overhead:.1f} % of the local collection rate; "
          f"{100 * cpu_overhead:.1f} % more CPU time per episode")


if __name__ == "__main__":
    main()
