"""``dribble_ball``: move the ball held at the bar from (x, y) to (x_g, y_g).

Parameters ``x, y`` and ``x_g, y_g`` are BALL positions (so approach_ball's goal is
dribble_ball's start), ``phi, phi_g`` robot headings, ``v, v_g`` robot speeds. The ball is held
by a point-to-point constraint of small ``max_force_n``; when it drifts more than
``ball_lost_m`` from the bar the constraint is removed and the step fails with ``ball_lost``.

The robot centre behind the ball follows a plan made once at the start, tracked by a
path-following law (noise perturbs the tracking, not the plan). With ``arcs=False`` (the
Pioneer's configuration) the plan is turn-drive-turn: stop, pivot slowly in place to face the
goal (``pivot_omega_radps``: the ball must stay at the bar), drive straight with a speed
profile (``v_max``, gentle acceleration and braking), pivot into the goal heading. Turning with
the ball is therefore slow and costly, which is what makes the angle of approach matter for
the next step, and the duration is a smooth, repeatable function of the task. With
``arcs=True`` the plan may also drive forward-only Dubins paths (turning radius
``turn_radius_m``, arc speed under the lateral-acceleration cap), starting and/or ending with
pivots of ``pivot_candidates`` sizes: faster, but the choice between arcs and pivots makes the
duration harder to learn. If tracking ends off the goal, goto_pose's polar controller finishes.
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from hri_pipeline.sim.soccer import SoccerWorld
from hri_pipeline.skills.approach_ball import robot_goal_behind_ball
from hri_pipeline.skills.base import FAILURE_BALL_LOST, Outcome, check_params
from hri_pipeline.skills.goto_pose import POSE_PARAMETERS, run_pose_episode
from hri_pipeline.skills.pose_control import (
    MotionLimits,
    PolarGains,
    PolarPoseController,
    PoseTolerance,
    State,
    wrap,
)

_TWO_PI = 2.0 * math.pi


def _mod2pi(angle: float) -> float:
    return angle % _TWO_PI


def _dubins_words(alpha: float, beta: float, d: float) -> list[tuple[str, tuple[float, float, float]]]:
    """Normalised segment lengths of the six Dubins words (turn radius 1), where valid."""
    sa, sb, ca, cb = math.sin(alpha), math.sin(beta), math.cos(alpha), math.cos(beta)
    cab = math.cos(alpha - beta)
    words = []
    p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb)
    if p2 >= 0.0:
        tmp = math.atan2(cb - ca, d + sa - sb)
        words.append(("LSL", (_mod2pi(-alpha + tmp), math.sqrt(p2), _mod2pi(beta - tmp))))
    p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa)
    if p2 >= 0.0:
        tmp = math.atan2(ca - cb, d - sa + sb)
        words.append(("RSR", (_mod2pi(alpha - tmp), math.sqrt(p2), _mod2pi(-beta + tmp))))
    p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb)
    if p2 >= 0.0:
        p = math.sqrt(p2)
        tmp = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        words.append(("LSR", (_mod2pi(-alpha + tmp), p, _mod2pi(-_mod2pi(beta) + tmp))))
    p2 = d * d - 2.0 + 2.0 * cab - 2.0 * d * (sa + sb)
    if p2 >= 0.0:
        p = math.sqrt(p2)
        tmp = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        words.append(("RSL", (_mod2pi(alpha - tmp), p, _mod2pi(beta - tmp))))
    tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0
    if abs(tmp) <= 1.0:
        p = _mod2pi(_TWO_PI - math.acos(tmp))
        t = _mod2pi(alpha - math.atan2(ca - cb, d - sa + sb) + 0.5 * p)
        words.append(("RLR", (t, p, _mod2pi(alpha - beta - t + p))))
    tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0
    if abs(tmp) <= 1.0:
        p = _mod2pi(_TWO_PI - math.acos(tmp))
        t = _mod2pi(-alpha - math.atan2(ca - cb, d + sa - sb) + 0.5 * p)
        words.append(("LRL", (t, p, _mod2pi(_mod2pi(beta) - alpha - t + p))))
    return words


def _sample_word(start: State, word: str, lengths: tuple[float, float, float], radius: float, step: float) -> np.ndarray:
    """Points (x, y, heading, curvature) every ~``step`` metres along a Dubins word."""
    x, y, phi = start[0], start[1], start[2]
    rows = [(x, y, phi, 0.0)]
    for kind, length in zip(word, lengths):
        seg = length * radius
        if seg <= 1e-9:
            continue
        n = max(1, int(math.ceil(seg / step)))
        k = 0.0 if kind == "S" else (1.0 if kind == "L" else -1.0) / radius
        x0, y0, phi0 = x, y, phi
        for i in range(1, n + 1):
            s = seg * i / n
            if k == 0.0:
                x, y, phi = x0 + s * math.cos(phi0), y0 + s * math.sin(phi0), phi0
            else:
                phi = phi0 + k * s
                x = x0 + (math.sin(phi) - math.sin(phi0)) / k
                y = y0 - (math.cos(phi) - math.cos(phi0)) / k
            rows.append((x, y, phi, k))
    return np.asarray(rows, dtype=float)


def dubins_path(start: State, goal: State, radius: float, step: float = 0.02) -> np.ndarray:
    """The shortest forward-only path of turning radius ``radius`` from ``start`` to ``goal``
    (poses x, y, heading) as rows (x, y, heading, curvature), about ``step`` m apart."""
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    theta = math.atan2(dy, dx)
    d = math.hypot(dx, dy) / radius
    alpha, beta = _mod2pi(start[2] - theta), _mod2pi(goal[2] - theta)
    best: np.ndarray | None = None
    best_len = math.inf
    for word, lengths in sorted(_dubins_words(alpha, beta, d), key=lambda w: sum(w[1])):
        if sum(lengths) >= best_len:
            break
        pts = _sample_word(start, word, lengths, radius, step)
        end = pts[-1]
        if math.hypot(end[0] - goal[0], end[1] - goal[1]) < 1e-4 and abs(wrap(end[2] - goal[2])) < 1e-4:
            best, best_len = pts, sum(lengths)
    if best is None:  # degenerate: straight line (never expected)
        best = _sample_word(start, "SSS", (d, 0.0, 0.0), radius, step)
    return best


class PathDribbleController:
    """Plans once per episode (turn-drive-turn, or with ``arcs`` also Dubins paths, each with
    a speed profile) and tracks the path; goto_pose's polar controller (same limits) does the
    final alignment if tracking ends off the goal."""

    def __init__(
        self,
        limits: MotionLimits,
        tolerance: PoseTolerance,
        turn_radius_m: float = 0.5,
        brake_decel_mps2: float | None = None,
        k_lateral: float = 4.0,
        k_heading: float = 2.5,
        replan_m: float = 0.4,
        pivot_omega_radps: float = 0.8,
        pivot_alpha_radps2: float = 1.5,
        pivot_candidates: int = 12,
        straight_heading_rad: float = 0.35,
        arcs: bool = True,
    ) -> None:
        self.limits = limits
        self.tolerance = tolerance
        self.turn_radius_m = turn_radius_m
        self.brake_decel_mps2 = brake_decel_mps2 if brake_decel_mps2 is not None else limits.a_max_mps2
        self.k_lateral = k_lateral
        self.k_heading = k_heading
        self.replan_m = replan_m
        self.pivot_omega_radps = pivot_omega_radps
        self.pivot_alpha_radps2 = pivot_alpha_radps2
        self.pivot_candidates = pivot_candidates
        self.straight_heading_rad = straight_heading_rad
        self.arcs = arcs
        self.fallback = PolarPoseController(limits, PolarGains(), tolerance)
        self.reset()

    def reset(self, v_mps: float = 0.0) -> None:
        self._v_cmd = v_mps
        self._path: np.ndarray | None = None
        self._index = 0
        self._finishing = False
        self._pivot_to: float | None = None
        self._chosen = False
        self._end_turn = 0.0
        self._straight = False
        self._end_pivot_done = False
        self._omega_cmd = 0.0
        self.fallback.reset(v_mps)

    def reached(self, state: State, goal: State) -> bool:
        return self.fallback.reached(state, goal)

    # -- planning --------------------------------------------------------------------------
    def _pivot_time(self, angle: float) -> float:
        w, a = self.pivot_omega_radps, self.pivot_alpha_radps2
        angle = abs(angle)
        return angle / w + w / a if angle > w * w / a else 2.0 * math.sqrt(angle / a)

    def choose_start(self, state: State, goal: State) -> float:
        """Decide once how to start and end and return the planned duration: the exact
        turn-drive-turn, or (``arcs``) drive off at once or first stop and pivot in place,
        and/or end with a pivot into the goal heading, whichever combination is planned
        shortest (coarse candidates, so a short goal is not a Dubins loop)."""
        v0 = max(state[3], 0.0)
        a = self.limits.a_max_mps2
        stop = v0 * v0 / (2.0 * a)
        stopped = (state[0] + stop * math.cos(state[2]), state[1] + stop * math.sin(state[2]))
        n = self.pivot_candidates
        turns = [0.0] + [wrap(_TWO_PI * i / n) for i in range(1, n)] if self.arcs else []
        # plus the exact turn-drive-turn: pivot to face the goal, straight, pivot into its
        # heading (always short for a near goal, where a forward-only Dubins path may loop)
        bearing = math.atan2(goal[1] - stopped[1], goal[0] - stopped[0])
        exact_first, exact_last = wrap(bearing - state[2]), wrap(goal[2] - bearing)
        best = (math.inf, 0.0, 0.0)
        for t0 in turns + [exact_first]:
            last = [exact_last] if t0 == exact_first else []
            start = (state[0], state[1], state[2], 0.0) if t0 == 0.0 else (*stopped, state[2] + t0, 0.0)
            lead = 0.0 if t0 == 0.0 else v0 / a + self._pivot_time(t0)
            for t1 in turns + last:
                end = (goal[0], goal[1], goal[2] - t1, goal[3] if t1 == 0.0 else 0.0)
                path = dubins_path(start, end, self.turn_radius_m, step=0.1)
                t = lead + self._profile(path, end, v0 if t0 == 0.0 else 0.0)[1] + self._pivot_time(t1)
                if t < best[0] - 1e-6:
                    best = (t, t0, t1)
        _, t0, t1 = best
        self._pivot_to = None if t0 == 0.0 else state[2] + t0
        self._end_turn = t1
        self._straight = t0 == exact_first and t1 == exact_last
        return best[0]

    def _pivot(self, target: float, state: State, dt_s: float) -> tuple[float, float] | None:
        """Stop, then turn in place to ``target`` with a gentle omega profile; None when done."""
        error = wrap(target - state[2])
        if self._v_cmd > 0.0 or abs(state[3]) > 0.05:
            return self._ramp(0.0, 0.0, dt_s)  # stop first
        if abs(error) <= 0.03 and abs(self._omega_cmd) <= 0.1:
            self._omega_cmd = 0.0
            return None
        w, a = self.pivot_omega_radps, self.pivot_alpha_radps2
        want = math.copysign(min(w, math.sqrt(2.0 * a * abs(error))), error)
        dw = a * dt_s
        self._omega_cmd = max(self._omega_cmd - dw, min(self._omega_cmd + dw, want))
        return self._ramp(0.0, self._omega_cmd, dt_s)

    def _profile(self, path: np.ndarray, goal: State, v0: float) -> tuple[np.ndarray, float]:
        """Speed at each path point and the planned duration."""
        steps = np.hypot(np.diff(path[:, 0]), np.diff(path[:, 1]))
        lim = self.limits
        cap = np.full(len(path), lim.v_max_mps)
        curved = np.abs(path[:, 3]) > 1e-9
        cap[curved] = np.minimum(cap[curved], np.sqrt(lim.lateral_accel_max_mps2 / np.abs(path[curved, 3])))
        cap[curved] = np.minimum(cap[curved], lim.omega_max_radps / np.abs(path[curved, 3]))
        cap[:-1] = np.minimum(cap[:-1], cap[1:])  # an arc's cap holds from its first point
        v = cap.copy()
        v[-1] = min(v[-1], goal[3])
        for i in range(len(v) - 2, -1, -1):  # braking (backward pass)
            v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2.0 * self.brake_decel_mps2 * steps[i]))
        v[0] = min(v[0], v0)
        for i in range(1, len(v)):  # acceleration (forward pass)
            v[i] = min(v[i], math.sqrt(v[i - 1] ** 2 + 2.0 * lim.a_max_mps2 * steps[i - 1]))
        duration = float(np.sum(2.0 * steps / np.maximum(v[:-1] + v[1:], 0.05)))
        return v, duration

    def _path_goal(self, goal: State) -> State:
        if self._end_turn == 0.0:
            return goal
        return (goal[0], goal[1], goal[2] - self._end_turn, 0.0)

    def plan(self, state: State, goal: State, heading: float | None = None) -> None:
        """The path from the current position (after a pivot: with its intended ``heading``;
        the tracking law absorbs the pivot's small error). When an end pivot is planned, the
        straight line to the goal competes with the Dubins path: near the goal a small
        position or heading error turns the Dubins path into a loop."""
        target = self._path_goal(goal)
        start = state if heading is None else (state[0], state[1], heading, state[3])
        v0 = max(self._v_cmd, 0.0)
        options = [] if self._straight else [(dubins_path(start, target, self.turn_radius_m), target)]
        bearing = math.atan2(target[1] - start[1], target[0] - start[0])
        if self._straight or (self._end_turn != 0.0 and abs(wrap(bearing - start[2])) <= self.straight_heading_rad):
            length = math.hypot(target[0] - start[0], target[1] - start[1])
            line = _sample_word((start[0], start[1], bearing, 0.0), "S", (length / self.turn_radius_m,), self.turn_radius_m, 0.02)
            options.append((line, (target[0], target[1], bearing, 0.0)))
        best = math.inf
        for path, end in options:
            v, duration = self._profile(path, end, v0)
            duration += self._pivot_time(wrap(goal[2] - end[2])) if self._end_turn != 0.0 else 0.0
            if duration < best:
                best, self._path, self._speed, self._index = duration, path, v, 0

    # -- tracking --------------------------------------------------------------------------
    def command(self, state: State, goal: State, dt_s: float) -> tuple[float, float]:
        if self._finishing:
            return self._ramp(*self.fallback.command(state, goal, dt_s), dt_s)
        if self._path is None:
            if not self._chosen:
                self._chosen = True
                self.choose_start(state, goal)
            heading = None
            if self._pivot_to is not None:
                out = self._pivot(self._pivot_to, state, dt_s)
                if out is not None:
                    return out
                heading, self._pivot_to = self._pivot_to, None
            self.plan(state, goal, heading)
        path = self._path
        lo, hi = self._index, min(len(path), self._index + 40)
        d2 = (path[lo:hi, 0] - state[0]) ** 2 + (path[lo:hi, 1] - state[1]) ** 2
        i = lo + int(np.argmin(d2))
        self._index = i
        if math.sqrt(float(d2[i - lo])) > self.replan_m:
            self._v_cmd = max(state[3], 0.0)
            self.plan(state, goal)
            return self.command(state, goal, dt_s)
        if i >= len(path) - 1 and self._end_turn != 0.0 and not self._end_pivot_done:
            # the path ends on the planned pivot into the goal heading
            if math.hypot(goal[0] - state[0], goal[1] - state[1]) <= 2.0 * self.tolerance.position_m:
                out = self._pivot(goal[2], state, dt_s)
                if out is not None:
                    return out
                self._end_pivot_done = True
        if i >= len(path) - 1:
            # the path is done but the goal tolerance is not met: polar controller finishes
            self._finishing = True
            self.fallback.reset(self._v_cmd)
            return self.command(state, goal, dt_s)
        px, py, ph, k = path[i]
        c, s = math.cos(ph), math.sin(ph)
        lateral = -(state[0] - px) * s + (state[1] - py) * c
        heading_error = wrap(state[2] - ph)
        # the speed a little ahead (covers the control latency), at least enough to creep on
        j = min(len(path) - 1, i + 2)
        v = max(float(self._speed[j]), 0.05 if goal[3] < 0.05 else float(self._speed[j]))
        omega = v * k - self.k_lateral * max(v, 0.1) * lateral - self.k_heading * heading_error
        return self._ramp(v, omega, dt_s)

    def _ramp(self, v: float, omega: float, dt_s: float) -> tuple[float, float]:
        lim = self.limits
        omega = max(-lim.omega_max_radps, min(lim.omega_max_radps, omega))
        dv = lim.a_max_mps2 * dt_s
        v = max(0.0, min(lim.v_max_mps, v, self._v_cmd + dv), self._v_cmd - dv)
        self._v_cmd = v
        return v, omega


class DribbleBall:
    """Pose control with the ball at the bar."""

    name = "dribble_ball"
    parameter_names = POSE_PARAMETERS

    def __init__(
        self,
        v_max_mps: float = 0.8,
        a_max_mps2: float = 0.5,
        omega_max_radps: float = 0.8,
        lateral_accel_max_mps2: float = 0.25,
        turn_radius_m: float = 0.5,
        pivot_omega_radps: float = 0.8,
        pivot_alpha_radps2: float = 1.5,
        pivot_candidates: int = 12,
        arcs: bool = True,
        max_force_n: float = 1.0,
        ball_lost_m: float = 0.05,
        capture_m: float = 0.15,
        position_tolerance_m: float = 0.10,
        heading_tolerance_rad: float = 0.15,
        speed_tolerance_mps: float = 0.10,
        timeout_s: float = 60.0,
    ) -> None:
        self.max_force_n = max_force_n
        self.ball_lost_m = ball_lost_m
        self.capture_m = capture_m
        self.timeout_s = timeout_s
        self.controller = PathDribbleController(
            MotionLimits(v_max_mps, a_max_mps2, omega_max_radps, lateral_accel_max_mps2),
            PoseTolerance(position_tolerance_m, heading_tolerance_rad, speed_tolerance_mps),
            turn_radius_m=turn_radius_m,
            pivot_omega_radps=pivot_omega_radps,
            pivot_alpha_radps2=pivot_alpha_radps2,
            pivot_candidates=pivot_candidates,
            arcs=arcs,
        )

    def start_state(self, world: SoccerWorld) -> dict[str, float]:
        """Ball position, robot heading and speed as the world is now."""
        return _ball_state(world)

    def reset_to(self, world: SoccerWorld, params: Mapping[str, float]) -> None:
        """Robot heading ``phi`` at speed ``v`` with the ball at (x, y) in the bar."""
        check_params(self, params)
        world.reset_episode()
        phi, v, d = params["phi"], params["v"], world.hold_distance_m
        world.set_robot_state(params["x"] - d * math.cos(phi), params["y"] - d * math.sin(phi), phi, v)
        world.set_ball(params["x"], params["y"], v * math.cos(phi), v * math.sin(phi))
        world.attach_ball(self.max_force_n)

    def execute(
        self,
        world: SoccerWorld,
        params: Mapping[str, float],
        rng: np.random.Generator,
        record_trajectory: bool = False,
    ) -> Outcome:
        check_params(self, params)
        # a ball just short of the bar (the end of approach_ball) is captured: the hold pulls
        # it in, and the loss threshold tightens to ball_lost_m once it has settled
        limit_m = [self.ball_lost_m]
        if not world.ball_attached:
            drift_m = world.ball_drift_m()
            if drift_m > self.capture_m:
                return Outcome(0.0, False, FAILURE_BALL_LOST, _ball_state(world))
            world.attach_ball(self.max_force_n)
            limit_m[0] = max(self.ball_lost_m, drift_m + 0.02)

        def check_ball(world_: SoccerWorld, _touched: bool) -> str | None:
            drift_m = world_.ball_drift_m()
            if drift_m <= self.ball_lost_m:
                limit_m[0] = self.ball_lost_m
            if drift_m > limit_m[0]:
                world_.detach_ball()
                return FAILURE_BALL_LOST
            return None

        goal = robot_goal_behind_ball(
            params["x_g"], params["y_g"], params["phi_g"], params["v_g"], world.hold_distance_m
        )
        return run_pose_episode(
            world, self.controller, goal, rng, self.timeout_s, record_trajectory,
            failure_check=check_ball, final_state=_ball_state,
        )


def _ball_state(world: SoccerWorld) -> dict[str, float]:
    """End state in dribble coordinates: ball position, robot heading and speed."""
    s = world.robot_state()
    bx, by = world.ball_position()
    return {"x": bx, "y": by, "phi": s.phi, "v": s.v}
