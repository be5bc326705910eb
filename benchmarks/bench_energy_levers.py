"""What slowing a skill down buys in energy: measured time and energy of the same episodes with
the skill made slower than it is, per robot (issue 16's bar: >= 10 % less energy for <= 3 % more
time).

* ``b21 navigate``: the kitchen drive with a lower top speed (the goto_pose and pursuit limit
  ``robot.actions.navigate.skill.goto_pose.v_max_mps``, a config override);
* ``b21 pick_up`` and ``powercube reach``: the arm's synchronised joint trajectories planned
  ``stretch`` longer than time-optimal. What-if only: no skill has such a parameter, so the
  planner's duration (``joint_trajectory.min_sync_time_s``) is scaled for the run. At a given
  duration the planner takes the slowest cruise that arrives in time, so a short move of the
  time-optimal (bang-bang) profile sheds much of its peak speed for a little time.

The episodes are drawn from each action's own sampler (PowerCube reach: letter-sized moves of
at most 0.6 rad per joint from rest to rest), the same episodes and noise for every setting.
Energy is the skills' own meter (``sim.energy``: drive work without recuperation, joint
|torque x velocity|).

Usage: ``python benchmarks/bench_energy_levers.py [--episodes 30]``; prints mean time and
energy per setting, and the change against the skill as it is.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Callable, Iterator
from unittest import mock

import numpy as np
from hydra import compose, initialize_config_dir
from hydra.utils import instantiate

import hri_pipeline.skills.joint_trajectory as joint_trajectory
from hri_pipeline.pipeline.context_builder import action_specs
from hri_pipeline.pipeline.episodes import episode_entropy, run_episodes

CONF = Path(__file__).resolve().parents[1] / "conf"
SEED = 12345


def config(overrides: list[str]):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose("config", overrides)


def sampled(robot: str, action: str, n: int, overrides: tuple[str, ...] = ()) -> list[dict]:
    """Successful episodes of ``action`` drawn from its sampler (the same ones for any overrides)."""
    spec = action_specs(config([f"robot={robot}", f"seed={SEED}", *overrides]))[action].collection
    return [r for r in run_episodes(spec, [(i, episode_entropy(SEED, "train", i)) for i in range(n)]) if r["success"]]


def letter_reaches(n: int) -> list[dict]:
    """PowerCube reaches the size of a letter's strokes: rest to rest, <= 0.6 rad per joint."""
    cfg = config(["robot=powercube", f"seed={SEED}"])
    world = instantiate(cfg.robot.world, _convert_="all")
    skill = instantiate(cfg.robot.actions.reach.skill, _convert_="all")
    rng = np.random.default_rng(SEED)
    rows = []
    try:
        for i in range(n):
            q = rng.uniform([-1.5, -1.5], [1.5, 1.5])
            g = q + rng.uniform(-0.6, 0.6, 2)
            params = dict(q1=q[0], q2=q[1], qd1=0.0, qd2=0.0, q1_g=g[0], q2_g=g[1], qd1_g=0.0, qd2_g=0.0)
            skill.reset_to(world, params)
            outcome = skill.execute(world, params, np.random.default_rng([SEED, i]))
            if outcome.success:
                rows.append({"duration_s": outcome.duration_s, "energy_j": outcome.energy_j})
    finally:
        world.close()
    return rows


def stretched(stretch: float):
    """Within the context, every synchronised joint trajectory is planned ``stretch`` longer
    than time-optimal (what-if)."""
    original = joint_trajectory.min_sync_time_s
    return mock.patch.object(joint_trajectory, "min_sync_time_s", lambda *args: original(*args) * (1.0 + stretch))


def settings(n: int) -> Iterator[tuple[str, str, Callable[[], list[dict]]]]:
    """(lever, setting, episodes) rows; the first setting of each lever is the skill as it is."""
    for v in (0.7, 0.6, 0.5):
        yield "b21 navigate: top speed", f"{v} m/s", lambda v=v: sampled(
            "b21", "navigate", n, (f"robot.actions.navigate.skill.goto_pose.v_max_mps={v}",))
    for lever, run in (("b21 pick_up: arm stretch", lambda: sampled("b21", "pick_up", n)),
                       ("powercube reach (letter-sized): stretch", lambda: letter_reaches(n))):
        for stretch in (0.0, 0.03, 0.1):
            def stretched_run(run=run, stretch=stretch) -> list[dict]:
                with stretched(stretch):
                    return run()
            yield lever, f"+{100 * stretch:.0f} %", stretched_run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=30)
    args = parser.parse_args()
    print(f"{'lever':42s} {'setting':>9s} {'n':>4s} {'time s':>8s} {'energy J':>9s} {'time':>8s} {'energy':>8s}")
    reference: dict[str, tuple[float, float]] = {}
    for lever, setting, run in settings(args.episodes):
        rows = run()
        t, e = (float(np.mean([r[k] for r in rows])) for k in ("duration_s", "energy_j"))
        t0, e0 = reference.setdefault(lever, (t, e))
        print(f"{lever:42s} {setting:>9s} {len(rows):4d} {t:8.3f} {e:9.3f} {100 * (t / t0 - 1):+7.1f}% {100 * (e / e0 - 1):+7.1f}%",
              flush=True)


if __name__ == "__main__":
    main()
