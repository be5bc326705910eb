"""Planning fixtures: repository PDDL paths, skill parameter lists and beliefs."""

from __future__ import annotations

from pathlib import Path

import pytest

from hri_pipeline.planning import load_bindings, plan_problem

REPO = Path(__file__).resolve().parents[2]
PDDL = REPO / "pddl"
POSE = ["x", "y", "phi", "v", "x_g", "y_g", "phi_g", "v_g"]
SOCCER_SKILLS = {"approach_ball": POSE, "dribble_ball": POSE}
ARM = ["x", "y", "phi", "obj_x", "obj_y", "obj_z"]
TABLES = ["table_a_x", "table_a_y", "table_b_x", "table_b_y"]
KITCHEN_SKILLS = {"navigate": POSE[:7] + TABLES, "pick_up": ARM, "put_down": ARM}
SOCCER_BELIEF = {
    "robot.x": 0.0, "robot.y": 1.0, "robot.phi": 0.0, "robot.v": 0.0,
    "ball.x": 3.0, "ball.y": 1.0,
    "target.x": 1.0, "target.y": 3.0, "target.phi": 2.6, "target.v": 0.0,
}
KITCHEN_BELIEF = {
    "robot.x": 0.0, "robot.y": 0.0, "robot.phi": 0.0, "robot.v": 0.0,
    "table_a.x": 2.0, "table_a.y": 1.0, "table_a.z": 0.75,
    "table_b.x": -1.0, "table_b.y": 3.0, "table_b.z": 0.75,
    "cup1.x": 2.1, "cup1.y": 0.9, "cup1.z": 0.8,
    "cup2.x": 1.9, "cup2.y": 0.95, "cup2.z": 0.8,
    "spot_b1.x": -1.1, "spot_b1.y": 3.0, "spot_b2.x": -0.8, "spot_b2.y": 3.05,
}


@pytest.fixture(scope="session")
def soccer_plan():
    return plan_problem(PDDL / "soccer/domain.pddl", PDDL / "soccer/approach_dribble.pddl")


@pytest.fixture(scope="session")
def soccer_bindings():
    return load_bindings(PDDL / "soccer/bindings.yaml")


@pytest.fixture(scope="session")
def kitchen_bindings():
    return load_bindings(PDDL / "kitchen/bindings.yaml")


@pytest.fixture(scope="session", params=["one_cup", "two_cups"])
def kitchen_plan(request):
    return plan_problem(PDDL / "kitchen/domain.pddl", PDDL / f"kitchen/{request.param}.pddl")
