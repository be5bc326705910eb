"""Time-optimal, synchronised joint trajectories under speed and acceleration limits.

Each joint follows a *ramp-cruise-ramp* profile: from its start velocity ``v0`` it ramps with
``|qdd| = a_max`` to a cruise velocity ``vc``, cruises, and ramps to the goal velocity ``vg``,
arriving at the goal position exactly at the common duration ``T``. For a fixed ``T`` the
travelled distance grows monotonically with ``vc`` (its derivative is the cruise time), so the
profile for a given ``T`` is found by bisection on ``vc``. With non-zero boundary velocities the
set of feasible ``T`` of one joint can have a gap (a joint already moving fast over a short
distance cannot take "a little longer": it must turn back), so the synchronised duration is the
smallest time feasible for every joint, searched among the joints' analytic interval boundaries.

Pure numpy; no simulator here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_EPS = 1e-9


def _distance(vc: float, v0: float, vg: float, a: float, duration_s: float) -> float:
    """Distance of the ramp(v0->vc)-cruise(vc)-ramp(vc->vg) profile lasting ``duration_s``."""
    return vc * duration_s - ((vc - v0) * abs(vc - v0) + (vc - vg) * abs(vc - vg)) / (2.0 * a)


def _cruise_bounds(v0: float, vg: float, a: float, v_max: float, duration_s: float) -> tuple[float, float]:
    """Range of cruise velocities whose two ramps fit into ``duration_s``."""
    half = a * duration_s / 2.0
    mid = (v0 + vg) / 2.0
    return max(mid - half, -v_max), min(mid + half, v_max)


def _is_feasible(d: float, v0: float, vg: float, a: float, v_max: float, duration_s: float) -> bool:
    if a * duration_s < abs(vg - v0) - _EPS:
        return False
    lo, hi = _cruise_bounds(v0, vg, a, v_max, duration_s)
    if lo > hi + _EPS:
        return False
    tol = _EPS * (1.0 + abs(d))
    return (
        _distance(lo, v0, vg, a, duration_s) - tol <= d <= _distance(hi, v0, vg, a, duration_s) + tol
    )


def _boundary_times(d: float, v0: float, vg: float, a: float, v_max: float) -> list[float]:
    """Candidate times where ``d`` equals the largest or smallest reachable distance."""
    times = [abs(vg - v0) / a]
    for sign in (1.0, -1.0):  # sign=+1: largest distance (peak vc); -1: mirrored, smallest
        ds, s0, sg = sign * d, sign * v0, sign * vg
        # peak unclipped: 2 vc^2 = 2 a ds + s0^2 + sg^2, vc >= max(s0, sg), T = (2 vc - s0 - sg) / a
        rad = (2.0 * a * ds + s0 * s0 + sg * sg) / 2.0
        if rad >= 0.0:
            for vc in (math.sqrt(rad), -math.sqrt(rad)):
                if vc >= max(s0, sg) - _EPS and vc <= v_max + _EPS:
                    times.append((2.0 * vc - s0 - sg) / a)
        # peak clipped at v_max: ds = v_max T - ((v_max - s0)^2 + (v_max - sg)^2) / (2 a)
        times.append((ds + ((v_max - s0) ** 2 + (v_max - sg) ** 2) / (2.0 * a)) / v_max)
    return [t for t in times if t >= 0.0 and math.isfinite(t)]


def _cruise_velocity(d: float, v0: float, vg: float, a: float, v_max: float, duration_s: float) -> float:
    lo, hi = _cruise_bounds(v0, vg, a, v_max, duration_s)
    hi = max(hi, lo)
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if _distance(mid, v0, vg, a, duration_s) < d:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12:
            break
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class JointProfile:
    """One joint's ramp-cruise-ramp profile; phase durations ``t_ramp1_s, t_cruise_s, t_ramp2_s``."""

    q0_rad: float
    v0_radps: float
    vc_radps: float
    vg_radps: float
    a_radps2: float
    t_ramp1_s: float
    t_cruise_s: float
    t_ramp2_s: float

    def sample(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at times ``t_s``; after the end it keeps ``vg``."""
        t = np.asarray(t_s, dtype=float)
        t1, t2 = self.t_ramp1_s, self.t_ramp1_s + self.t_cruise_s
        t3 = t2 + self.t_ramp2_s
        a1 = np.sign(self.vc_radps - self.v0_radps) * self.a_radps2
        a2 = np.sign(self.vg_radps - self.vc_radps) * self.a_radps2
        q1 = self.q0_rad + self.v0_radps * t1 + 0.5 * a1 * t1 * t1
        q2 = q1 + self.vc_radps * self.t_cruise_s
        q3 = q2 + self.vc_radps * self.t_ramp2_s + 0.5 * a2 * self.t_ramp2_s**2
        tau1 = np.clip(t, 0.0, t1)
        tau3 = np.clip(t - t2, 0.0, self.t_ramp2_s)
        q = np.where(
            t < t1,
            self.q0_rad + self.v0_radps * tau1 + 0.5 * a1 * tau1 * tau1,
            np.where(
                t < t2,
                q1 + self.vc_radps * (t - t1),
                np.where(
                    t < t3,
                    q2 + self.vc_radps * tau3 + 0.5 * a2 * tau3 * tau3,
                    q3 + self.vg_radps * (t - t3),
                ),
            ),
        )
        qd = np.where(
            t < t1,
            self.v0_radps + a1 * tau1,
            np.where(t < t2, self.vc_radps, np.where(t < t3, self.vc_radps + a2 * tau3, self.vg_radps)),
        )
        qdd = np.where(t < t1, a1, np.where(t < t2, 0.0, np.where(t < t3, a2, 0.0)))
        return q, qd, qdd

    def extreme_positions(self) -> tuple[float, float]:
        """Smallest and largest position over the profile (turning points and ends)."""
        ts = [0.0, self.t_ramp1_s + self.t_cruise_s + self.t_ramp2_s]
        for v_from, v_to, t_start, a_dur in (
            (self.v0_radps, self.vc_radps, 0.0, self.t_ramp1_s),
            (self.vc_radps, self.vg_radps, self.t_ramp1_s + self.t_cruise_s, self.t_ramp2_s),
        ):
            if v_from * v_to < 0.0:  # velocity crosses zero inside this ramp
                ts.append(t_start + abs(v_from) / self.a_radps2)
        q, _, _ = self.sample(np.array(ts))
        return float(q.min()), float(q.max())


@dataclass(frozen=True)
class JointTrajectory:
    """Synchronised profiles of all joints, all ending at ``duration_s``."""

    profiles: tuple[JointProfile, ...]
    duration_s: float

    def sample(self, t_s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference ``(q, qd, qdd)`` at times ``t_s``, each of shape ``t_s.shape + (n_joints,)``."""
        rows = [p.sample(np.asarray(t_s, dtype=float)) for p in self.profiles]
        return tuple(np.stack([r[k] for r in rows], axis=-1) for k in range(3))  # type: ignore[return-value]


def _as_joint_array(value: np.ndarray | float, n: int) -> np.ndarray:
    return np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()


def min_sync_time_s(
    q0: np.ndarray, v0: np.ndarray, qg: np.ndarray, vg: np.ndarray,
    v_max: np.ndarray | float, a_max: np.ndarray | float,
) -> float:
    """Smallest duration at which every joint can go from (q0, v0) to (qg, vg) within limits.

    Boundary velocities are clipped to ``[-v_max, v_max]``.
    """
    n = len(q0)
    vm, am = _as_joint_array(v_max, n), _as_joint_array(a_max, n)
    v0c, vgc = np.clip(v0, -vm, vm), np.clip(vg, -vm, vm)
    d = np.asarray(qg, dtype=float) - np.asarray(q0, dtype=float)
    joints = list(zip(d.tolist(), v0c.tolist(), vgc.tolist(), am.tolist(), vm.tolist()))  # plain floats: scalar math
    candidates = sorted({t for j in joints for t in _boundary_times(*j)})
    for t in candidates:
        if all(_is_feasible(*j, t) for j in joints):
            return float(t)
    raise RuntimeError("no feasible synchronised duration found")  # unreachable for finite inputs


def plan_synchronised(
    q0: np.ndarray, v0: np.ndarray, qg: np.ndarray, vg: np.ndarray,
    v_max: np.ndarray | float, a_max: np.ndarray | float,
) -> JointTrajectory:
    """Plan all joints from (q0, v0) to (qg, vg), arriving together as early as the limits allow."""
    n = len(q0)
    vm, am = _as_joint_array(v_max, n), _as_joint_array(a_max, n)
    v0c, vgc = np.clip(v0, -vm, vm), np.clip(vg, -vm, vm)
    duration = min_sync_time_s(q0, v0c, qg, vgc, vm, am)
    profiles = []
    d = (np.asarray(qg, dtype=float) - np.asarray(q0, dtype=float)).tolist()
    for q0_i, d_i, v0_i, vg_i, a_i, vm_i in zip(np.asarray(q0, dtype=float).tolist(), d, v0c.tolist(), vgc.tolist(),
                                                 am.tolist(), vm.tolist()):  # plain floats: scalar math
        vc = _cruise_velocity(d_i, v0_i, vg_i, a_i, vm_i, duration)
        t1 = abs(vc - v0_i) / a_i
        t2 = abs(vg_i - vc) / a_i
        profiles.append(
            JointProfile(
                q0_rad=q0_i, v0_radps=v0_i, vc_radps=vc, vg_radps=vg_i, a_radps2=a_i,
                t_ramp1_s=t1, t_cruise_s=max(duration - t1 - t2, 0.0), t_ramp2_s=t2,
            )
        )
    return JointTrajectory(profiles=tuple(profiles), duration_s=duration)
