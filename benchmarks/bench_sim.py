"""Simulation speed per skill: simulated seconds per wall second, one worker and all cores,
beside the raw physics of the same world.

    python benchmarks/bench_sim.py [--episodes 200] [--skills goto_pose,dribble_ball,approach_ball,reach]

Episodes are sampled and executed exactly as the collection stage does (same configs, same
chunked parallel collector); each chunk's world start-up is included in the time. The worker
processes start once per run (as in a pipeline run, whose collections share them): their
start-up is measured first and printed on its own, so that no skill's rate depends on its
place in the list.
The raw baseline steps the skill's world, in the same process, without any controller: a
base gets a velocity set at every physics substep and one robot-ball contact query per
control tick; an arm gets its joint torques set at every substep. It steps the skill's own
scene (``OWN_SCENE``): dribble_ball's with the ball held at the bar, reach's with the arm
inside its range; the earlier baseline (ball parked away, arm pushed into its end stops) is
printed after the table.
The raw baseline makes its calls as the worlds make theirs: a base through
``SimWorld.step_physics``, ``set_base_velocity`` and ``in_contact`` (the client id passed
positionally), an arm through the pybullet functions its torque ticker binds
(``PowerCubeArmWorld.torque_ticker``).
``skill/raw`` is the skill's rate on one core over the raw rate, both measured in alternating
rounds (``--rounds``; each raw round steps as many simulated seconds as the skill's round
before it ran, in fresh scenes of ``RAW_SCENE_S``), so that a change in the machine's load
meanwhile falls on both alike; ``x1 worker`` is the throughput over one worker's. ``cpu skill/raw`` is the same ratio in this
process's CPU seconds (one worker runs in this process), which time stolen by other load on the
host does not inflate.
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import pybullet as p
from hydra import compose, initialize_config_dir
from hydra.utils import instantiate

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.pipeline.collection import collect
from hri_pipeline.pipeline.context_builder import action_specs

CONF = Path(__file__).resolve().parents[1] / "conf"
OWN_SCENE = {
    "dribble_ball": "the ball parked off the field",
    "reach": "the arm pushed into its end stops",
}
"""Skills whose raw baseline differs from the plain world's, and what it was before. With the
ball held at the bar, as in dribble_ball's episodes, its contacts with both bar plates and the
ground and the hold constraint make a physics step ~1.7x as costly as with the ball parked.
The arm's 0.1 Nm drove it into its end stops within a second, where the joint-limit
constraints make a step ~1.2x as costly as anywhere in the range reach moves in; it now gets
zero torques."""
RAW_SCENE_S = 60.0
"""Simulated seconds of one raw scene: longer, it stops being the skill's (dribble_ball's held
ball no longer costs what it costs in an episode after a few minutes of circling)."""
ROBOT_OF = {"goto_pose": "pioneer", "dribble_ball": "pioneer", "approach_ball": "pioneer", "reach": "powercube"}


def spec_for(skill: str, chunk_size: int):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", [f"robot={ROBOT_OF[skill]}", f"collection.chunk_size={chunk_size}", "seed=12345"])
    return action_specs(cfg)[skill]


@dataclass(frozen=True)
class Timing:
    """Simulated seconds and the wall and CPU seconds they took (CPU: this process's own, which
    other load on the host does not inflate; meaningful where the work runs in this process)."""

    simulated_s: float
    wall_s: float
    cpu_s: float

    def __add__(self, other: "Timing") -> "Timing":
        return Timing(self.simulated_s + other.simulated_s, self.wall_s + other.wall_s, self.cpu_s + other.cpu_s)

    @property
    def rate(self) -> float:
        """Simulated seconds per wall second."""
        return self.simulated_s / self.wall_s

    @property
    def cpu_rate(self) -> float:
        """Simulated seconds per CPU second of this process."""
        return self.simulated_s / self.cpu_s


def timed(run: Callable[[], float]) -> Timing:
    """``run()`` (returning the simulated seconds it stepped), timed."""
    wall, cpu = time.perf_counter(), time.process_time()
    simulated = run()
    return Timing(simulated, time.perf_counter() - wall, time.process_time() - cpu)


def measure(skill: str, episodes: int, workers: int) -> Timing:
    """``episodes`` fresh episodes collected on ``workers`` (one: in this process)."""
    spec = spec_for(skill, chunk_size=max(1, episodes // (2 * workers)))
    with tempfile.TemporaryDirectory() as data_dir:
        return timed(lambda: float(collect(spec.collection, "train", episodes, data_dir, LocalExecutor(workers),
                                           show_progress=False)["duration_s"].sum()))


def one_worker_and_raw(skill: str, episodes: int, rounds: int) -> tuple[Timing, Timing]:
    """The skill on one worker and its raw physics, in ``rounds`` alternating rounds of
    ``episodes / rounds`` episodes and as many simulated seconds of raw physics."""
    per_round = max(1, math.ceil(episodes / rounds))
    skill_total = raw_total = Timing(0.0, 0.0, 0.0)
    for _ in range(rounds):
        one = measure(skill, per_round, 1)
        skill_total += one
        left = one.simulated_s
        while left > 0:  # the scene stays the skill's for a minute (then e.g. the held ball drifts off)
            raw_total += raw_physics(skill, sim_seconds=min(left, RAW_SCENE_S))
            left -= RAW_SCENE_S
    return skill_total, raw_total


def raw_physics(skill: str, sim_seconds: float = 60.0, own_scene: bool = True) -> Timing:
    """``sim_seconds`` of the skill's world stepped without a controller (in the skill's scene,
    see ``OWN_SCENE``; ``own_scene=False``: the earlier baseline), timed."""
    spec = spec_for(skill, chunk_size=1).collection
    world = instantiate(dict(spec.world), _convert_="all")
    if own_scene and skill == "dribble_ball":
        actor = instantiate(dict(spec.skill), _convert_="all")
        actor.reset_to(world, dict.fromkeys(actor.parameter_names, 0.0))  # at rest at the origin, the ball at the bar
    n_sub = world.substeps_per_control
    ticks = int(sim_seconds * world.control_hz)

    def step() -> float:
        if hasattr(world, "robot_id"):  # a mobile base (the soccer field: with its ball)
            ball = getattr(world, "ball_id", None)
            for _ in range(ticks):
                for _ in range(n_sub):
                    world.set_base_velocity(world.robot_id, (0.3, 0.0, 0.0), (0.0, 0.0, 0.2))
                    world.step_physics()
                if ball is not None:
                    world.in_contact(world.robot_id, ball)
        else:  # an arm: the pybullet calls its torque ticker makes, bound as it binds them
            torque_nm = [0.0, 0.0] if own_scene else [0.1, 0.1]
            arm, joints, client, mode = world.arm, world.joint_indices, world.client_id, p.TORQUE_CONTROL
            set_torques, step_physics, states = p.setJointMotorControlArray, p.stepSimulation, p.getJointStates
            for _ in range(ticks):
                states(arm, joints, client)
                for _ in range(n_sub):
                    set_torques(arm, joints, mode, forces=torque_nm, physicsClientId=client)
                    step_physics(client)
        return ticks / world.control_hz

    try:
        return timed(step)
    finally:
        world.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=200, help="per skill and worker count")
    parser.add_argument("--skills", default="goto_pose,dribble_ball,approach_ball,reach")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="the 'all cores' worker count")
    parser.add_argument("--rounds", type=int, default=4, help="alternating rounds of the 1-worker and raw runs")
    args = parser.parse_args()
    skills = args.skills.split(",")
    if args.workers > 1:  # the worker processes start once per run, not once per skill
        startup = measure(skills[0], 2 * args.workers, args.workers)
        print(f"start-up of {args.workers} worker processes (imports, first world; once per run, not in the rates below): {startup.wall_s:.1f} s")
    print(f"{'skill':<15}{'workers':>8}{'episodes':>9}{'sim s':>9}{'wall s':>8}{'sim-s/s':>9}{'per core':>9}"
          f"{'raw s/s':>9}{'skill/raw':>10}{'x1 worker':>10}{'cpu skill/raw':>14}")
    earlier = {}
    for skill in skills:
        one, raw = one_worker_and_raw(skill, args.episodes, args.rounds)
        for workers in sorted({1, args.workers}):
            t = one if workers == 1 else measure(skill, args.episodes, workers)
            cpu = f"{one.cpu_rate / raw.cpu_rate:>14.2f}" if workers == 1 else ""
            print(f"{skill:<15}{workers:>8}{args.episodes:>9}{t.simulated_s:>9.0f}{t.wall_s:>8.1f}{t.rate:>9.0f}{t.rate / workers:>9.0f}"
                  f"{raw.rate:>9.0f}{t.rate / workers / raw.rate:>10.2f}{t.rate / one.rate:>10.2f}{cpu}")
        if skill in OWN_SCENE:
            earlier[skill] = (raw_physics(skill, own_scene=False).rate, one.rate)
    for skill, (raw_rate, rate) in earlier.items():
        print(f"{skill}: raw with {OWN_SCENE[skill]} (the earlier baseline) {raw_rate:.0f} s/s, skill/raw against it {rate / raw_rate:.2f}")

if __name__ == "__main__":
    main()
