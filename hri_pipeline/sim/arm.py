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
import math
from importlib import resources
from typing import Callable, Mapping, Sequence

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
        # a bound pybullet call (the client id positional where pybullet takes it so)
        self.joint_states = functools.partial(p.getJointStates, self.arm, self.joint_indices, self.client_id)
        """The two joints' pybullet states (position, velocity, reaction forces, applied torque)."""
        self._bias_nm = [0.0, 0.0]
        self.inverse_dynamics: Callable[[Sequence[float], Sequence[float], Sequence[float]], tuple[float, float]] = (
            PlanarDynamics.identified(self).torques)
        """``inverse_dynamics(q, qd, qdd)``: joint torques (Nm) producing the accelerations ``qdd``
        at (q, qd), the rigid-body model only (no friction, no disturbance): pybullet's own
        model, in closed form (``PlanarDynamics``)."""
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
        self._bias_nm = [0.0, 0.0]
        for j, q, qd in zip(self.joint_indices, q_rad, qd_radps):
            self.client.resetJointState(self.arm, j, float(q), float(qd))

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """True joint positions (rad) and velocities (rad/s)."""
        states = self.joint_states()
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def measure_joints(self, rng: np.random.Generator) -> tuple[list[float], list[float]]:
        """Encoder reading: positions (rad) and velocity estimates (rad/s) with sensor noise (four
        standard normals: q1, q2, qd1, qd2; none drawn by the ideal arm)."""
        s1, s2 = self.joint_states()
        q, qd = [s1[0], s2[0]], [s1[1], s2[1]]
        if not self.noise:
            return q, qd
        n1, n2, m1, m2 = rng.standard_normal(4).tolist()
        eq, ev = self.encoder_noise_rad, self.velocity_noise_radps
        return [q[0] + eq * n1, q[1] + eq * n2], [qd[0] + ev * m1, qd[1] + ev * m2]

    def pen_xy_m(self) -> np.ndarray:
        """Position of the pen tip in the horizontal plane (m)."""
        return np.array(self.client.getLinkState(self.arm, self.pen_link)[4][:2])

    # -- actuation -------------------------------------------------------------------------
    def begin_episode(self, rng: np.random.Generator) -> None:
        """Draw this episode's torque bias (unmodelled friction, cable drag); zero without noise."""
        self._bias_nm = (
            (self.torque_bias_nm * rng.standard_normal(2)).tolist() if self.noise else [0.0, 0.0]
        )

    def torque_ticker(self, normals: NormalStream | None) -> Callable[[float, float], tuple[float, float, float, float]]:
        """The control ticks of a torque loop: ``tick(tau1, tau2)`` applies the joint torques (Nm)
        for one control period (zero-order hold over the physics substeps), saturated at
        ``torque_max_nm``, plus the episode's bias and white noise, minus viscous friction, then
        returns the encoder reading ``(q1, q2, qd1, qd2)`` as ``measure_joints`` reads it. The
        tick's six noise draws come from ``normals``, a stream of the episode's generator
        (torque noise, then position and velocity noise; ``None`` for the ideal arm, which draws
        nothing).

        Made once per loop, after ``begin_episode``, with everything a tick needs bound in the
        closure: this runs at the physics rate. Only the ticker may step the world while it is
        used (it carries the joint velocities that friction acts on from tick to tick)."""
        if self.noise and normals is None:
            raise ValueError("a noisy arm's ticks draw their noise from a NormalStream")
        take = normals.take if self.noise and normals is not None else None
        arm, joints, client, torque_mode = self.arm, self.joint_indices, self.client_id, p.TORQUE_CONTROL
        set_torques, step, states = p.setJointMotorControlArray, p.stepSimulation, p.getJointStates
        (max1, max2), (damping1, damping2) = self.torque_max_nm.tolist(), self.joint_damping_nms.tolist()
        sd1, sd2 = self.torque_noise_nm.tolist()
        bias1, bias2 = self._bias_nm
        encoder, velocity = self.encoder_noise_rad, self.velocity_noise_radps
        dt, substeps = self.dt_control_s, self.substeps_per_control
        substep_range = range(substeps)
        s1, s2 = states(arm, joints, client)
        qd1, qd2 = s1[1], s2[1]  # true velocities, for the friction of the next tick
        at = self._physics_steps

        def tick(tau1: float, tau2: float) -> tuple[float, float, float, float]:
            nonlocal qd1, qd2, at
            if self._physics_steps != at:
                raise RuntimeError("the arm was stepped outside its torque ticker")
            t1 = max1 if tau1 > max1 else -max1 if tau1 < -max1 else tau1  # saturated
            t2 = max2 if tau2 > max2 else -max2 if tau2 < -max2 else tau2
            if take is not None:
                w1, w2, n1, n2, m1, m2 = take(6)
                t1 += bias1 + sd1 * w1
                t2 += bias2 + sd2 * w2
            forces = [t1 - damping1 * qd1, t2 - damping2 * qd2]
            self._energy_j += (abs(t1 * qd1) + abs(t2 * qd2)) * dt  # the motors' work (sim.energy), held over the period
            for _ in substep_range:
                set_torques(arm, joints, torque_mode, forces=forces, physicsClientId=client)
                step(client)
            at = self._physics_steps = at + substeps
            s1, s2 = states(arm, joints, client)
            q1, q2, qd1, qd2 = s1[0], s2[0], s1[1], s2[1]
            if take is None:
                return q1, q2, qd1, qd2
            return q1 + encoder * n1, q2 + encoder * n2, qd1 + velocity * m1, qd2 + velocity * m2

        return tick


class PlanarDynamics:
    """The rigid-body dynamics of a planar two-revolute arm in closed form:
    ``M(q2) qdd + h(q2) [-(2 qd1 qd2 + qd2^2), qd1^2]``, with ``M11 = a + 2 (b cos q2 - e sin q2)``,
    ``M12 = d + b cos q2 - e sin q2``, ``M22 = d`` and ``h = b sin q2 + e cos q2`` (``-dM11/dq2 / 2``).

    ``identified`` reads ``a, b, d, e`` off pybullet's mass matrix of the loaded arm and checks
    the closed form against pybullet's inverse dynamics: the same torques to rounding, at about
    a third of the cost of a ``calculateInverseDynamics`` call (this runs every control tick)."""

    CHECK_STATES = 20
    CHECK_RTOL = 1e-9

    def __init__(self, a: float, b: float, d: float, e: float) -> None:
        self.a, self.b, self.d, self.e = a, b, d, e

    @classmethod
    def identified(cls, world: "PowerCubeArmWorld") -> "PlanarDynamics":
        """From ``world``'s mass matrix at q2 = 0 and pi/2; ValueError if pybullet's inverse
        dynamics of the arm is not this closed form (e.g. joint axes that are not parallel)."""
        def mass_matrix(q2: float) -> np.ndarray:
            return np.array(p.calculateMassMatrix(world.arm, [0.0, q2], physicsClientId=world.client_id))

        m0, m90 = mass_matrix(0.0), mass_matrix(np.pi / 2.0)
        d = float(m0[1, 1])
        b = float(m0[0, 1]) - d
        e = d - float(m90[0, 1])
        model = cls(float(m0[0, 0]) - 2.0 * b, b, d, e)
        rng = np.random.default_rng(0)
        for _ in range(cls.CHECK_STATES):
            q, qd, qdd = rng.uniform(-2.5, 2.5, 2).tolist(), rng.uniform(-1.5, 1.5, 2).tolist(), rng.uniform(-50, 50, 2).tolist()
            expected = np.array(p.calculateInverseDynamics(world.arm, q, qd, qdd, 0, world.client_id))
            got = np.array(model.torques(q, qd, qdd))
            if not np.allclose(got, expected, rtol=cls.CHECK_RTOL, atol=cls.CHECK_RTOL * np.abs(expected).max()):
                raise ValueError(f"the arm's inverse dynamics is not that of a planar two-revolute arm: {got} vs pybullet's {expected}")
        return model

    def torques(self, q: Sequence[float], qd: Sequence[float], qdd: Sequence[float]) -> tuple[float, float]:
        """Joint torques (Nm) for accelerations ``qdd`` at (q, qd); plain floats, as it runs every tick."""
        c, s = math.cos(q[1]), math.sin(q[1])
        coupling = self.b * c - self.e * s
        m11, m12, m22 = self.a + 2.0 * coupling, self.d + coupling, self.d
        h = self.b * s + self.e * c
        qd1, qd2 = qd[0], qd[1]
        return (m11 * qdd[0] + m12 * qdd[1] - h * (2.0 * qd1 * qd2 + qd2 * qd2),
                m12 * qdd[0] + m22 * qdd[1] + h * qd1 * qd1)
