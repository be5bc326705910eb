"""Kitchen world: a floor with tables (pybullet_data ``table/table.urdf``), cups, and a B21.

The B21 (``hri_pipeline.sim.b21``) is one multibody: a friction-free round base, driven like
the Pioneer (its body velocity set at every physics substep from a ``DiffDriveActuator``: a
synchro drive has the same unicycle kinematics), and an xarm6 on top, servoed in joint
position mode. The gripper is a fixed constraint between the tool point and a cup, created
only when the tool point is within a tolerance of the cup's grasp point (the xarm's own
gripper is a closed linkage pybullet cannot simulate as such). While the arm moves, the base
stands still (its velocity is zeroed every substep).

Cups are plain cylinders (the pybullet mug has a unit inertia and a concave mesh). Tables are
static; their tops are ``table_top_height_m`` high, and the base (0.45 m) fits under a top, so
only the arm column and arm can touch a table.

Noise (on by default, every draw from the caller's rng): the Pioneer's ``BaseNoise`` for the
base (actuation noise, slip, latency, pose sensing) and ``ArmNoise`` (servo stiffness per
episode, set-point jitter, encoder noise). Every episode starts from ``reset_episode`` (the
baseline snapshot, no grasp, servo targets at rest), so outcomes are history-independent.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np
import pybullet as p

from hri_pipeline.sim.b21 import (
    ARM_JOINTS,
    TOOL_LINK,
    ArmNoise,
    B21Geometry,
    B21Kinematics,
    IKSolution,
    joint_index_map,
    load_b21,
)
from hri_pipeline.sim.diff_drive import DiffDriveActuator, DriveLimits, drive_base, planar_state
from hri_pipeline.sim.energy import WheelDrive, joint_power_w
from hri_pipeline.sim.noise import BaseNoise, PoseSensor
from hri_pipeline.sim.soccer import RobotState
from hri_pipeline.sim.world import SimWorld

PARK_DISTANCE_M = 100.0
KITCHEN_BASE_NOISE = BaseNoise(position_std_m=0.005, heading_std_rad=0.005)
"""The Pioneer's noise model with the pose sensing of laser localisation in a room (5 mm,
5 mrad; the soccer field's 1 cm / 10 mrad would make ~3 % of grasps miss by > 2.5 cm)."""
_TABLE_URDF = "table/table.urdf"


def tool_orientation(yaw_rad: float, pitch_rad: float) -> tuple[float, float, float, float]:
    """Quaternion (xyzw) of ``tool_matrix``."""
    pitched = p.getQuaternionFromEuler((0.0, 0.5 * math.pi + pitch_rad, yaw_rad))
    return tuple(p.multiplyTransforms((0, 0, 0), pitched, (0, 0, 0), (0, 0, 1, 0))[1])  # type: ignore[return-value]


def tool_matrix(yaw_rad: float, pitch_rad: float) -> np.ndarray:
    """The tool pointing along heading ``yaw_rad``, ``pitch_rad`` below the horizontal:
    Rz(yaw) Ry(pi/2 + pitch) Rz(pi). Columns: tool x (up-ish: the xarm's wrist offset then lies
    above the tool axis, clear of the table), y, z (the pointing direction)."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    rz = np.array(((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0)))
    return rz @ np.array(((sp, 0.0, cp), (0.0, -1.0, 0.0), (cp, 0.0, -sp)))


def _yaw_quaternion(yaw_rad: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(0.5 * yaw_rad), math.cos(0.5 * yaw_rad))


def _box_top_m(shape_data: Sequence[Any]) -> float:
    """Top height of a body made of one box (as the URDF says, without collision margin)."""
    (_, _, geom, dims, _, pos, _), = shape_data
    if geom != p.GEOM_BOX:
        raise ValueError("expected a table made of one box")
    return float(pos[2] + 0.5 * dims[2])


class KitchenWorld(SimWorld):
    """A kitchen floor with named tables and cups and one B21 robot.

    Base limits ``v_max_mps``, ``a_max_mps2``, ``omega_max_radps`` are the robot's physical
    ones (a goto_pose controller is configured with the same or lower values). Arm limits
    apply per joint (scalar = all joints). The tool always points ``tool_pitch_rad`` below the
    horizontal (0.5 rad: the wrist stays clear of the table top and the reach is ~1.05 m; a
    horizontal tool drags the forearm over the table, a vertical one loses 0.15 m of reach), so
    a held cup stays upright whatever the heading. ``stow_tool_m`` is the tool point of the
    rest/carry pose in the base frame (x forward, z up from the floor), pointing forward.

    Torque-limited arm (``arm_rated_tool_m``, a tool point in the base frame, pointing
    forward): the joint drives reach ``arm_qddot_max_radps2`` up to the joint inertia of the arm
    stretched out to that point; a motion through a configuration with more inertia about a
    joint (the arm further out) gets that joint's limit scaled down by the ratio (constant
    torque, ``arm_acceleration_limits``). None: the same limits everywhere.
    """

    def __init__(
        self,
        tables: Sequence[str] = ("table_a", "table_b"),
        cups: Sequence[str] = ("cup1", "cup2"),
        v_max_mps: float = 0.7,
        a_max_mps2: float = 0.5,
        omega_max_radps: float = 1.0,
        alpha_max_radps2: float = 2.0,
        room_length_m: float = 8.0,
        room_width_m: float = 6.0,
        geometry: B21Geometry | None = None,
        arm_qdot_max_radps: float | Sequence[float] = 0.75,
        arm_qddot_max_radps2: float | Sequence[float] = 1.0,
        arm_rated_tool_m: Sequence[float] | None = None,
        arm_position_gain: float = 0.3,
        arm_force_scale: float = 2.0,
        stow_tool_m: Sequence[float] = (0.45, 0.0, 1.00),
        tool_pitch_rad: float = 0.5,
        cup_radius_m: float = 0.04,
        cup_height_m: float = 0.11,
        cup_mass_kg: float = 0.25,
        grasp_height_m: float = 0.075,
        cup_sensing_sigma_m: float = 0.005,
        wheel_track_m: float = 0.4,
        rolling_resistance: float = 0.02,
        noise: Mapping[str, Any] | BaseNoise | None = None,
        arm_noise: ArmNoise | None = None,
        physics_hz: float = 60.0,
        control_hz: float = 20.0,
        solver_iterations: int = 20,
        gui: bool = False,
    ) -> None:
        super().__init__(physics_hz=physics_hz, control_hz=control_hz, gui=gui)
        self.client.setPhysicsEngineParameter(numSolverIterations=int(solver_iterations))
        if not tables:
            raise ValueError("the kitchen needs at least one table")
        if len(set(tables) | set(cups)) != len(tables) + len(cups):
            raise ValueError("table and cup names must be distinct")
        self.table_names = tuple(tables)
        self.cup_names = tuple(cups)
        self.room_length_m = float(room_length_m)
        self.room_width_m = float(room_width_m)
        self.geometry = geometry or B21Geometry()
        self.noise = BaseNoise.from_config(noise) if noise is not None else KITCHEN_BASE_NOISE
        self.cup_sensing_sigma_m = float(cup_sensing_sigma_m)
        self.arm_noise = arm_noise if arm_noise is not None else ArmNoise()
        self.limits = DriveLimits(v_max_mps, a_max_mps2, omega_max_radps, alpha_max_radps2)
        self.actuator = DiffDriveActuator(
            self.limits, self.noise, WheelDrive(self.geometry.base_mass_kg, wheel_track_m, self.geometry.base_radius_m, rolling_resistance)
        )
        self.sensor = PoseSensor(self.noise)
        self.cup_radius_m = float(cup_radius_m)
        self.cup_height_m = float(cup_height_m)
        self.grasp_height_m = float(grasp_height_m)
        if not 0.0 < self.grasp_height_m < self.cup_height_m:
            raise ValueError("grasp_height_m must lie within the cup height")

        c = self.client
        self.plane_id = c.loadURDF("plane.urdf")
        c.changeDynamics(self.plane_id, -1, lateralFriction=1.0)
        self.table_ids = {name: c.loadURDF(_TABLE_URDF, useFixedBase=True) for name in tables}
        first = self.table_ids[self.table_names[0]]
        self.table_top_height_m = _box_top_m(c.getCollisionShapeData(first, -1))
        self.table_size_m = tuple(c.getCollisionShapeData(first, -1)[0][3][:2])
        self.cup_ids = {name: self._build_cup(cup_mass_kg) for name in cups}

        self.robot_id = load_b21(c, self.geometry)
        index = joint_index_map(c, self.robot_id)
        self.arm_joints = [index[n] for n in ARM_JOINTS]
        self.tool_link = index[TOOL_LINK]
        c.changeDynamics(self.robot_id, -1, lateralFriction=0.0, rollingFriction=0.0, spinningFriction=0.0)
        for link in range(c.getNumJoints(self.robot_id)):
            c.changeDynamics(self.robot_id, link, linearDamping=0.0, angularDamping=0.0)
        infos = [c.getJointInfo(self.robot_id, j) for j in self.arm_joints]
        self.arm_force_n = [arm_force_scale * i[10] for i in infos]
        self.arm_qdot_max_radps = np.broadcast_to(np.asarray(arm_qdot_max_radps, float), (6,)).copy()
        self.arm_qddot_max_radps2 = np.broadcast_to(np.asarray(arm_qddot_max_radps2, float), (6,)).copy()
        if np.any(self.arm_qdot_max_radps <= 0) or np.any(self.arm_qddot_max_radps2 <= 0):
            raise ValueError("arm speed and acceleration limits must be positive")
        self.arm_position_gain = float(arm_position_gain)
        self._gain = self.arm_position_gain

        seed = (0.0, -0.5, -0.5, 0.0, -0.5, 0.0)  # elbow up, tool forward
        self.kinematics = B21Kinematics(self.geometry)
        self.tool_pitch_rad = float(tool_pitch_rad)
        self.rest_q_rad = self._configured_pose("stow_tool_m", stow_tool_m, seed)
        self.rated_inertia = None if arm_rated_tool_m is None else self.kinematics.joint_inertia(
            self._configured_pose("arm_rated_tool_m", arm_rated_tool_m, self.rest_q_rad))
        self.q_min_rad, self.q_max_rad = self.kinematics.q_min_rad, self.kinematics.q_max_rad

        self._constraint_id: int | None = None
        self._held: str | None = None
        self._layout_default()
        self._set_arm(self.rest_q_rad)
        self.mark_baseline()

    # -- construction ----------------------------------------------------------------------
    def _build_cup(self, mass_kg: float) -> int:
        c, r, h = self.client, self.cup_radius_m, self.cup_height_m
        col = c.createCollisionShape(p.GEOM_CYLINDER, radius=r, height=h)
        vis = c.createVisualShape(p.GEOM_CYLINDER, radius=r, length=h, rgbaColor=(0.9, 0.9, 0.95, 1))
        cup = c.createMultiBody(baseMass=mass_kg, baseCollisionShapeIndex=col, baseVisualShapeIndex=vis)
        c.changeDynamics(cup, -1, lateralFriction=0.8, rollingFriction=0.001, spinningFriction=0.001)
        return cup

    def _layout_default(self) -> None:
        """Tables side by side along +y of the origin, cups on the first table, robot at the origin."""
        for i, name in enumerate(self.table_names):
            self.place_table(name, -1.5 + 3.0 * i, 1.5)
        t0 = self.table_position(self.table_names[0])
        for i, name in enumerate(self.cup_names):
            self.place_cup(name, t0[0] - 0.2 + 0.2 * i, t0[1] - 0.1, self.table_top_height_m)
        self.set_robot_state(0.0, 0.0, 0.5 * math.pi)

    # -- episode reset ---------------------------------------------------------------------
    def reset_episode(self) -> None:
        """Back to the freshly built world: no grasp, zero clock, base at rest, arm servo at rest."""
        self.release()
        self._drop_contact_caches()
        self.restore_baseline()
        self.actuator.reset(0.0)
        self.sensor.reset()
        self._gain = self.arm_position_gain
        self._servo(self.rest_q_rad, (0.0,) * 6, self._gain)

    def _drop_contact_caches(self) -> None:
        """Separate every movable body so that the broadphase frees all contact manifolds
        (``restoreState`` does not clear manifolds the snapshot did not have: without this,
        warm-started contact impulses of the previous episode leak into the next one)."""
        movable = [self.robot_id, *self.cup_ids.values()]
        for i, body in enumerate(movable):
            self.set_body_pose(body, (-PARK_DISTANCE_M - 5.0 * i, -PARK_DISTANCE_M, 1.0))
        self.client.performCollisionDetection()

    def prepare_goto_pose(self) -> None:
        """Free driving (plain goto_pose episodes): park every table and cup far away."""
        for i, name in enumerate(self.table_names):
            self.place_table(name, PARK_DISTANCE_M + 5.0 * i, PARK_DISTANCE_M)
        for i, name in enumerate(self.cup_names):
            self.place_cup(name, PARK_DISTANCE_M + 5.0 * i, -PARK_DISTANCE_M, 0.0)

    def apply_belief(self, belief: Mapping[str, float]) -> None:
        """Reset, then place robot (``robot.x/y/phi[/v]``), tables (``<t>.x/y``; ``<t>.z`` must
        be the top height) and cups (``<c>.x/y/z``, z = bottom). Tables or cups the belief does
        not mention are parked far away."""
        self.reset_episode()
        self.prepare_goto_pose()
        for name in self.table_names:
            if f"{name}.x" not in belief:
                continue
            z = belief.get(f"{name}.z", self.table_top_height_m)
            if abs(z - self.table_top_height_m) > 1e-3:
                raise ValueError(
                    f"belief {name}.z = {z} but the table top is {self.table_top_height_m:.4f} m high"
                )
            self.place_table(name, belief[f"{name}.x"], belief[f"{name}.y"])
        for name in self.cup_names:
            if f"{name}.x" in belief:
                self.place_cup(name, belief[f"{name}.x"], belief[f"{name}.y"], belief[f"{name}.z"])
        self.set_robot_state(
            belief["robot.x"], belief["robot.y"], belief["robot.phi"], belief.get("robot.v", 0.0)
        )

    def begin_episode(self, rng: np.random.Generator) -> None:
        """Draw the per-episode noise state (wheel slip, arm servo stiffness)."""
        self.actuator.begin_episode(rng)
        self.sensor.begin_episode(rng)
        n = self.arm_noise
        if n.enabled:
            factor = 1.0 + n.gain_rel_std * float(rng.standard_normal())
            self._gain = self.arm_position_gain * min(max(factor, 0.5), 1.5)

    # -- tables and cups -------------------------------------------------------------------
    def place_table(self, name: str, x: float, y: float) -> None:
        self.set_body_pose(self.table_ids[name], (x, y, 0.0))

    def table_position(self, name: str) -> tuple[float, float]:
        pos, _ = self.client.getBasePositionAndOrientation(self.table_ids[name])
        return pos[0], pos[1]

    def place_cup(self, name: str, x: float, y: float, z_bottom: float) -> None:
        """Stand cup ``name`` upright with its bottom centre at (x, y, z_bottom), at rest."""
        self.set_body_pose(self.cup_ids[name], (x, y, z_bottom + 0.5 * self.cup_height_m + 1e-4))

    def nearest_cup(self, point: Sequence[float]) -> str:
        """Name of the cup whose bottom centre is nearest to ``point``."""
        return min(self.cup_names, key=lambda n: float(np.linalg.norm(self.cup_bottom(n) - point)))

    def cup_bottom(self, name: str) -> np.ndarray:
        """World position of the bottom centre of cup ``name``."""
        pos, orn = self.client.getBasePositionAndOrientation(self.cup_ids[name])
        axis = np.array(self.client.getMatrixFromQuaternion(orn)).reshape(3, 3)[:, 2]
        return np.array(pos) - 0.5 * self.cup_height_m * axis

    def cup_grasp_point(self, name: str) -> np.ndarray:
        """World position on the cup axis where the tool point grasps it."""
        pos, orn = self.client.getBasePositionAndOrientation(self.cup_ids[name])
        axis = np.array(self.client.getMatrixFromQuaternion(orn)).reshape(3, 3)[:, 2]
        return np.array(pos) + (self.grasp_height_m - 0.5 * self.cup_height_m) * axis

    def cup_tilt_rad(self, name: str) -> float:
        """Angle between the cup axis and the vertical."""
        _, orn = self.client.getBasePositionAndOrientation(self.cup_ids[name])
        axis_z = self.client.getMatrixFromQuaternion(orn)[8]
        return math.acos(max(-1.0, min(1.0, axis_z)))

    def cup_speed_mps(self, name: str) -> float:
        lin, _ = self.client.getBaseVelocity(self.cup_ids[name])
        return float(np.linalg.norm(lin))

    # -- base (the MobileBaseWorld interface that goto_pose drives) ------------------------
    def robot_state(self) -> RobotState:
        """True state of the base centre."""
        return RobotState(*planar_state(self.client, self.robot_id))

    def set_robot_state(self, x: float, y: float, phi: float, v: float = 0.0) -> None:
        """Place the base centre at (x, y) heading ``phi`` moving forward at ``v`` (a held cup
        moves with the tool)."""
        before = self._held_offset()
        self.set_body_pose(
            self.robot_id, (x, y, 0.5 * self.geometry.base_height_m), _yaw_quaternion(phi), (v * math.cos(phi), v * math.sin(phi), 0.0)
        )
        self.actuator.reset(v)
        self.sensor.reset()
        if before is not None:
            self._restore_held(before)

    def sense_cup(self, name: str, rng: np.random.Generator) -> np.ndarray:
        """Where the robot sees the cup's bottom centre on the table top (x, y), with sensing
        noise of ``cup_sensing_sigma_m`` per axis."""
        return self.cup_bottom(name)[:2] + rng.normal(0.0, self.cup_sensing_sigma_m, 2)

    def sense_robot(self, rng: np.random.Generator) -> RobotState:
        """The base state as the controller observes it (sensing noise; latency and localisation
        drift where the noise model has them)."""
        return RobotState(*self.sensor.sense(planar_state(self.client, self.robot_id), rng))

    def drive(
        self, v_mps: float, omega_radps: float, rng: np.random.Generator, watch_ball: bool = False
    ) -> bool:
        """Command (v, omega) for one control period, the arm holding its pose. Returns whether
        the robot touched a table during it (only checked when ``watch_ball``: the protocol's
        name for "watch for contacts"; the kitchen has no ball)."""
        contact = self.robot_touches_table if watch_ball else None
        return drive_base(self, self.robot_id, self.actuator, v_mps, omega_radps, rng, contact, self.sensor)

    def robot_touches_table(self) -> bool:
        return any(self.in_contact(self.robot_id, t) for t in self.table_ids.values())

    # -- arm -------------------------------------------------------------------------------
    def arm_joint_state(self) -> tuple[list[float], list[float]]:
        """True joint positions (rad) and velocities (rad/s)."""
        states = self.client.getJointStates(self.robot_id, self.arm_joints)
        return [s[0] for s in states], [s[1] for s in states]

    def measure_arm(self, rng: np.random.Generator) -> tuple[list[float], list[float]]:
        """Joint readings with encoder noise."""
        q, qd = self.arm_joint_state()
        if self.arm_noise.enabled:
            e = (self.arm_noise.encoder_std_rad * rng.standard_normal(6)).tolist()
            q = [a + b for a, b in zip(q, e)]
        return q, qd

    def set_arm(self, q_rad: Sequence[float]) -> None:
        """Put the arm at rest at ``q_rad`` (a held cup moves with the tool)."""
        before = self._held_offset()
        self._set_arm(q_rad)
        if before is not None:
            self._restore_held(before)

    def _set_arm(self, q_rad: Sequence[float]) -> None:
        for j, q in zip(self.arm_joints, q_rad):
            self.client.resetJointState(self.robot_id, j, float(q), 0.0)
        self._servo(q_rad, (0.0,) * 6, self._gain)

    def _servo(self, q_rad: Sequence[float], qd_radps: Sequence[float], gain: float) -> None:
        self.client.setJointMotorControlArray(
            self.robot_id, self.arm_joints, p.POSITION_CONTROL,
            targetPositions=list(q_rad), targetVelocities=list(qd_radps),
            forces=self.arm_force_n, positionGains=[gain] * 6, velocityGains=[1.0] * 6,
        )

    def step_arm(
        self,
        q_targets: Sequence[Sequence[float]],
        qd_targets: Sequence[Sequence[float]],
        rng: np.random.Generator,
    ) -> bool:
        """One control period of joint servoing, the base standing still: before physics
        substep ``i`` the servo set-points become ``q_targets[i]``, ``qd_targets[i]`` (plus
        one set-point jitter per period). Returns whether the robot touched a table."""
        c, robot = self.client, self.robot_id
        n = self.arm_noise
        e = (n.target_std_rad * rng.standard_normal(6)).tolist() if n.enabled else [0.0] * 6
        for i in range(self.substeps_per_control):
            self._servo([a + b for a, b in zip(q_targets[i], e)], qd_targets[i], self._gain)
            c.resetBaseVelocity(robot, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
            self.step_physics()
        states = c.getJointStates(robot, self.arm_joints)  # the servos' torques over the period (sim.energy)
        self.add_energy(joint_power_w([s[3] for s in states], [s[1] for s in states]) * self.dt_control_s)
        return self.robot_touches_table()

    def _configured_pose(self, field: str, tool_m: Sequence[float], seed_q_rad: Sequence[float]) -> tuple[float, ...]:
        """Joints of a configured tool point (pointing forward); an unreachable one is an error
        naming the config ``field``."""
        solution = self.solve_ik(tool_m, 0.0, seed_q_rad)
        if solution.position_error_m > 1e-3 or solution.orientation_error_rad > 1e-2:
            raise ValueError(f"{field} {tuple(tool_m)} is out of the arm's reach")
        return solution.q_rad

    def arm_acceleration_limits(self, q_from: Sequence[float], q_to: Sequence[float]) -> np.ndarray:
        """Per-joint acceleration limits (rad/s^2) of a motion from ``q_from`` to ``q_to``: the
        nominal ones, scaled down where the joint inertia at either end or half-way exceeds
        the rated inertia."""
        if self.rated_inertia is None:
            return self.arm_qddot_max_radps2.copy()
        a, b = np.asarray(q_from, dtype=float), np.asarray(q_to, dtype=float)
        inertia = np.max([self.kinematics.joint_inertia(q) for q in (a, 0.5 * (a + b), b)], axis=0)
        return self.arm_qddot_max_radps2 * np.minimum(1.0, self.rated_inertia / inertia)

    def solve_ik(
        self, tool_position_base_m: Sequence[float], yaw_base_rad: float, seed_q_rad: Sequence[float]
    ) -> IKSolution:
        """IK for the tool point at a base-frame position, pointing at heading ``yaw_base_rad``
        and ``tool_pitch_rad`` below the horizontal (``tool_matrix``)."""
        return self.kinematics.solve(
            tool_position_base_m, tool_orientation(yaw_base_rad, self.tool_pitch_rad), seed_q_rad
        )

    def tool_matrix_base(self, yaw_base_rad: float) -> np.ndarray:
        """The tool's orientation in the base frame when pointing at heading ``yaw_base_rad``."""
        return tool_matrix(yaw_base_rad, self.tool_pitch_rad)

    def tool_position(self) -> np.ndarray:
        """World position of the tool point."""
        s = self.client.getLinkState(self.robot_id, self.tool_link, computeForwardKinematics=1)
        return np.array(s[4])

    # -- grasp -----------------------------------------------------------------------------
    @property
    def held_cup(self) -> str | None:
        return self._held

    def grasp(self, name: str, tolerance_m: float) -> bool:
        """Fix cup ``name`` to the tool if the tool point is within ``tolerance_m`` of its
        grasp point; return whether it did. The closing fingers (along the tool's horizontal y
        axis) centre the cup between them; along the other two tool axes it stays where it was."""
        if self._held is not None:
            return False
        if float(np.linalg.norm(self.tool_position() - self.cup_grasp_point(name))) > tolerance_m:
            return False
        c = self.client
        tool = c.getLinkState(self.robot_id, self.tool_link, computeForwardKinematics=1)
        cup_pos, cup_orn = c.getBasePositionAndOrientation(self.cup_ids[name])
        inv_pos, inv_orn = c.invertTransform(tool[4], tool[5])
        rel_pos, rel_orn = c.multiplyTransforms(inv_pos, inv_orn, cup_pos, cup_orn)
        rel_pos = (rel_pos[0], 0.0, rel_pos[2])
        centred, _ = c.multiplyTransforms(tool[4], tool[5], rel_pos, (0.0, 0.0, 0.0, 1.0))
        self.set_body_pose(self.cup_ids[name], centred, cup_orn)
        cid = c.createConstraint(
            self.robot_id, self.tool_link, self.cup_ids[name], -1, p.JOINT_FIXED, (0, 0, 0),
            rel_pos, (0, 0, 0), parentFrameOrientation=rel_orn,
        )
        c.changeConstraint(cid, maxForce=500.0)
        self._constraint_id, self._held = cid, name
        return True

    def attach_cup(self, name: str) -> None:
        """Put cup ``name`` into the hand (grasp point at the tool point, upright) and hold it."""
        self.release()
        c = self.client
        tool = c.getLinkState(self.robot_id, self.tool_link, computeForwardKinematics=1)
        grasp_to_centre = 0.5 * self.cup_height_m - self.grasp_height_m
        pos = np.array(tool[4]) + np.array((0.0, 0.0, grasp_to_centre))
        self.set_body_pose(self.cup_ids[name], pos, (0.0, 0.0, 0.0, 1.0))
        if not self.grasp(name, tolerance_m=1e-3):
            raise RuntimeError(f"could not attach {name!r}")

    def held_cup_bottom_in_tool(self) -> np.ndarray | None:
        """Bottom centre of the held cup in the tool frame (None when nothing is held)."""
        if self._held is None:
            return None
        c = self.client
        tool = c.getLinkState(self.robot_id, self.tool_link, computeForwardKinematics=1)
        rot = np.array(c.getMatrixFromQuaternion(tool[5])).reshape(3, 3)
        return rot.T @ (self.cup_bottom(self._held) - np.array(tool[4]))

    def release(self) -> None:
        if self._constraint_id is not None:
            self.client.removeConstraint(self._constraint_id)
        self._constraint_id, self._held = None, None

    def _held_offset(self) -> tuple[Any, Any] | None:
        """Pose of the held cup in the tool frame (None when nothing is held)."""
        if self._held is None:
            return None
        c = self.client
        tool = c.getLinkState(self.robot_id, self.tool_link, computeForwardKinematics=1)
        cup_pos, cup_orn = c.getBasePositionAndOrientation(self.cup_ids[self._held])
        inv_pos, inv_orn = c.invertTransform(tool[4], tool[5])
        return c.multiplyTransforms(inv_pos, inv_orn, cup_pos, cup_orn)

    def _restore_held(self, offset: tuple[Any, Any]) -> None:
        c = self.client
        tool = c.getLinkState(self.robot_id, self.tool_link, computeForwardKinematics=1)
        pos, orn = c.multiplyTransforms(tool[4], tool[5], offset[0], offset[1])
        self.set_body_pose(self.cup_ids[self._held], pos, orn)  # type: ignore[index]

    # -- lifetime --------------------------------------------------------------------------
    def close(self) -> None:
        if not self._closed and hasattr(self, "kinematics"):
            self.kinematics.close()
        super().close()
