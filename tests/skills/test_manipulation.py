"""B21 reach / pick_up / put_down: reachability, clean failures, a cup moved between tables,
determinism and history independence."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_pipeline.sim.kitchen import KitchenWorld
from hri_pipeline.skills.base import FAILURE_UNREACHABLE, Skill
from hri_pipeline.skills.goto_pose import GotoPose
from hri_pipeline.skills.manipulation import FAILURE_KNOCKED_OVER, FAILURE_NOT_HOLDING, ArmController, ArmTolerances, PickUp, PutDown, Reach


@pytest.fixture(scope="module")
def world():
    with KitchenWorld() as w:
        yield w


def params(world, x, y, phi, obj_x, obj_y):
    return dict(x=x, y=y, phi=phi, obj_x=obj_x, obj_y=obj_y, obj_z=world.table_top_height_m)


REACHABLE = [(0.0, -0.8, 0.5 * math.pi, 0.0, 0.0), (0.2, -0.7, 1.27, -0.1, -0.1), (0.0, -1.0, 1.57, 0.3, 0.1)]


def test_skills_follow_the_protocol():
    for skill in (Reach(), PickUp(), PutDown()):
        assert isinstance(skill, Skill)
        assert skill.parameter_names == ("x", "y", "phi", "obj_x", "obj_y", "obj_z")


def test_reach_arrives_at_reachable_pregrasp_poses(world):
    skill, durations = Reach(), []
    for case in REACHABLE:
        p = params(world, *case)
        skill.reset_to(world, p)
        outcome = skill.execute(world, p, np.random.default_rng(0))
        assert outcome.success, (case, outcome)
        durations.append(outcome.duration_s)
        tool = world.tool_position()
        grasp = world.cup_grasp_point(world.cup_names[0])
        assert 0.05 < np.linalg.norm(tool - grasp) < 0.15  # pre-grasp: approach_m before it
    assert 1.0 < min(durations) and max(durations) < 5.0
    assert max(durations) - min(durations) > 0.3  # depends on where the cup is


@pytest.mark.parametrize("skill_type", [PickUp, PutDown])
def test_stretched_out_arm_settles_and_takes_longer(skill_type):
    """At the edge of the reach the joints sag under gravity: the settle integral still brings
    them within tolerance (without it, half of these episodes time out)."""
    with KitchenWorld(arm_rated_tool_m=(0.8, 0.0, 0.7)) as w:
        far, near = [], []
        for seed in range(4):
            for y, out in ((-1.16, far), (-0.7, near)):
                p = params(w, 0.0, y, 0.5 * math.pi, 0.0, 0.0)
                skill = skill_type()
                skill.reset_to(w, p)
                outcome = skill.execute(w, p, np.random.default_rng(seed))
                assert outcome.success, (y, seed, outcome)
                out.append(outcome.duration_s)
        assert min(far) > max(near) + 3.0  # torque-limited base and shoulder: slow far out
        timeouts = 0
        for seed in range(4):
            p = params(w, 0.0, -1.16, 0.5 * math.pi, 0.0, 0.0)
            skill = skill_type(tolerances=ArmTolerances(settle_gain_per_s=0.0))
            skill.reset_to(w, p)
            timeouts += skill.execute(w, p, np.random.default_rng(seed)).failure == "timeout"
        assert timeouts > 0


def test_gripper_centres_the_cup_between_its_fingers(world):
    p = params(world, *REACHABLE[1])
    for seed in range(3):  # base sensing noise: the tool arrives a few mm off the cup axis
        PickUp().reset_to(world, p)
        assert PickUp().execute(world, p, np.random.default_rng(seed)).success
        bottom = world.held_cup_bottom_in_tool()
        assert abs(bottom[1]) < 1e-3  # along the fingers' closing axis: centred
        assert 0.01 < bottom[2] < 0.06  # along the tool axis: where the fingers closed


def test_ik_missed_from_a_twisted_wrist_is_solved_again_from_the_stow_pose(world):
    twisted = [-0.135, 1.012, -2.023, -0.225, -0.053, 0.22]  # wrist near its singularity, as after a put_down lift
    target, yaw = (1.109, -0.122, 0.706), -0.124  # near the edge of the reach
    world.reset_episode()
    world.prepare_goto_pose()
    world.set_robot_state(0.0, 0.0, 0.0)
    world.set_arm(twisted)
    assert world.solve_ik(target, yaw, twisted).position_error_m > ArmTolerances().ik_position_m
    assert ArmController().move_tool(world, target, yaw, np.random.default_rng(0)) is None
    assert np.linalg.norm(world.tool_position() - np.asarray(target)) < 0.01


@pytest.mark.parametrize("obj", [(0.0, 1.5), (1.5, -0.8), (0.0, -0.45)])
def test_unreachable_targets_fail_cleanly(world, obj):
    skill = Reach()
    p = params(world, 0.0, -0.8, 0.5 * math.pi, *obj)
    skill.reset_to(world, p)
    outcome = skill.execute(world, p, np.random.default_rng(0))
    assert not outcome.success and outcome.failure == FAILURE_UNREACHABLE
    assert outcome.duration_s == 0.0


def test_put_down_without_a_cup_in_hand_fails(world):
    p = params(world, *REACHABLE[0])
    Reach().reset_to(world, p)
    outcome = PutDown().execute(world, p, np.random.default_rng(0))
    assert outcome.failure == FAILURE_NOT_HOLDING


def test_cup_moves_from_table_a_to_table_b(world):
    top = world.table_top_height_m
    world.apply_belief({
        "robot.x": -1.5, "robot.y": 0.6, "robot.phi": 0.5 * math.pi,
        "table_a.x": -1.5, "table_a.y": 1.5, "table_b.x": 1.5, "table_b.y": 1.5,
        "cup1.x": -1.4, "cup1.y": 1.35, "cup1.z": top,
    })
    rng = np.random.default_rng(5)
    pick = PickUp().execute(world, params(world, -1.5, 0.6, 0.5 * math.pi, -1.4, 1.35), rng)
    assert pick.success, pick
    assert world.held_cup == "cup1"
    goto = GotoPose(v_max_mps=0.7, a_max_mps2=0.5, omega_max_radps=1.0)
    stand = {"x_g": 1.5, "y_g": 0.7, "phi_g": 0.5 * math.pi, "v_g": 0.0}
    drive = goto.execute(world, {**goto.start_state(world), **stand}, rng)
    assert drive.success, drive
    assert world.held_cup == "cup1"
    base = PutDown().start_state(world)
    put = PutDown().execute(world, {**base, "obj_x": 1.6, "obj_y": 1.4, "obj_z": top}, rng)
    assert put.success, put
    assert world.held_cup is None
    for _ in range(60):  # it stays there
        world.step_physics()
    assert world.cup_bottom("cup1") == pytest.approx((1.6, 1.4, top), abs=0.03)
    assert world.cup_tilt_rad("cup1") < 0.05


@pytest.mark.parametrize("skill", [Reach(), PickUp(), PutDown()], ids=lambda s: s.name)
def test_same_rng_same_outcome_whatever_ran_before(world, skill):
    p = params(world, *REACHABLE[1])

    def run():
        skill.reset_to(world, p)
        return skill.execute(world, p, np.random.default_rng(11))

    first = run()
    other = params(world, *REACHABLE[2])
    PickUp().reset_to(world, other)
    PickUp().execute(world, other, np.random.default_rng(2))
    second = run()
    assert first.success
    assert first == second


def test_pick_up_reaches_for_a_nudged_cup_where_it_sees_it(world):
    """A neighbouring reach may push a cup a few cm from where the plan puts it (the second cup
    of kitchen_two_cups): pick_up grasps it where it is seen, further off the planned point
    than the gripper's 2.5 cm grasp tolerance."""
    p = params(world, *REACHABLE[0])
    cup = world.cup_names[0]
    for seed, (dx, dy) in enumerate(((0.04, 0.0), (0.0, 0.045), (-0.035, -0.02))):
        PickUp().reset_to(world, p)
        world.place_cup(cup, p["obj_x"] + dx, p["obj_y"] + dy, p["obj_z"])
        seen = world.sense_cup(cup, np.random.default_rng(seed))
        assert np.hypot(seen[0] - p["obj_x"] - dx, seen[1] - p["obj_y"] - dy) < 0.02  # 5 mm per axis
        outcome = PickUp().execute(world, p, np.random.default_rng(seed))
        assert outcome.success and world.held_cup == cup, (dx, dy, outcome)


def test_a_missed_grasp_looks_again_and_retries():
    """With poor cup sensing (12 mm per axis instead of 5) some first grasps miss; a retry
    after a second look rescues them and costs time, and a first grasp that holds is not
    changed by the retry's existence."""
    with KitchenWorld(arm_rated_tool_m=(0.8, 0.0, 0.7), cup_sensing_sigma_m=0.012) as w:
        p = params(w, 0.45, -0.95, 1.9, 0.0, 0.0)  # a 1.05 m reach
        outcomes = {}
        for regrasps in (0, 1):
            outcomes[regrasps] = []
            for seed in range(12):
                skill = PickUp(regrasps=regrasps)
                skill.reset_to(w, p)
                outcomes[regrasps].append(skill.execute(w, p, np.random.default_rng(seed)))
    rescued = 0
    for once, twice in zip(outcomes[0], outcomes[1]):
        if once.success:
            assert twice.success and twice.duration_s == once.duration_s
        elif twice.success:
            assert once.failure == "grasp_missed" and twice.duration_s > once.duration_s + 2.0
            rescued += 1
    assert rescued >= 2
    with pytest.raises(ValueError, match="regrasps"):
        PickUp(regrasps=-1)



NEIGHBOUR_CASES = {  # base right of both cups, working the left one (pick_up: from a development episode; put_down: a random search)
    "pick_up": (PickUp, (-1.89, 0.512, 1.481), (-2.497, 1.025), (-2.308, 1.094), (-2.4, 1.2)),
    "put_down": (PutDown, (-1.638, 0.3413, 1.4769), (-2.4443, 1.135), (-2.2087, 1.2135), (-2.354, 1.1679)),
}


@pytest.mark.parametrize("case", sorted(NEIGHBOUR_CASES))
def test_a_carried_cup_clears_the_cup_beside_it(case):
    """Swung between the table and the carry pose with its bottom below the top of the cup
    standing beside it, the held cup tips that cup over and the skill fails as
    ``knocked_over`` (the plan needed that cup standing); lifted clear of it (the default
    clearance) the neighbour stays standing and the skill succeeds."""
    skill_type, (bx, by, bphi), target, neighbour, (tx, ty) = NEIGHBOUR_CASES[case]
    holding = skill_type is PutDown
    belief = {"robot.x": bx, "robot.y": by, "robot.phi": bphi, "table_a.x": tx, "table_a.y": ty, "table_a.z": 0.625,
              "table_b.x": tx + 4.0, "table_b.y": ty, "table_b.z": 0.625, "cup1.x": neighbour[0], "cup1.y": neighbour[1],
              "cup1.z": 0.625, "cup2.x": 9.0 if holding else target[0], "cup2.y": 9.0 if holding else target[1], "cup2.z": 0.625}
    outcomes = {}
    with KitchenWorld(arm_rated_tool_m=(0.8, 0.0, 0.7)) as w:
        p = params(w, bx, by, bphi, *target)
        for clearance in (-0.03, skill_type().lift_clearance_m):
            outcomes[clearance] = []
            for seed in range(4):
                w.apply_belief(belief)
                if holding:
                    w.attach_cup("cup2")
                outcome = skill_type(lift_clearance_m=clearance).execute(w, p, np.random.default_rng(seed))
                outcomes[clearance].append((outcome.failure, w.cup_tilt_rad("cup1") > 0.5))
    low, clear = outcomes.values()
    assert sum(tipped for _, tipped in low) >= 2
    assert all(failure == FAILURE_KNOCKED_OVER for failure, tipped in low if tipped)
    assert clear == [(None, False)] * 4
