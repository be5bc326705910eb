"""Soccer world: a field, a Pioneer I differential-drive robot with a concave ball bar, a ball.

The robot is a dynamic multibody (a friction-free cylindrical chassis plus two bar plates as
their own links) whose base velocity is set at every physics substep from a
``DiffDriveActuator`` (latency, acceleration limits, actuation noise, slip). The controller
sees the pose through ``sense_robot`` (sensing noise). For dribbling, a point-to-point
constraint with a small ``maxForce`` holds the ball at the bar; the caller removes it when the
ball drifts away (pybullet never breaks a constraint by itself).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np
import pybullet as p

from hri_pipeline.sim.diff_drive import DiffDriveActuator, DriveLimits, drive_base, planar_state, yaw_of
from hri_pipeline.sim.energy import WheelDrive
from hri_pipeline.sim.noise import BaseNoise, PoseSensor
from hri_pipeline.sim.world import SimWorld


@dataclass(frozen=True)
class RobotState:
    """Planar state of the robot centre: position (m), heading (rad), forward speed (m/s)."""

    x: float
    y: float
    phi: float
    v: float

    def as_dict(self) -> dict[str, float]:
        return {"x": self.x, "y": self.y, "phi": self.phi, "v": self.v}


def wrap_angle(angle_rad: float) -> float:
    """Wrap to [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def _yaw_quaternion(yaw_rad: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(0.5 * yaw_rad), math.cos(0.5 * yaw_rad))


class SoccerWorld(SimWorld):
    """A mid-size field with one Pioneer I robot and one ball."""

    CHASSIS_HEIGHT_M = 0.25
    BAR_HEIGHT_M = 0.10
    BAR_THICKNESS_M = 0.02
    BAR_APEX_X_M = 0.22
    HOLD_EXTRA_M = 0.005

    def __init__(
        self,
        v_max_mps: float = 1.0,
        a_max_mps2: float = 1.0,
        omega_max_radps: float = 2.0,
        alpha_max_radps2: float = 6.0,
        field_length_m: float = 10.0,
        field_width_m: float = 6.0,
        robot_radius_m: float = 0.25,
        robot_mass_kg: float = 10.0,
        bar_half_angle_deg: float = 45.0,
        bar_length_m: float = 0.35,
        bar_friction: float = 0.3,
        ball_radius_m: float = 0.11,
        ball_mass_kg: float = 0.45,
        ball_rolling_friction: float = 0.005,
        wheel_track_m: float = 0.33,
        rolling_resistance: float = 0.02,
        noise: Mapping[str, Any] | BaseNoise | None = None,
        physics_hz: float = 120.0,
        control_hz: float = 20.0,
        gui: bool = False,
    ) -> None:
        super().__init__(physics_hz=physics_hz, control_hz=control_hz, gui=gui)
        self.field_length_m = float(field_length_m)
        self.field_width_m = float(field_width_m)
        self.robot_radius_m = float(robot_radius_m)
        self.ball_radius_m = float(ball_radius_m)
        self.bar_half_angle_rad = math.radians(bar_half_angle_deg)
        self.bar_length_m = float(bar_length_m)
        self.noise = BaseNoise.from_config(noise)
        self.limits = DriveLimits(v_max_mps, a_max_mps2, omega_max_radps, alpha_max_radps2)
        self.actuator = DiffDriveActuator(
            self.limits, self.noise, WheelDrive(robot_mass_kg, wheel_track_m, robot_radius_m, rolling_resistance)
        )
        self.sensor = PoseSensor(self.noise)
        self._base_z_m = 0.5 * self.CHASSIS_HEIGHT_M

        c = self.client
        self.plane_id = c.loadURDF("plane.urdf")
        c.changeDynamics(self.plane_id, -1, lateralFriction=1.0, rollingFriction=0.0)
        self.robot_id = self._build_robot(robot_mass_kg, bar_friction)
        self.ball_id = self._build_ball(ball_mass_kg, ball_rolling_friction)
        self._constraint_id: int | None = None
        self.place_ball_away()
        self.mark_baseline()

    # -- construction ----------------------------------------------------------------------
    @property
    def pocket_distance_m(self) -> float:
        """Robot centre to ball centre when the ball rests against both bar plates."""
        return self.BAR_APEX_X_M + self.ball_radius_m / math.sin(self.bar_half_angle_rad)

    def _build_robot(self, mass_kg: float, bar_friction: float) -> int:
        c = self.client
        h = self.CHASSIS_HEIGHT_M
        chassis_col = c.createCollisionShape(p.GEOM_CYLINDER, radius=self.robot_radius_m, height=h)
        chassis_vis = c.createVisualShape(
            p.GEOM_CYLINDER, radius=self.robot_radius_m, length=h, rgbaColor=(0.8, 0.1, 0.1, 1)
        )
        half = (0.5 * self.bar_length_m, 0.5 * self.BAR_THICKNESS_M, 0.5 * self.BAR_HEIGHT_M)
        plate_col = c.createCollisionShape(p.GEOM_BOX, halfExtents=half)
        plate_vis = c.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=(0.2, 0.2, 0.2, 1))
        theta = self.bar_half_angle_rad
        z_rel = self.ball_radius_m - self._base_z_m
        positions, orientations = [], []
        for side in (1.0, -1.0):
            along = np.array([math.cos(theta), side * math.sin(theta)])
            outward = np.array([-math.sin(theta), side * math.cos(theta)])
            centre = (
                np.array([self.BAR_APEX_X_M, 0.0])
                + 0.5 * self.bar_length_m * along
                + 0.5 * self.BAR_THICKNESS_M * outward
            )
            positions.append((float(centre[0]), float(centre[1]), z_rel))
            orientations.append(_yaw_quaternion(side * theta))
        robot = c.createMultiBody(
            baseMass=mass_kg,
            baseCollisionShapeIndex=chassis_col,
            baseVisualShapeIndex=chassis_vis,
            basePosition=(0.0, 0.0, self._base_z_m),
            linkMasses=[0.2, 0.2],
            linkCollisionShapeIndices=[plate_col, plate_col],
            linkVisualShapeIndices=[plate_vis, plate_vis],
            linkPositions=positions,
            linkOrientations=orientations,
            linkInertialFramePositions=[(0, 0, 0)] * 2,
            linkInertialFrameOrientations=[(0, 0, 0, 1)] * 2,
            linkParentIndices=[0, 0],
            linkJointTypes=[p.JOINT_FIXED, p.JOINT_FIXED],
            linkJointAxis=[(0, 0, 1)] * 2,
        )
        c.changeDynamics(robot, -1, lateralFriction=0.0, rollingFriction=0.0, spinningFriction=0.0)
        for link in (0, 1):
            c.changeDynamics(robot, link, lateralFriction=bar_friction)
        return robot

    def _build_ball(self, mass_kg: float, rolling_friction: float) -> int:
        c = self.client
        r = self.ball_radius_m
        col = c.createCollisionShape(p.GEOM_SPHERE, radius=r)
        vis = c.createVisualShape(p.GEOM_SPHERE, radius=r, rgbaColor=(1.0, 0.5, 0.0, 1))
        ball = c.createMultiBody(
            baseMass=mass_kg, baseCollisionShapeIndex=col, baseVisualShapeIndex=vis,
            basePosition=(0.0, 0.0, r),
        )
        hollow = 2.0 / 3.0 * mass_kg * r * r
        c.changeDynamics(
            ball, -1, lateralFriction=0.8, rollingFriction=rolling_friction,
            spinningFriction=0.001, restitution=0.3, localInertiaDiagonal=(hollow,) * 3,
        )
        return ball

    # -- episode reset ---------------------------------------------------------------------
    def reset_episode(self) -> None:
        """Back to the freshly built world (no constraint, zero clock, actuator at rest)."""
        self.detach_ball()
        self.restore_baseline()
        self.actuator.reset(0.0)
        self.sensor.reset()

    # -- robot -----------------------------------------------------------------------------
    def robot_state(self) -> RobotState:
        """True state of the robot centre."""
        return RobotState(*planar_state(self.client, self.robot_id))

    def set_robot_state(self, x: float, y: float, phi: float, v: float = 0.0) -> None:
        """Place the robot centre at (x, y) heading ``phi`` moving forward at ``v``."""
        self.set_body_pose(
            self.robot_id, (x, y, self._base_z_m), _yaw_quaternion(phi),
            (v * math.cos(phi), v * math.sin(phi), 0.0),
        )
        self.actuator.reset(v)
        self.sensor.reset()

    def sense_robot(self, rng: np.random.Generator) -> RobotState:
        """The state as the controller observes it (sensing noise; latency and localisation
        drift where the noise model has them)."""
        return RobotState(*self.sensor.sense(planar_state(self.client, self.robot_id), rng))

    def begin_episode(self, rng: np.random.Generator) -> None:
        """Draw per-episode noise state; call at the start of each skill execution."""
        self.actuator.begin_episode(rng)
        self.sensor.begin_episode(rng)

    def drive(
        self, v_mps: float, omega_radps: float, rng: np.random.Generator, watch_ball: bool = False
    ) -> bool:
        """Command (v, omega) for one control period; return whether robot and ball touched
        during it (only checked when ``watch_ball``)."""
        contact = self._robot_touches_ball if watch_ball else None
        return drive_base(self, self.robot_id, self.actuator, v_mps, omega_radps, rng, contact, self.sensor)

    def _robot_touches_ball(self) -> bool:
        return self.in_contact(self.robot_id, self.ball_id)

    def ball_inside_robot(self) -> bool:
        """Whether the ball interpenetrates the robot (chassis or bar): not a physical state."""
        points = self.client.getClosestPoints(self.robot_id, self.ball_id, 0.0)
        return any(point[8] < 0.0 for point in points)

    # -- ball ------------------------------------------------------------------------------
    def ball_position(self) -> tuple[float, float]:
        pos, _ = self.client.getBasePositionAndOrientation(self.ball_id)
        return pos[0], pos[1]

    def ball_velocity(self) -> tuple[float, float]:
        lin, _ = self.client.getBaseVelocity(self.ball_id)
        return lin[0], lin[1]

    def set_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        """Place the ball, rolling without slipping at (vx, vy)."""
        r = self.ball_radius_m
        self.set_body_pose(self.ball_id, (x, y, r), (0, 0, 0, 1), (vx, vy, 0.0), (-vy / r, vx / r, 0.0))

    def place_ball_away(self) -> None:
        """Park the ball far outside the field (for plain goto_pose episodes)."""
        self.set_ball(10.0 * self.field_length_m, 10.0 * self.field_width_m)

    def prepare_goto_pose(self) -> None:
        """The ``MobileBaseWorld`` hook of a plain goto_pose episode: the ball out of the way."""
        self.place_ball_away()

    def pocket_point(self, extra_m: float = 0.0) -> tuple[float, float]:
        """World position where the ball centre sits in the bar (plus ``extra_m`` forward)."""
        pos, orn = self.client.getBasePositionAndOrientation(self.robot_id)  # the pose only (every dribbling tick)
        phi = yaw_of(orn)
        d = self.pocket_distance_m + extra_m
        return pos[0] + d * math.cos(phi), pos[1] + d * math.sin(phi)

    # -- dribbling -------------------------------------------------------------------------
    @property
    def hold_distance_m(self) -> float:
        """Robot centre to ball centre while dribbling."""
        return self.pocket_distance_m + self.HOLD_EXTRA_M

    @property
    def ball_attached(self) -> bool:
        return self._constraint_id is not None

    def attach_ball(self, max_force_n: float) -> None:
        """Hold the ball at the bar with a point-to-point constraint of limited force."""
        self.detach_ball()
        cid = self.client.createConstraint(
            self.robot_id, -1, self.ball_id, -1, p.JOINT_POINT2POINT, (0, 0, 0),
            (self.hold_distance_m, 0.0, self.ball_radius_m - self._base_z_m), (0, 0, 0),
        )
        self.client.changeConstraint(cid, maxForce=max_force_n)
        self._constraint_id = cid

    def detach_ball(self) -> None:
        if self._constraint_id is not None:
            self.client.removeConstraint(self._constraint_id)
            self._constraint_id = None

    def ball_drift_m(self) -> float:
        """Distance of the ball centre from its dribbling hold point."""
        hx, hy = self.pocket_point(self.HOLD_EXTRA_M)
        bx, by = self.ball_position()
        return math.hypot(bx - hx, by - hy)
