"""``reach(q, qdot -> q_g, qdot_g)``: arrive at a joint-space waypoint with a given joint velocity.

The controller plans a synchronised time-optimal ramp-cruise-ramp profile from the measured
state to the goal under the arm's speed/acceleration limits (``joint_trajectory``), then tracks
it with computed-torque control (inverse-dynamics feed-forward of the reference acceleration
plus a PD correction). The episode ends on the first control tick at which every joint is
within ``position_tolerance_rad`` of ``q_g`` and within ``velocity_tolerance_radps`` of
``qd_g`` (for a non-zero goal velocity this is the tick at which the waypoint is crossed).
After the planned duration the reference keeps moving at ``qd_g``.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from hri_pipeline.sim.arm import JOINT_NAMES, PowerCubeArmWorld
from hri_pipeline.sim.normals import NormalStream
from hri_pipeline.skills.base import FAILURE_TIMEOUT, FAILURE_UNREACHABLE, Outcome, check_params
from hri_pipeline.skills.joint_trajectory import JointTrajectory, plan_synchronised

TRAJECTORY_COLUMNS = ("t", "q1", "q2", "qd1", "qd2")
_LIMIT_SLACK = 1e-6
_HARD_LIMIT_MARGIN_RAD = 0.05
_REFERENCE_BLOCK_TICKS = 240


class Reach:
    """Reach a joint-space waypoint ``(q1_g, q2_g)`` with joint velocity ``(qd1_g, qd2_g)``."""

    name = "reach"
    parameter_names = ("q1", "q2", "qd1", "qd2", "q1_g", "q2_g", "qd1_g", "qd2_g")

    def __init__(
        self,
        position_tolerance_rad: float = 0.01,
        velocity_tolerance_radps: float = 0.05,
        timeout_s: float = 10.0,
        bandwidth_radps: float = 20.0,
    ) -> None:
        if min(position_tolerance_rad, velocity_tolerance_radps, timeout_s, bandwidth_radps) <= 0:
            raise ValueError("tolerances, timeout and bandwidth must be positive")
        self.position_tolerance_rad = float(position_tolerance_rad)
        self.velocity_tolerance_radps = float(velocity_tolerance_radps)
        self.timeout_s = float(timeout_s)
        self.bandwidth_radps = float(bandwidth_radps)

    # -- Skill protocol --------------------------------------------------------------------
    def reset_to(self, world: PowerCubeArmWorld, params: Mapping[str, float]) -> None:
        """Put the arm at (q1, q2) moving with (qd1, qd2); a moving start is allowed."""
        check_params(self, params)
        world.set_joint_state(
            [params["q1"], params["q2"]], [params["qd1"], params["qd2"]]
        )

    def start_state(self, world: PowerCubeArmWorld) -> dict[str, float]:
        """The arm's current joint state as start parameters ``q1, q2, qd1, qd2``."""
        q, qd = world.joint_state()
        return self._state_dict(q.tolist(), qd.tolist())

    def execute(
        self,
        world: PowerCubeArmWorld,
        params: Mapping[str, float],
        rng: np.random.Generator,
        record_trajectory: bool = False,
    ) -> Outcome:
        """Track a time-optimal profile from the measured state to the goal; see module doc."""
        check_params(self, params)
        q_goal = np.array([params["q1_g"], params["q2_g"]], dtype=float)
        qd_goal = np.array([params["qd1_g"], params["qd2_g"]], dtype=float)
        world.begin_episode(rng)
        q, qd = world.measure_joints(rng)
        if not self._goal_is_valid(world, q_goal, qd_goal):
            return self._outcome(0.0, FAILURE_UNREACHABLE, q, qd, None)
        plan = plan_synchronised(
            np.array(q), np.array(qd), q_goal, qd_goal, world.qdot_max_radps, world.qddot_max_radps2
        )
        if not self._stays_within_hard_limits(world, plan):
            return self._outcome(0.0, FAILURE_UNREACHABLE, q, qd, None)
        return self._track(
            world, plan, q, qd, q_goal.tolist(), qd_goal.tolist(), rng, record_trajectory
        )

    def _track(
        self,
        world: PowerCubeArmWorld,
        plan: JointTrajectory,
        q: list[float],
        qd: list[float],
        q_goal: list[float],
        qd_goal: list[float],
        rng: np.random.Generator,
        record_trajectory: bool,
    ) -> Outcome:
        """Computed-torque PID tracking of ``plan``, one reference sample per control tick."""
        w = self.bandwidth_radps  # triple closed-loop pole at -w
        kp, kd, ki = 3.0 * w * w, 3.0 * w, w**3
        dt = world.dt_control_s
        tol_q, tol_qd = self.position_tolerance_rad, self.velocity_tolerance_radps
        n_ticks = int(np.ceil(self.timeout_s / dt - 1e-9))
        ticks_s = np.arange(n_ticks) * dt
        # the reference is sampled as far as the plan goes and then a block at a time (most
        # episodes end near the plan's end, long before the timeout)
        reference = self._reference(world, plan, ticks_s[: int(plan.duration_s / dt) + _REFERENCE_BLOCK_TICKS])
        sampled = len(reference)
        integral1 = integral2 = 0.0
        world.reset_energy()
        inverse_dynamics = world.inverse_dynamics
        (q1, q2), (qd1, qd2), (g1, g2), (gd1, gd2) = q, qd, q_goal, qd_goal
        rows: list[list[float]] | None = [] if record_trajectory else None
        # the two joints spelt out and the tick bound once: this loop runs at the physics rate
        with NormalStream(rng) as normals:  # the ticks' noise, as if drawn tick by tick
            tick = world.torque_ticker(normals)
            for k in range(n_ticks + 1):
                if rows is not None:
                    rows.append([k * dt, q1, q2, qd1, qd2])
                if (abs(q1 - g1) <= tol_q and abs(qd1 - gd1) <= tol_qd
                        and abs(q2 - g2) <= tol_q and abs(qd2 - gd2) <= tol_qd):  # arrived
                    return self._outcome(k * dt, None, [q1, q2], [qd1, qd2], rows, world.energy_j)
                if k == n_ticks:
                    break
                if k == sampled:
                    reference += self._reference(world, plan, ticks_s[k : k + _REFERENCE_BLOCK_TICKS])
                    sampled = len(reference)
                q1_ref, q2_ref, qd1_ref, qd2_ref, qdd1_ref, qdd2_ref = reference[k]
                e1, e2 = q1_ref - q1, q2_ref - q2
                integral1 += e1 * dt
                integral2 += e2 * dt
                tau1, tau2 = inverse_dynamics(
                    (q1, q2), (qd1, qd2),
                    (qdd1_ref + kp * e1 + kd * (qd1_ref - qd1) + ki * integral1,
                     qdd2_ref + kp * e2 + kd * (qd2_ref - qd2) + ki * integral2),
                )
                q1, q2, qd1, qd2 = tick(tau1, tau2)
        return self._outcome(n_ticks * dt, FAILURE_TIMEOUT, [q1, q2], [qd1, qd2], rows, world.energy_j)

    # -- helpers ---------------------------------------------------------------------------
    @staticmethod
    def _reference(
        world: PowerCubeArmWorld, plan: JointTrajectory, t_s: np.ndarray
    ) -> list[tuple[float, float, float, float, float, float]]:
        """Reference (q1, q2, qd1, qd2, qdd1, qdd2) at each of ``t_s``, as plain floats.

        Past the plan's end the reference moves on at ``qd_g``; it is held inside the hard
        limits so that a missed waypoint cannot drive the arm into its end stops.
        """
        q_ref, qd_ref, qdd_ref = [], [], []
        for profile, lo, hi in zip(plan.profiles, world.hard_min_rad, world.hard_max_rad):
            q, qd, qdd = profile.sample(t_s)
            lo, hi = lo + _HARD_LIMIT_MARGIN_RAD, hi - _HARD_LIMIT_MARGIN_RAD
            inside = (q >= lo) & (q <= hi)
            q_ref.append(np.clip(q, lo, hi).tolist())
            qd_ref.append((qd * inside).tolist())
            qdd_ref.append((qdd * inside).tolist())
        return list(zip(*q_ref, *qd_ref, *qdd_ref))

    @staticmethod
    def _goal_is_valid(world: PowerCubeArmWorld, q_goal: np.ndarray, qd_goal: np.ndarray) -> bool:
        return bool(
            np.all(q_goal >= world.q_min_rad - _LIMIT_SLACK)
            and np.all(q_goal <= world.q_max_rad + _LIMIT_SLACK)
            and np.all(np.abs(qd_goal) <= world.qdot_max_radps + _LIMIT_SLACK)
        )

    @staticmethod
    def _stays_within_hard_limits(world: PowerCubeArmWorld, plan: JointTrajectory) -> bool:
        for profile, lo, hi in zip(plan.profiles, world.hard_min_rad, world.hard_max_rad):
            q_lo, q_hi = profile.extreme_positions()
            if q_lo < lo or q_hi > hi:
                return False
        return True

    @staticmethod
    def _state_dict(q: list[float], qd: list[float]) -> dict[str, float]:
        state = {name: float(v) for name, v in zip(JOINT_NAMES, q)}
        state.update({f"qd{name[1:]}": float(v) for name, v in zip(JOINT_NAMES, qd)})
        return state

    @staticmethod
    def _outcome(
        duration_s: float,
        failure: str | None,
        q: list[float],
        qd: list[float],
        rows: list[list[float]] | None,
        energy_j: float = 0.0,
    ) -> Outcome:
        return Outcome(
            duration_s=float(duration_s),
            success=failure is None,
            failure=failure,
            final_state=Reach._state_dict(q, qd),
            trajectory=None if rows is None else np.asarray(rows, dtype=float),
            trajectory_columns=TRAJECTORY_COLUMNS if rows is not None else (),
            energy_j=energy_j,
        )
