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
``skill/raw`` is the skill's rate on one core over the raw rate (measured before and after
the skill's 1-worker run, averaged); ``x1 worker`` is the throughput over one worker's.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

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
ROBOT_OF = {"goto_pose": "pioneer", "dribble_ball": "pioneer", "approach_ball": "pioneer", "reach": "powercube"}


def spec_for(skill: str, chunk_size: int):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", [f"robot={ROBOT_OF[skill]}", f"collection.chunk_size={chunk_size}", "seed=12345"])
    return action_specs(cfg)[skill]


def measure(skill: str, episodes: int, workers: int) -> tuple[float, float, float]:
    """(simulated s, wall s, simulated s per wall s) for ``episodes`` fresh episodes."""
    spec = spec_for(skill, chunk_size=max(1, episodes // (2 * workers)))
    with tempfile.TemporaryDirectory() as data_dir:
        started = time.perf_counter()
        frame = collect(spec.collection, "train", episodes, data_dir, LocalExecutor(workers), show_progress=False)
        wall = time.perf_counter() - started
    simulated = float(frame["duration_s"].sum())
    return simulated, wall, simulated / wall


def raw_physics_rate(skill: str, sim_seconds: float = 60.0, own_scene: bool = True) -> float:
    """Simulated seconds per wall second of the skill's world stepped without a controller
    (in the skill's scene, see ``OWN_SCENE``; ``own_scene=False``: the earlier baseline)."""
    spec = spec_for(skill, chunk_size=1).collection
    world = instantiate(dict(spec.world), _convert_="all")
    if own_scene and skill == "dribble_ball":
        actor = instantiate(dict(spec.skill), _convert_="all")
        actor.reset_to(world, dict.fromkeys(actor.parameter_names, 0.0))  # at rest at the origin, the ball at the bar
    c, n_sub = world.client, world.substeps_per_control
    ticks = int(sim_seconds * world.control_hz)
    try:
        started = time.perf_counter()
        if hasattr(world, "robot_id"):  # a mobile base (the soccer field: with its ball)
            ball = getattr(world, "ball_id", None)
            for _ in range(ticks):
                for _ in range(n_sub):
                    c.resetBaseVelocity(world.robot_id, (0.3, 0.0, 0.0), (0.0, 0.0, 0.2))
                    world.step_physics()
                if ball is not None:
                    world.in_contact(world.robot_id, ball)
        else:  # an arm
            torque_nm = [0.0, 0.0] if own_scene else [0.1, 0.1]
            for _ in range(ticks):
                c.getJointStates(world.arm, world.joint_indices)
                for _ in range(n_sub):
                    c.setJointMotorControlArray(world.arm, world.joint_indices, c.TORQUE_CONTROL, forces=torque_nm)
                    world.step_physics()
        wall = time.perf_counter() - started
    finally:
        world.close()
    return ticks / world.control_hz / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=200, help="per skill and worker count")
    parser.add_argument("--skills", default="goto_pose,dribble_ball,approach_ball,reach")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="the 'all cores' worker count")
    args = parser.parse_args()
    skills = args.skills.split(",")
    if args.workers > 1:  # the worker processes start once per run, not once per skill
        _, wall, _ = measure(skills[0], 2 * args.workers, args.workers)
        print(f"start-up of {args.workers} worker processes (imports, first world; once per run, not in the rates below): {wall:.1f} s")
    print(f"{'skill':<15}{'workers':>8}{'episodes':>9}{'sim s':>9}{'wall s':>8}{'sim-s/s':>9}{'per core':>9}"
          f"{'raw s/s':>9}{'skill/raw':>10}{'x1 worker':>10}")
    earlier = {}
    for skill in skills:
        raw_before = raw_physics_rate(skill)
        one = measure(skill, args.episodes, 1)
        raw = 0.5 * (raw_before + raw_physics_rate(skill))  # around the 1-worker run: the load may change
        one_worker = one[2]
        for workers in sorted({1, args.workers}):
            simulated, wall, rate = one if workers == 1 else measure(skill, args.episodes, workers)
            print(f"{skill:<15}{workers:>8}{args.episodes:>9}{simulated:>9.0f}{wall:>8.1f}{rate:>9.0f}{rate / workers:>9.0f}"
                  f"{raw:>9.0f}{rate / workers / raw:>10.2f}{rate / one_worker:>10.2f}")
        if skill in OWN_SCENE:
            earlier[skill] = (raw_physics_rate(skill, own_scene=False), one_worker)
    for skill, (raw, rate) in earlier.items():
        print(f"{skill}: raw with {OWN_SCENE[skill]} (the earlier baseline) {raw:.0f} s/s, skill/raw against it {rate / raw:.2f}")

if __name__ == "__main__":
    main()
