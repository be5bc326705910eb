"""Write random kitchen layouts as scenario files, for trying kitchen_two_cups in rooms nobody
tuned for.

Each layout places the two tables (1.5 x 1.0 m, axis-aligned, worked from their -y side) at
random in the 8 x 6 m room, where the B21's path planner accepts them (inside the room, more
than 1 m apart) wherever the belief sampler's jitter moves them, with room for the stand
poses on their -y side, and starts the robot at least 0.6 m from both. The scenario file
starts from ``kitchen_two_cups`` and narrows its belief sampler to the layout (tables +-5 cm,
robot +-10 cm); cups and spots stay relative to their tables.

Usage: ``python layouts/random_layouts.py OUT_DIR [--count 8] [--seed 20261222]``, then e.g.
``python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_random0 hydra.searchpath=[file://$PWD/OUT_DIR]``.
"""

from __future__ import annotations

import argparse
import itertools
from pathlib import Path

import numpy as np

from hri_pipeline.navigation import PathPlanner

TABLE_X = (-3.2, 3.2)
TABLE_Y = (-1.55, 2.45)  # the stand poses reach 1.1 m below a table's centre, 0.3 m from the wall
ROBOT_X, ROBOT_Y = (-3.5, 3.5), (-2.6, 2.6)
HALF_TABLE = np.array((0.75, 0.5))
TABLE_JITTER_M, ROBOT_JITTER_M = 0.05, 0.1  # the belief sampler's +- range around the layout
JITTER_CORNERS = np.array(list(itertools.product((-TABLE_JITTER_M, TABLE_JITTER_M), repeat=4))).reshape(-1, 2, 2)


def random_layout(rng: np.random.Generator, planner: PathPlanner) -> tuple[np.ndarray, np.ndarray]:
    """Two table centres the planner accepts at every corner of the sampler's jitter, and a
    robot start 0.6 m clear of both."""
    while True:
        tables = np.stack([rng.uniform(*TABLE_X, 2), rng.uniform(*TABLE_Y, 2)], axis=-1)
        if planner.layouts_ok(tables[None] + JITTER_CORNERS).all():
            break
    while True:
        robot = np.array([rng.uniform(*ROBOT_X), rng.uniform(*ROBOT_Y)])
        gaps = [np.hypot(*np.maximum(np.abs(robot - c) - HALF_TABLE, 0.0)) for c in tables]
        if min(gaps) > 0.6:
            return tables, robot


def scenario_text(name: str, tables: np.ndarray, robot: np.ndarray) -> str:
    (ax, ay), (bx, by) = tables
    rx, ry = robot

    def span(v: float, d: float) -> str:
        return f"{{low: {v - d:.2f}, high: {v + d:.2f}}}"

    return f"""# A random kitchen layout (layouts/random_layouts.py): kitchen_two_cups with the tables elsewhere.
defaults:
  - kitchen_two_cups
  - _self_

name: {name}
task:
  example_belief:
    robot: {{x: {rx:.2f}, y: {ry:.2f}}}
    table_a: {{x: {ax:.2f}, y: {ay:.2f}}}
    table_b: {{x: {bx:.2f}, y: {by:.2f}}}
    cup1: {{x: {ax - 0.2:.2f}, y: {ay - 0.1:.2f}}}
    cup2: {{x: {ax + 0.2:.2f}, y: {ay - 0.05:.2f}}}
    spot_b1: {{x: {bx - 0.2:.2f}, y: {by - 0.1:.2f}}}
    spot_b2: {{x: {bx + 0.2:.2f}, y: {by - 0.05:.2f}}}
  belief_sampler:
    robot: {{x: {span(rx, ROBOT_JITTER_M)}, y: {span(ry, ROBOT_JITTER_M)}}}
    table_a: {{x: {span(ax, TABLE_JITTER_M)}, y: {span(ay, TABLE_JITTER_M)}}}
    table_b: {{x: {span(bx, TABLE_JITTER_M)}, y: {span(by, TABLE_JITTER_M)}}}
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", type=Path, help="search path folder; the files go to its scenario/ subfolder")
    parser.add_argument("--count", type=int, default=8)
    parser.add_argument("--seed", type=int, default=20261222)
    args = parser.parse_args()
    folder = args.out_dir / "scenario"
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(args.seed)
    planner = PathPlanner(room_length_m=8.0, room_width_m=6.0)  # conf/robot/b21.yaml's room
    for i in range(args.count):
        tables, robot = random_layout(rng, planner)
        name = f"kitchen_two_cups_random{i}"
        (folder / f"{name}.yaml").write_text(scenario_text(name, tables, robot))
        print(f"{name}: table a ({tables[0][0]:.2f}, {tables[0][1]:.2f}), table b ({tables[1][0]:.2f}, "
              f"{tables[1][1]:.2f}), robot ({robot[0]:.2f}, {robot[1]:.2f})")


if __name__ == "__main__":
    main()
