"""Two joints of a PowerCube arm: a planar 2-revolute arm in pybullet, torque-driven.

The arm moves in the horizontal plane (joint axes vertical), so gravity loads the bearings but
not the joints. It is driven by joint torques (the built-in velocity motors are switched off);
the world offers what a real arm's driver offers: noisy encoder readings, torque commands that
are saturated and disturbed, inverse dynamics for feed-forward, and the speed/acceleration
limits a trajectory generator must respect.

Viscous joint friction ``joint_damping_nms * qd`` always acts and is not in the inverse-dynamics
model. Noise (on by default, every draw from the ``rng`` the caller passes):

* encoder noise on every position reading and velocity-estimate noise on every velocity reading;
* a per-episode torque bias per joint (unmodelled friction, cable drag), drawn by
  ``begin_episode``, plus white torque noise on every control tick (current-loop ripple).
"""

from __future__ import annotations

import functools
from importlib import resources
from typing import Mapping, Sequence

import numpy as np
import pybullet as p

from hri_pipeline.sim.normals import NormalStream
from hri_pipeline.sim.world import SimWorld

JOINT_NAMES: tuple[str, str] = ("q1", "q2")
URDF_RESOURCE = ("hri_pipeline.sim", "assets/powercube/powercube_2dof.urdf")

PerJoint = float | Mapping[str, float]
JointRange = Sequence[float] | Mapping[str, Sequence[float]]


def per_joint(value: PerJoint, name: str) -> np.ndarray:
    """A scalar (shared by both joints) or a ``{"q1": .., "q2": ..}`` dict as a 2-array."""
    if isinstance(value, Mapping):
        missing = [j for j in JOINT_NAMES if j not in value]
        if missing or set(value) - set(JOINT_NAMES):
            raise ValueError(f"{name} needs exactly the keys {JOINT_NAMES}, got {sorted(value)}")
        arr = np.array([float(value[j]) for j in JOINT_NAMES])
    else:
        arr = np.full(len(JOINT_NAMES), float(value))
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr}")
    return arr


def joint_range(value: JointRange) -> tuple[np.ndarray, np.ndarray]:
    """A ``[lo, hi]`` pair (shared) or ``{"q1": [lo, hi], "q2": [lo, hi]}`` as (lo, hi) arrays."""
    pairs = [value[j] for j in JOINT_NAMES] if isinstance(value, Mapping) else [value] * 2
    lo = np.array([float(p[0]) for p in pairs])
    hi = np.array([float(p[1]) for p in pairs])
    if np.any(lo >= hi):
        raise ValueError(f"joint range needs lo < hi, got {value}")
    return lo, hi


class PowerCubeArmWorld(SimWorld):
    """A 2-DOF planar PowerCube arm (links 0.35 m / 2.0 kg and 0.30 m / 1.2 kg) on a fixed base.

    ``qdot_max_radps`` / ``qddot_max_radps2`` are the limits trajectories must respect;
    ``joint_range_rad`` is the commanded workspace, which must keep a stopping distance
    ``qdot_max^2 / (2 qddot_max)`` inside the URDF's hard limits (q1 +-2.9, q2 +-2.7 rad).

    The defaults (limits 0.9 / 1.2 rad/s and 1.5 / 2.5 rad/s^2, proximal joint slower) give a
    mean reach of ~2.8 s over random waypoints, the paper's 2.9 s. Disturbances are per joint
    because the joints differ in sensitivity: with joint 1's torque held, joint 2 sees an
    effective inertia of only ~0.005 kg m^2 (about 200 rad/s^2 per Nm), so 5 mNm on joint 2
    disturbs about as much as 30 mNm on joint 1. ``noise=False`` gives an ideal arm that never
    draws from the generator (friction still acts; it is deterministic).
    """

    def __init__(
        self,
        physics_hz: float = 240.0,
        control_hz: float = 120.0,
        qdot_max_radps: PerJoint = {"q1": 0.9, "q2": 1.2},  # noqa: B006 (read-only)
        qddot_max_radps2: PerJoint = {"q1": 1.5, "q2": 2.5},  # noqa: B006
        joint_range_rad: JointRange = {"q1": (-2.5, 2.5), "q2": (-2.2, 2.2)},  # noqa: B006
        torque_max_nm: PerJoint = {"q1": 40.0, "q2": 20.0},  # noqa: B006
        joint_damping_nms: PerJoint = {"q1": 0.05, "q2": 0.01},  # noqa: B006
        noise: bool = True,
        encoder_noise_rad: float = 2e-4,
        velocity_noise_radps: float = 5e-3,
        torque_noise_nm: PerJoint = {"q1": 0.03, "q2": 0.005},  # noqa: B006
        torque_bias_nm: PerJoint = {"q1": 0.03, "q2": 0.005},  # noqa: B006
        gui: bool = False,
    ) -> None:
        super().__init__(physics_hz=physics_hz, control_hz=control_hz, gui=gui)
        self.qdot_max_radps = per_joint(qdot_max_radps, "qdot_max_radps")
        self.qddot_max_radps2 = per_joint(qddot_max_radps2, "qddot_max_radps2")
        self.torque_max_nm = per_joint(torque_max_nm, "torque_max_nm")
        if np.any(self.qdot_max_radps <= 0) or np.any(self.qddot_max_radps2 <= 0):
            raise ValueError("speed and acceleration limits must be positive")
        self.q_min_rad, self.q_max_rad = joint_range(joint_range_rad)
        self.noise = bool(noise)
        self.encoder_noise_rad = float(encoder_noise_rad)
        self.velocity_noise_radps = float(velocity_noise_radps)
        self.torque_noise_nm = per_joint(torque_noise_nm, "torque_noise_nm")
        self.torque_bias_nm = per_joint(torque_bias_nm, "torque_bias_nm")

        with resources.as_file(resources.files(URDF_RESOURCE[0]) / URDF_RESOURCE[1]) as urdf:
            self.arm = self.client.loadURDF(str(urdf), useFixedBase=True)
        self.joint_indices = [self._joint_index(name) for name in JOINT_NAMES]
        self.pen_link = self.client.getNumJoints(self.arm) - 1
        info = [self.client.getJointInfo(self.arm, j) for j in self.joint_indices]
        self.hard_min_rad = np.array([i[8] for i in info])
        self.hard_max_rad = np.array([i[9] for i in info])
        margin = self.qdot_max_radps**2 / (2.0 * self.qddot_max_radps2)
        if np.any(self.q_min_rad - margin < self.hard_min_rad) or np.any(
            self.q_max_rad + margin > self.hard_max_rad
        ):
            raise ValueError(
                f"joint_range_rad {joint_range_rad} plus stopping distance {margin} rad exceeds "
                f"the hard limits [{self.hard_min_rad}, {self.hard_max_rad}]"
            )
        self.joint_damping_nms = per_joint(joint_damping_nms, "joint_damping_nms")
        for link in range(-1, self.client.getNumJoints(self.arm)):
            self.client.changeDynamics(
                self.arm, link, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0
            )
        self.client.setJointMotorControlArray(
            self.arm, self.joint_indices, self.client.VELOCITY_CONTROL, forces=[0.0, 0.0]
        )
        # bound pybullet calls (the client id positional where pybullet takes it so) and
        # plain-float copies for the per-tick hot path
        self.joint_states = functools.partial(p.getJointStates, self.arm, self.joint_indices, self.client_id)
        """The two joints' pybullet states (position, velocity, reaction forces, applied torque)."""
        self._tau_max = self.torque_max_nm.tolist()
        self._damping = self.joint_damping_nms.tolist()
        self._tau_noise = self.torque_noise_nm.tolist()
        self._bias_nm = [0.0, 0.0]
        self._read_at: tuple[int, float, float] | None = None  # (physics step, qd1, qd2) last measured
        self.mark_baseline()

    def _joint_index(self, name: str) -> int:
        for j in range(self.client.getNumJoints(self.arm)):
            if self.client.getJointInfo(self.arm, j)[1].decode() == name:
                return j
        raise KeyError(f"joint {name!r} not in the PowerCube URDF")

    # -- state -----------------------------------------------------------------------------
    def set_joint_state(self, q_rad: Sequence[float], qd_radps: Sequence[float]) -> None:
        """Reset the world to its baseline, then put the joints at ``q_rad`` moving at ``qd_radps``."""
        self.restore_baseline()
        self._read_at = None
        self._bias_nm = [0.0, 0.0]
        for j, q, qd in zip(self.joint_indices, q_rad, qd_radps):
            self.client.resetJointState(self.arm, j, float(q), float(qd))

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """True joint positions (rad) and velocities (rad/s)."""
        states = self.joint_states()
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def set_joint_torques(self, torques_nm: Sequence[float]) -> None:
        """Command the two joints' motor torques for the next physics step."""
        p.setJointMotorControlArray(self.arm, self.joint_indices, p.TORQUE_CONTROL, forces=torques_nm,
                                    physicsClientId=self.client_id)

    def measure_joints(self, rng: np.random.Generator) -> tuple[list[float], list[float]]:
        """Encoder reading: positions (rad) and velocity estimates (rad/s) with sensor noise.

        Plain float lists: this runs on every control tick.
        """
        return self._read_joints(rng.standard_normal(4).tolist() if self.noise else None)

    def _read_joints(self, noise: Sequence[float] | None) -> tuple[list[float], list[float]]:
        """The joint reading plus ``noise`` (four standard normals: q1, q2, qd1, qd2; None: ideal)."""
        s1, s2 = self.joint_states()
        q1, qd1, q2, qd2 = s1[0], s1[1], s2[0], s2[1]
        self._read_at = (self._physics_steps, qd1, qd2)  # _apply_torque's damping needs these too
        if noise is None:
            return [q1, q2], [qd1, qd2]
        n1, n2, m1, m2 = noise
        eq, ev = self.encoder_noise_rad, self.velocity_noise_radps
        return [q1 + eq * n1, q2 + eq * n2], [qd1 + ev * m1, qd2 + ev * m2]

    def pen_xy_m(self) -> np.ndarray:
        """Position of the pen tip in the horizontal plane (m)."""
        return np.array(self.client.getLinkState(self.arm, self.pen_link)[4][:2])

    # -- actuation -------------------------------------------------------------------------
    def begin_episode(self, rng: np.random.Generator) -> None:
        """Draw this episode's torque bias (unmodelled friction, cable drag); zero without noise."""
        self._bias_nm = (
            (self.torque_bias_nm * rng.standard_normal(2)).tolist() if self.noise else [0.0, 0.0]
        )

    def inverse_dynamics(
        self, q_rad: Sequence[float], qd_radps: Sequence[float], qdd_radps2: Sequence[float]
    ) -> list[float]:
        """Joint torques (Nm) producing ``qdd_radps2`` at (q, qd): the rigid-body model only
        (no friction, no disturbance)."""
        return list(p.calculateInverseDynamics(self.arm, q_rad, qd_radps, qdd_radps2, 0, self.client_id))  # flags 0: the default

    def step_torque(self, torque_nm: Sequence[float], rng: np.random.Generator) -> None:
        """Apply ``torque_nm`` for one control period (zero-order hold over the physics substeps):
        saturated at ``torque_max_nm``, plus bias and white noise, minus viscous friction."""
        self._apply_torque(torque_nm, rng.standard_normal(2).tolist() if self.noise else None)

    def step_and_measure(
        self, torque_nm: Sequence[float], normals: NormalStream
    ) -> tuple[list[float], list[float]]:
        """``step_torque`` then ``measure_joints`` (one control tick of a torque loop), the
        tick's six noise draws taken from ``normals`` (a stream of the episode's generator):
        the same numbers, in the same order."""
        if not self.noise:
            self._apply_torque(torque_nm, None)
            return self._read_joints(None)
        noise = normals.take(6)
        self._apply_torque(torque_nm, noise[:2])
        return self._read_joints(noise[2:])

    def _apply_torque(self, torque_nm: Sequence[float], noise: Sequence[float] | None) -> None:
        """``step_torque`` with its white torque noise given (two standard normals; None: ideal)."""
        t1 = min(max(float(torque_nm[0]), -self._tau_max[0]), self._tau_max[0])
        t2 = min(max(float(torque_nm[1]), -self._tau_max[1]), self._tau_max[1])
        if noise is not None:
            w1, w2 = noise
            t1 += self._bias_nm[0] + self._tau_noise[0] * w1
            t2 += self._bias_nm[1] + self._tau_noise[1] * w2
        read = self._read_at
        if read is not None and read[0] == self._physics_steps:  # measured since the last step
            qd1, qd2 = read[1], read[2]
        else:
            s1, s2 = self.joint_states()
            qd1, qd2 = s1[1], s2[1]
        forces = [t1 - self._damping[0] * qd1, t2 - self._damping[1] * qd2]
        self.add_energy((abs(t1 * qd1) + abs(t2 * qd2)) * self.dt_control_s)  # the motors' work (sim.energy), held over the period
        for _ in range(self.substeps_per_control):
            self.set_joint_torques(forces)
            self.step_physics()
