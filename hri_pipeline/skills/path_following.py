"""Path following for a unicycle base: pure pursuit along a polyline, docked by goto_pose.

Pure math, no simulator (like ``pose_control``): ``command(state, goal, dt_s)`` maps the
observed pose to (v, omega). Along the path the base pursues the point ``lookahead_m`` ahead
of its own projection onto the path:

    omega = k_heading * alpha,   v = v_allowed * max(0, cos alpha)

(alpha = bearing of that point seen from the heading). The base first turns in place until it
faces the path within ``resume_rad`` (it may stand at a table: driving off at an angle would
sweep its arm column towards it), and again wherever the path turns away by more than
``turn_in_place_rad`` (a sharp corner). ``v_allowed`` brakes for the end of the path and for
every corner ahead: a corner turning by theta is taken at most at the speed whose arc, at the
base's turn rate limit, cuts the corner by ``corner_cut_m`` (radius cut / (1 / cos(theta / 2) - 1)),
so the path's clearance from furniture minus that cut is what the base keeps. The end of the path
is whichever is nearer, the path's remaining length or the goal itself: a base that cuts the
corner onto a short final approach has less way left than its projection onto the path says, and
braking for the longer of the two let it reach the goal at 0.3-0.4 m/s and coast up to 0.16 m
past it, into a table standing just beyond.

goto_pose's controller (``docking``, with its tolerances) ends the drive as a goto_pose to the
goal ends: over the last ``handover_m`` once the base runs lined up along the path's last
segment (its final approach along the goal heading), else once the base has reached the goal
position, where it only turns in place into the goal heading. (Its other modes swing the base
round on an arc, which close to a table's corner may touch it.) Until then the base creeps at
``creep_mps`` at least, so it always reaches the goal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hri_pipeline.skills.pose_control import PolarPoseController, State, wrap


@dataclass(frozen=True)
class PursuitSettings:
    """How the base follows a path (see the module docstring)."""

    lookahead_m: float = 0.5
    k_heading: float = 3.0
    turn_in_place_rad: float = 0.8
    resume_rad: float = 0.5
    corner_cut_m: float = 0.15
    handover_m: float = 0.45
    creep_mps: float = 0.1

    def __post_init__(self) -> None:
        if not 0.0 < self.resume_rad < self.turn_in_place_rad:
            raise ValueError(f"need 0 < resume_rad < turn_in_place_rad, got {self.resume_rad}, {self.turn_in_place_rad}")
        if min(self.lookahead_m, self.k_heading, self.corner_cut_m, self.handover_m, self.creep_mps) <= 0:
            raise ValueError("lookahead_m, k_heading, corner_cut_m, handover_m and creep_mps must be positive")


class PathFollower:
    """Follows the path given to ``follow`` to its last vertex, then docks into the goal pose."""

    def __init__(self, docking: PolarPoseController, settings: PursuitSettings = PursuitSettings()) -> None:
        self.docking = docking
        self.limits = docking.limits
        self.settings = settings
        self.follow(np.zeros((2, 2)))

    def follow(self, vertices: np.ndarray) -> None:
        """The polyline (``(m, 2)``, m >= 2, start first) the next episode follows."""
        points = np.asarray(vertices, dtype=float).reshape(-1, 2)
        keep = np.concatenate(([True], np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-9))
        points = points[keep]
        if len(points) == 1:
            points = np.vstack((points, points))
        self._points = points
        self._lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
        self._cumulative = np.concatenate(([0.0], np.cumsum(self._lengths)))
        turns = np.abs(wrap(np.diff(np.arctan2(*np.diff(points, axis=0).T[::-1]))))
        self._corner_s = self._cumulative[1:-1]
        self._corner_v = np.array([self.corner_speed(t) for t in turns])
        self.reset()

    def corner_speed(self, turn_rad: float) -> float:
        """Fastest speed (m/s) at which a corner turning by ``turn_rad`` is cut by at most
        ``corner_cut_m`` when rounded at the turn rate limit."""
        excess = 1.0 / max(math.cos(0.5 * min(abs(turn_rad), math.pi)), 1e-9) - 1.0
        radius = self.settings.corner_cut_m / excess if excess > 1e-9 else math.inf
        return min(self.limits.v_max_mps, self.limits.omega_max_radps * radius)

    def reset(self, v_mps: float = 0.0) -> None:
        self._v_cmd = float(v_mps)
        self._segment = 0
        self._turning = True  # a drive starts facing its path (within resume_rad)
        self._docking = False

    def reached(self, state: State, goal: State) -> bool:
        return self.docking.reached(state, goal)

    def command(self, state: State, goal: State, dt_s: float) -> tuple[float, float]:
        """(v, omega) for the next control tick."""
        s = self._progress(state)
        remaining = self._cumulative[-1] - s
        settings = self.settings
        if self._docking or self._dockable(state, goal, remaining):
            if not self._docking:
                self.docking.reset(self._v_cmd)
                self._docking = True
            return self.docking.command(state, goal, dt_s)
        carrot = self._point_at(s + settings.lookahead_m)
        alpha = wrap(math.atan2(carrot[1] - state[1], carrot[0] - state[0]) - state[2])
        if self._turning or abs(alpha) > settings.turn_in_place_rad:
            self._turning = abs(alpha) > settings.resume_rad
        v = 0.0
        if not self._turning:  # braking for the nearer of the path's end and the goal
            to_goal = math.hypot(goal[0] - state[0], goal[1] - state[1])
            v = max(self._allowed_speed(s, min(remaining, to_goal)), settings.creep_mps) * max(0.0, math.cos(alpha))
        return self._ramp(v, settings.k_heading * alpha, dt_s)

    # -- parts -----------------------------------------------------------------------------
    def _dockable(self, state: State, goal: State, remaining: float) -> bool:
        """At the goal position, or lined up on the last segment within ``handover_m`` of its end."""
        tolerance = self.docking.tolerance
        if math.hypot(goal[0] - state[0], goal[1] - state[1]) <= tolerance.position_m:
            return True
        if self._segment < len(self._lengths) - 1 or remaining > self.settings.handover_m:
            return False
        a, b = self._points[-2], self._points[-1]
        heading = math.atan2(b[1] - a[1], b[0] - a[0])
        lateral = -(state[0] - b[0]) * math.sin(heading) + (state[1] - b[1]) * math.cos(heading)
        return abs(lateral) <= tolerance.position_m and abs(wrap(state[2] - heading)) <= self.settings.resume_rad

    def _progress(self, state: State) -> float:
        """Arc length of the base's projection onto the path; it only moves forward, to the
        nearest of the current and the next two segments."""
        best, best_d = self._cumulative[self._segment], math.inf
        for k in range(self._segment, min(self._segment + 3, len(self._lengths))):
            a, length = self._points[k], self._lengths[k]
            d = self._points[k + 1] - a
            t = min(1.0, max(0.0, ((state[0] - a[0]) * d[0] + (state[1] - a[1]) * d[1]) / (length * length)))
            dist = math.hypot(a[0] + t * d[0] - state[0], a[1] + t * d[1] - state[1])
            if dist < best_d - 1e-9:
                best, best_d, segment = self._cumulative[k] + t * length, dist, k
        self._segment = max(self._segment, segment)
        return best

    def _point_at(self, s: float) -> np.ndarray:
        s = min(max(s, 0.0), self._cumulative[-1])
        k = min(int(np.searchsorted(self._cumulative, s, side="right")) - 1, len(self._lengths) - 1)
        t = (s - self._cumulative[k]) / self._lengths[k]
        return self._points[k] + t * (self._points[k + 1] - self._points[k])

    def _allowed_speed(self, s: float, remaining: float) -> float:
        """Braking for the end ``remaining`` metres ahead (as goto_pose brakes for its goal) and
        for each corner ahead."""
        lim = self.limits
        a_brake = self.docking.brake_decel_fraction * lim.a_max_mps2
        v = min(lim.v_max_mps, math.sqrt(2.0 * a_brake * remaining))
        ahead = self._corner_s > s
        if np.any(ahead):
            v = min(v, float(np.min(np.sqrt(self._corner_v[ahead] ** 2 + 2.0 * a_brake * (self._corner_s[ahead] - s)))))
        return v

    def _ramp(self, v: float, omega: float, dt_s: float) -> tuple[float, float]:
        lim = self.limits
        dv = lim.a_max_mps2 * dt_s
        v = max(0.0, min(lim.v_max_mps, v, self._v_cmd + dv), self._v_cmd - dv)
        self._v_cmd = v
        return v, max(-lim.omega_max_radps, min(lim.omega_max_radps, omega))
