"""B21 manipulation skills: ``reach``, ``pick_up``, ``put_down`` over one arm controller.

All three take ``(x, y, phi, obj_x, obj_y, obj_z)``: the base pose the robot stands at and a
point in world coordinates (the cup's bottom centre for reach/pick_up, the place spot for
put_down; ``obj_z`` = the table top height). The controller works from the *sensed* base pose
(so base sensing noise becomes a grasp-point error), converts the target into the base frame
and approaches it along the tool axis, which points from the arm column towards the target
and a fixed pitch below the horizontal (the world's ``tool_pitch_rad``):

* ``ArmController.move_tool``: inverse kinematics (joint limits; a solution that misses the
  pose by more than a tolerance, seeded from the current joints and again from the stow
  pose, is ``unreachable``), then ``move_joints``: a synchronised
  time-optimal joint profile under the arm's speed limits and the world's acceleration limits
  for that motion (lower with the arm stretched out: ``KitchenWorld.arm_acceleration_limits``;
  ``joint_trajectory.plan_synchronised``) fed to the joint servos at the physics rate, until
  the measured joints have settled at the goal (the set-point integrates the remaining error
  once the profile has ended). Touching a table is a ``collision``.
* ``reach``: stow pose -> pre-grasp (``approach_m`` above the grasp point). Table I's
  "B21 reach".
* ``pick_up``: reach, descend, grasp (the world's fixed-constraint gripper closes if the tool
  point is within ``grasp_tolerance_m`` of the cup's grasp point; a miss backs up, looks at
  the cup again and tries ``regrasps`` more times), lift, back to the stow (carry) pose;
  success iff the cup is held at the end.
* ``put_down``: from the carry pose to above the spot, lower, release, lift off
  by ``approach_m``, back to stow; success iff the cup then stands upright at the spot (checked at
  least ``settle_s`` after the release).

A held cup swings between the table and the carry pose with its bottom ``lift_clearance_m``
above the top of the cups standing on the table (the world's ``cup_height_m``): lower, it
sweeps through a cup standing beside it. A skill that leaves another cup tipped over that was
standing when it began has failed (``knocked_over``): the plan needed that cup where it was.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from hri_pipeline.sim.b21 import IKSolution
from hri_pipeline.sim.kitchen import KitchenWorld
from hri_pipeline.skills.base import (
    FAILURE_COLLISION,
    FAILURE_TIMEOUT,
    FAILURE_UNREACHABLE,
    Outcome,
    check_params,
)
from hri_pipeline.skills.joint_trajectory import plan_synchronised

MANIPULATION_PARAMETERS = ("x", "y", "phi", "obj_x", "obj_y", "obj_z")
BASE_STATE = ("x", "y", "phi")
SPOT_BEHIND_EDGE_M = 0.25
FAILURE_GRASP_MISSED = "grasp_missed"
FAILURE_NOT_HOLDING = "not_holding"
FAILURE_DROPPED = "dropped"
FAILURE_MISPLACED = "misplaced"
FAILURE_KNOCKED_OVER = "knocked_over"


@dataclass(frozen=True)
class ArmTolerances:
    """When a joint motion has arrived, and how exact an IK solution must be;
    ``settle_gain_per_s``: integral gain on the joint error while settling (0: none)."""

    joint_position_rad: float = 0.01
    joint_velocity_radps: float = 0.05
    ik_position_m: float = 0.005
    ik_orientation_rad: float = 0.03
    settle_timeout_s: float = 2.0
    settle_gain_per_s: float = 2.0


class ArmController:
    """Moves the B21 arm in joint space to IK targets given in the base frame."""

    def __init__(self, tolerances: ArmTolerances = ArmTolerances()) -> None:
        self.tolerances = tolerances

    def move_joints(
        self, world: KitchenWorld, q_goal: Sequence[float], rng: np.random.Generator
    ) -> str | None:
        """Servo from the measured joints to ``q_goal`` (at rest); return a failure or None.

        After the profile has ended the set-point integrates the measured error
        (``settle_gain_per_s``), so a joint that sags under gravity (finite servo stiffness,
        most with the arm stretched out) still settles within the tolerance."""
        tol = self.tolerances
        q0, _ = world.measure_arm(rng)
        goal = np.asarray(q_goal, dtype=float)
        plan = plan_synchronised(
            np.asarray(q0), np.zeros(6), goal, np.zeros(6),
            world.arm_qdot_max_radps, world.arm_acceleration_limits(q0, goal),
        )
        n_sub, dt = world.substeps_per_control, world.dt_physics_s
        n_ticks = int(math.ceil((plan.duration_s + tol.settle_timeout_s) / world.dt_control_s))
        t = np.arange(n_ticks * n_sub) * dt
        q_ref, qd_ref, _ = plan.sample(np.minimum(t, plan.duration_s))
        qd_ref[t >= plan.duration_s] = 0.0
        q_rows, qd_rows = q_ref.tolist(), qd_ref.tolist()
        goal_list = goal.tolist()
        bias = np.zeros(6)
        for k in range(n_ticks):
            rows = slice(k * n_sub, (k + 1) * n_sub)
            targets = q_rows[rows] if not bias.any() else (q_ref[rows] + bias).tolist()
            if world.step_arm(targets, qd_rows[rows], rng):
                return FAILURE_COLLISION
            if (k + 1) * n_sub * dt < plan.duration_s:
                continue
            q, qd = world.measure_arm(rng)
            if all(
                abs(a - b) <= tol.joint_position_rad and abs(v) <= tol.joint_velocity_radps
                for a, b, v in zip(q, goal_list, qd)
            ):
                return None
            bias += tol.settle_gain_per_s * world.dt_control_s * (goal - np.asarray(q))
        return FAILURE_TIMEOUT

    def move_tool(
        self,
        world: KitchenWorld,
        tool_base_m: Sequence[float],
        yaw_base_rad: float,
        rng: np.random.Generator,
    ) -> str | None:
        """IK for the tool at a base-frame point, pointing at heading ``yaw_base_rad`` (and the
        world's tool pitch), then ``move_joints``; ``unreachable`` if the IK misses by more
        than the tolerance, also when solved again from the stow pose (seeded from the current
        joints, a wrist close to its singularity can drift into a twisted, less extended
        solution)."""
        q_now, _ = world.arm_joint_state()
        solution = world.solve_ik(tool_base_m, yaw_base_rad, q_now)
        if not self._within(solution):
            solution = world.solve_ik(tool_base_m, yaw_base_rad, world.rest_q_rad)
        if not self._within(solution):
            return FAILURE_UNREACHABLE
        return self.move_joints(world, solution.q_rad, rng)

    def _within(self, solution: IKSolution) -> bool:
        tol = self.tolerances
        return solution.position_error_m <= tol.ik_position_m and solution.orientation_error_rad <= tol.ik_orientation_rad

    def hold(self, world: KitchenWorld, duration_s: float, rng: np.random.Generator) -> str | None:
        """Keep the arm where it is for ``duration_s``."""
        q, _ = world.arm_joint_state()
        rows, zeros = [q] * world.substeps_per_control, [[0.0] * 6] * world.substeps_per_control
        for _ in range(int(math.ceil(duration_s / world.dt_control_s - 1e-9))):
            if world.step_arm(rows, zeros, rng):
                return FAILURE_COLLISION
        return None


@dataclass(frozen=True)
class ApproachGeometry:
    """Where the tool goes for a target point, in the base frame the robot believes in."""

    grasp_m: np.ndarray  # tool point at the grasp (cup axis, grasp height)
    yaw_rad: float  # approach heading, from the arm column towards the target
    axis: np.ndarray  # the tool's pointing direction (forward and down)

    def offset(self, back_m: float = 0.0, up_m: float = 0.0) -> np.ndarray:
        """The grasp point moved ``back_m`` back along the tool axis and ``up_m`` up."""
        return self.grasp_m - back_m * self.axis + np.array((0.0, 0.0, up_m))


def approach_geometry(
    world: KitchenWorld,
    params: Mapping[str, float],
    rng: np.random.Generator,
    bottom_in_tool_m: np.ndarray | None = None,
) -> ApproachGeometry:
    """The tool point for the target point of ``params`` in the sensed base frame: at the
    cup's grasp height above it, or, for a held cup whose bottom centre sits at
    ``bottom_in_tool_m`` in the tool frame, where that puts the bottom onto the point."""
    s = world.sense_robot(rng)
    dx, dy = params["obj_x"] - s.x, params["obj_y"] - s.y
    c, si = math.cos(s.phi), math.sin(s.phi)
    point = np.array((c * dx + si * dy, -si * dx + c * dy, params["obj_z"]))
    yaw = math.atan2(point[1], point[0] - world.geometry.mount_forward_m)
    rot = world.tool_matrix_base(yaw)
    if bottom_in_tool_m is None:
        grasp = point + np.array((0.0, 0.0, world.grasp_height_m))
    else:
        grasp = point - rot @ bottom_in_tool_m
    return ApproachGeometry(grasp, yaw, rot[:, 2])


class _ManipulationSkill:
    """Shared parameters, start state and reset of the three skills."""

    name = ""
    parameter_names = MANIPULATION_PARAMETERS

    def __init__(
        self,
        approach_m: float = 0.10,
        lift_clearance_m: float = 0.04,
        grasp_tolerance_m: float = 0.025,
        place_tolerance_m: float = 0.03,
        upright_tolerance_rad: float = 0.15,
        settle_s: float = 0.5,
        tolerances: ArmTolerances = ArmTolerances(),
    ) -> None:
        self.approach_m = float(approach_m)
        self.lift_clearance_m = float(lift_clearance_m)
        self.grasp_tolerance_m = float(grasp_tolerance_m)
        self.place_tolerance_m = float(place_tolerance_m)
        self.upright_tolerance_rad = float(upright_tolerance_rad)
        self.settle_s = float(settle_s)
        self.arm = ArmController(tolerances)

    def lift_m(self, world: KitchenWorld) -> float:
        """How far above the table a held cup's bottom is carried off and onto it."""
        return world.cup_height_m + self.lift_clearance_m

    def start_state(self, world: KitchenWorld) -> dict[str, float]:
        """The base pose ``x, y, phi`` as the world is now."""
        s = world.robot_state()
        return {"x": s.x, "y": s.y, "phi": s.phi}

    def reset_to(self, world: KitchenWorld, params: Mapping[str, float]) -> None:
        """Base at (x, y, phi), arm stowed, the first table under the target point (centred in
        x; the point 0.25 m behind the near edge, the closest a spot may be by the binding
        spec, so the base keeps the clearance to the edge it has in the scenarios), a cup at
        the point (in the hand for put_down)."""
        check_params(self, params)
        world.reset_episode()
        world.prepare_goto_pose()
        table = world.table_names[0]
        depth_m = world.table_size_m[1]
        world.place_table(table, params["obj_x"], params["obj_y"] + 0.5 * depth_m - SPOT_BEHIND_EDGE_M)
        world.set_robot_state(params["x"], params["y"], params["phi"])
        self._place_cup(world, world.cup_names[0], params)

    def _place_cup(self, world: KitchenWorld, cup: str, params: Mapping[str, float]) -> None:
        world.place_cup(cup, params["obj_x"], params["obj_y"], params["obj_z"])

    def execute(
        self,
        world: KitchenWorld,
        params: Mapping[str, float],
        rng: np.random.Generator,
        record_trajectory: bool = False,
    ) -> Outcome:
        """Run the skill's motion (``_run``) from the current state; its failure cause or None
        (``knocked_over`` if it moved nothing else wrong but tipped over another cup)."""
        check_params(self, params)
        world.begin_episode(rng)
        start_s = world.time_s
        world.reset_energy()
        own = self._own_cup(world, params)
        standing = [c for c in world.cup_names if c != own and world.cup_tilt_rad(c) <= self.upright_tolerance_rad]
        failure = self._run(world, params, rng)
        if failure is None and any(world.cup_tilt_rad(c) > self.upright_tolerance_rad for c in standing):
            failure = FAILURE_KNOCKED_OVER
        return self._outcome(world, start_s, failure)

    def _own_cup(self, world: KitchenWorld, params: Mapping[str, float]) -> str | None:
        """The cup the skill works on (the one standing nearest the target point)."""
        return world.nearest_cup(np.array((params["obj_x"], params["obj_y"], params["obj_z"])))

    def _run(self, world: KitchenWorld, params: Mapping[str, float], rng: np.random.Generator) -> str | None:
        raise NotImplementedError

    def _outcome(self, world: KitchenWorld, start_s: float, failure: str | None) -> Outcome:
        return Outcome(
            duration_s=world.time_s - start_s,
            success=failure is None,
            failure=failure,
            final_state=self.start_state(world),
            energy_j=world.energy_j,
        )


class Reach(_ManipulationSkill):
    """The arm motion alone: from the stow pose to the pre-grasp pose of a cup."""

    name = "reach"

    def _run(self, world: KitchenWorld, params: Mapping[str, float], rng: np.random.Generator) -> str | None:
        g = approach_geometry(world, params, rng)
        return self.arm.move_tool(world, g.offset(up_m=self.approach_m), g.yaw_rad, rng)


class PickUp(_ManipulationSkill):
    """Reach, approach, grasp, lift and carry the cup standing at (obj_x, obj_y, obj_z): the
    cup nearest that point, reached where the robot sees it (a neighbouring reach may have
    nudged it). A grasp that misses (the gripper closes farther than ``grasp_tolerance_m``
    from the cup: the sensing errors of cup and base add up, most at a long reach)
    backs up to the pre-grasp point, looks at the cup again and tries again, up to
    ``regrasps`` times, as a robot with a camera would."""

    name = "pick_up"

    def __init__(self, regrasps: int = 1, **settings: Any) -> None:
        super().__init__(**settings)
        if regrasps < 0:
            raise ValueError(f"pick_up: regrasps must be >= 0, got {regrasps}")
        self.regrasps = int(regrasps)

    def _run(self, world: KitchenWorld, params: Mapping[str, float], rng: np.random.Generator) -> str | None:
        if world.held_cup is not None:
            return FAILURE_GRASP_MISSED
        cup = world.nearest_cup(np.array((params["obj_x"], params["obj_y"], params["obj_z"])))
        for attempt in range(self.regrasps + 1):
            if attempt:  # missed: back up along the approach, then look again
                failure = self.arm.move_tool(world, g.offset(up_m=self.approach_m), g.yaw_rad, rng)
                if failure is not None:
                    return failure
            seen_x, seen_y = world.sense_cup(cup, rng)  # reach for the cup where it is seen, not
            g = approach_geometry(world, {**params, "obj_x": seen_x, "obj_y": seen_y}, rng)  # where the plan put it
            for target in (g.offset(up_m=self.approach_m), g.offset()):
                failure = self.arm.move_tool(world, target, g.yaw_rad, rng)
                if failure is not None:
                    return failure
            if world.grasp(cup, self.grasp_tolerance_m):
                break
        else:
            return FAILURE_GRASP_MISSED
        failure = self.arm.move_tool(world, g.offset(up_m=self.lift_m(world)), g.yaw_rad, rng)
        failure = failure or self.arm.move_joints(world, world.rest_q_rad, rng)
        if failure is not None:
            return failure
        held = np.linalg.norm(world.tool_position() - world.cup_grasp_point(cup))
        return None if world.held_cup == cup and held <= self.grasp_tolerance_m else FAILURE_DROPPED


class PutDown(_ManipulationSkill):
    """Put the held cup down upright at the spot (obj_x, obj_y, obj_z) and retract."""

    name = "put_down"

    def _own_cup(self, world: KitchenWorld, params: Mapping[str, float]) -> str | None:
        return world.held_cup

    def _place_cup(self, world: KitchenWorld, cup: str, params: Mapping[str, float]) -> None:
        world.attach_cup(cup)  # the start state of put_down: the cup in the hand, arm stowed

    def _run(self, world: KitchenWorld, params: Mapping[str, float], rng: np.random.Generator) -> str | None:
        cup = world.held_cup
        if cup is None:
            return FAILURE_NOT_HOLDING
        g = approach_geometry(world, params, rng, world.held_cup_bottom_in_tool())
        clearance_m = 0.005  # release just above the table
        for target in (g.offset(up_m=self.lift_m(world)), g.offset(up_m=clearance_m)):
            failure = self.arm.move_tool(world, target, g.yaw_rad, rng)
            if failure is not None:
                return failure
        world.release()
        released_s = world.time_s
        failure = self.arm.move_tool(world, g.offset(up_m=self.approach_m + clearance_m), g.yaw_rad, rng)
        failure = failure or self.arm.move_joints(world, world.rest_q_rad, rng)
        if failure is not None:
            return failure
        wait_s = self.settle_s - (world.time_s - released_s)
        if wait_s > 0 and (failure := self.arm.hold(world, wait_s, rng)) is not None:
            return failure
        return None if self._placed(world, cup, params) else FAILURE_MISPLACED

    def _placed(self, world: KitchenWorld, cup: str, params: Mapping[str, float]) -> bool:
        bottom = world.cup_bottom(cup)
        return (
            math.hypot(bottom[0] - params["obj_x"], bottom[1] - params["obj_y"]) <= self.place_tolerance_m
            and abs(bottom[2] - params["obj_z"]) <= 0.01
            and world.cup_tilt_rad(cup) <= self.upright_tolerance_rad
            and world.cup_speed_mps(cup) <= 0.05
        )
