"""The B21 robot model: a round synchro-drive base carrying a 6-DOF arm with a tool point.

The arm is pybullet_data's xarm6 (a stand-in for the B21's PowerCube arm), uniformly scaled by
``arm_scale`` (at 1.4 it reaches about 1 m, like a human arm). The URDF is generated at load
time from ``xarm/xarm6_robot.urdf``: its ``world`` link becomes the base (a friction-free
cylinder whose frame lies on the floor at the robot centre, x forward), and a ``tool`` link is
appended ``tool_length_m`` beyond the flange (the grasp point; its two fingers are visual only,
the grasp itself is a fixed constraint made by the world).

``B21Kinematics`` keeps a second, never-stepped physics client with the robot fixed at the
origin, so inverse kinematics in the base frame never disturbs the simulated robot.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import pybullet as p
import pybullet_data
from pybullet_utils.bullet_client import BulletClient

from hri_pipeline.sim.world import new_client

ARM_URDF = "xarm/xarm6_robot.urdf"
ARM_JOINTS = ("joint1", "joint2", "joint3", "joint4", "joint5", "joint6")
TOOL_LINK = "tool"

_WORLD_BLOCK_START = '<link name="world"/>'
_WORLD_BLOCK_END = "</joint>"


@dataclass(frozen=True)
class B21Geometry:
    """Dimensions of the robot (all in real, scaled metres).

    The base is lower than the table tops (0.575 m underside), so it may stand partly under a
    table edge; the arm column, mounted at ``mount_forward_m`` ahead of the centre, is what
    keeps it ``>= 0.1 m`` behind the edge.
    """

    base_radius_m: float = 0.26
    base_height_m: float = 0.45
    base_mass_kg: float = 120.0
    arm_scale: float = 1.4
    mount_forward_m: float = 0.0
    tool_length_m: float = 0.12

    def __post_init__(self) -> None:
        if min(self.base_radius_m, self.base_height_m, self.base_mass_kg, self.arm_scale) <= 0:
            raise ValueError("B21 dimensions must be positive")


def b21_urdf_text(geometry: B21Geometry) -> str:
    """The B21 URDF (in unscaled units: load it with ``globalScaling=geometry.arm_scale``)."""
    data = Path(pybullet_data.getDataPath())
    text = (data / ARM_URDF).read_text()
    start = text.index(_WORLD_BLOCK_START)
    end = text.index(_WORLD_BLOCK_END, start) + len(_WORLD_BLOCK_END)
    s = geometry.arm_scale
    r, h, m = geometry.base_radius_m / s, geometry.base_height_m / s, geometry.base_mass_kg
    i_xx = m * (3 * r * r + h * h) / 12.0
    i_zz = m * r * r / 2.0
    base = f"""<link name="b21_base">
    <inertial><origin xyz="0 0 {h / 2}"/><mass value="{m}"/>
      <inertia ixx="{i_xx}" ixy="0" ixz="0" iyy="{i_xx}" iyz="0" izz="{i_zz}"/></inertial>
    <visual><origin xyz="0 0 {h / 2}"/><geometry><cylinder radius="{r}" length="{h}"/></geometry>
      <material name="B21Red"><color rgba="0.7 0.15 0.1 1"/></material></visual>
    <collision><origin xyz="0 0 {h / 2}"/><geometry><cylinder radius="{r}" length="{h}"/></geometry>
    </collision>
  </link>
  <joint name="mount_joint" type="fixed">
    <parent link="b21_base"/><child link="link_base"/>
    <origin rpy="0 0 0" xyz="{geometry.mount_forward_m / s} 0 {h}"/>
  </joint>"""
    t = geometry.tool_length_m / s
    finger = 0.5 * t
    tool = f"""<link name="{TOOL_LINK}">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <visual><origin xyz="0 0.05 {-finger / 2}"/><geometry><box size="0.02 0.01 {finger}"/></geometry>
      <material name="Grey"><color rgba="0.3 0.3 0.3 1"/></material></visual>
    <visual><origin xyz="0 -0.05 {-finger / 2}"/><geometry><box size="0.02 0.01 {finger}"/></geometry>
      <material name="Grey"/></visual>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link6"/><child link="{TOOL_LINK}"/><origin rpy="0 0 0" xyz="0 0 {t}"/>
  </joint>
</robot>"""
    text = text[:start] + base + text[end:]
    text = text.replace("</robot>", tool)
    return text.replace("package://xarm_description/", f"{data / 'xarm' / 'xarm_description'}/")


def load_b21(client: BulletClient, geometry: B21Geometry, fixed_base: bool = False) -> int:
    """Load the B21 into ``client`` at the origin; return its body id."""
    fd, path = tempfile.mkstemp(suffix=".urdf", prefix="b21_")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(b21_urdf_text(geometry))
        return client.loadURDF(
            path, useFixedBase=fixed_base, globalScaling=geometry.arm_scale
        )
    finally:
        os.unlink(path)


def joint_index_map(client: BulletClient, body: int) -> dict[str, int]:
    """Joint and link name -> index (a link's index is that of its parent joint)."""
    names: dict[str, int] = {}
    for j in range(client.getNumJoints(body)):
        info = client.getJointInfo(body, j)
        names[info[1].decode()] = j
        names[info[12].decode()] = j
    return names


@dataclass(frozen=True)
class IKSolution:
    """Joint angles (rad) and how far the tool then is from the target (m, rad)."""

    q_rad: tuple[float, ...]
    position_error_m: float
    orientation_error_rad: float


class B21Kinematics:
    """Inverse kinematics of the arm in the base frame, on a private kinematic copy."""

    def __init__(self, geometry: B21Geometry) -> None:
        self.client = new_client()
        self.body = load_b21(self.client, geometry, fixed_base=True)
        index = joint_index_map(self.client, self.body)
        self.joints = [index[n] for n in ARM_JOINTS]
        self.tool_link = index[TOOL_LINK]
        info = [self.client.getJointInfo(self.body, j) for j in self.joints]
        self.q_min_rad = np.array([i[8] for i in info])
        self.q_max_rad = np.array([i[9] for i in info])

    def _set(self, q_rad: Sequence[float]) -> None:
        for j, q in zip(self.joints, q_rad):
            self.client.resetJointState(self.body, j, float(q))

    def tool_pose(self, q_rad: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
        """Tool point position and orientation (xyzw) in the base frame at ``q_rad``."""
        self._set(q_rad)
        s = self.client.getLinkState(self.body, self.tool_link, computeForwardKinematics=1)
        return np.array(s[4]), np.array(s[5])

    def joint_inertia(self, q_rad: Sequence[float]) -> np.ndarray:
        """Diagonal of the arm's joint-space mass matrix at ``q_rad`` (kg m^2): the inertia
        each joint's drive accelerates, which grows with how far the arm is stretched out."""
        return np.diag(np.asarray(self.client.calculateMassMatrix(self.body, [float(q) for q in q_rad])))

    def solve(
        self,
        position_m: Sequence[float],
        orientation_xyzw: Sequence[float],
        seed_q_rad: Sequence[float],
        refinements: int = 10,
    ) -> IKSolution:
        """Damped-least-squares IK within the joint limits, seeded at ``seed_q_rad``, re-seeded
        ``refinements`` times from its own answer (the null-space pull goes to the current
        solution: pulling towards a fixed far rest pose leaves mm-to-cm errors)."""
        lo, hi = self.q_min_rad.tolist(), self.q_max_rad.tolist()
        ranges = [b - a for a, b in zip(lo, hi)]
        q = list(seed_q_rad)
        for _ in range(refinements):
            self._set(q)
            q = list(
                self.client.calculateInverseKinematics(
                    self.body, self.tool_link, list(position_m), list(orientation_xyzw),
                    lowerLimits=lo, upperLimits=hi, jointRanges=ranges, restPoses=q,
                    maxNumIterations=100, residualThreshold=1e-5,
                )
            )
            q = np.clip(q, self.q_min_rad, self.q_max_rad).tolist()
        pos, orn = self.tool_pose(q)
        err_p = float(np.linalg.norm(pos - np.asarray(position_m)))
        dot = abs(float(np.dot(orn, np.asarray(orientation_xyzw))))
        err_o = 2.0 * math.acos(min(1.0, dot))
        return IKSolution(tuple(float(v) for v in q), err_p, err_o)

    def close(self) -> None:
        try:
            self.client.disconnect()
        except p.error:
            pass


@dataclass(frozen=True)
class ArmNoise:
    """Arm tracking and sensing noise (every draw from the caller's generator).

    ``gain_rel_std``: per-episode relative spread of the joint servo stiffness (how closely the
    arm follows its reference, hence how long it settles); ``target_std_rad``: white jitter on
    the servo set-points, one draw per control period; ``encoder_std_rad``: white noise on
    the joint readings the controller sees. ``enabled=False`` never touches the generator.
    """

    enabled: bool = True
    gain_rel_std: float = 0.15
    target_std_rad: float = 0.001
    encoder_std_rad: float = 0.001

    @classmethod
    def off(cls) -> "ArmNoise":
        return cls(enabled=False)
