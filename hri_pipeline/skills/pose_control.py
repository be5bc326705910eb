"""Forward-only polar pose controller (Siegwart/Astolfi) with a goal speed and braking.

Pure math, no simulator: ``command(state, goal, dt_s)`` maps the observed pose to (v, omega).
States and goals are ``(x, y, phi, v)`` tuples of the robot centre.

The law (goal frame, rho = distance, alpha = bearing of the goal seen from the robot heading,
beta = goal heading seen from the line to the goal):

    v     = min(v_max, k_rho * rho + v_g, sqrt(v_g^2 + 2 a_brake (rho - r_stop)^+)) * max(0, cos alpha)
    omega = k_alpha * alpha + k_beta * min(1, beta_range / rho) * beta

(the beta term fades far from the goal so the robot heads for the goal first and swings into
the goal heading on the last metres, instead of spiralling in at reduced speed), with ramps at ``a_max``/``omega_max`` and an optional lateral-acceleration cap |v omega| for
dribbling. Mode switches handle rho -> 0, where alpha is undefined and the saturated law
would spin: inside the position tolerance a goal we may stop at (v_g small) is finished by
turning in place; close to a stoppable goal (v_g small) but not lined up, the robot pursues
the goal position and then turns in place; close to a moving goal with a heading error over 90
degrees, it backs off to a via point ``retreat_m`` behind the goal and retries. Far from the goal and outside its approach cone
the law steers for a pre-goal ``pre_goal_m`` behind the goal (same law, goal heading, passing
speed); inside the cone a line-following law brings the robot in along the goal heading.

How far behind the goal the pre-goal lies is decided once per episode, on the first command,
from where the robot starts. From behind or beside the goal (its bearing seen from the goal
more than ``front_half_angle_rad`` off the goal heading) it is ``pre_goal_m``: room to turn
onto the approach line at speed and arrive lined up. From in front of the goal (within that
cone) the robot must pass the goal and U-turn; ``front_pre_goal_m`` (a shorter detour) puts the
U-turn close behind the goal, and the line-following law corrects its landing only in the last
half metre. One decision from the start pose, rather than a switch on the noisy current state,
keeps the kind of approach a function of the start pose in the goal frame (so are durations
and, approaching a ball at the goal, whether the late correction swings the bar into the ball:
``approach_ball`` fails from in front and succeeds from behind and beside, predictably).
The defaults (``front_half_angle_rad = 0``) keep one pre-goal distance for every start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

State = tuple[float, float, float, float]


def wrap(angle_rad: float) -> float:
    """Wrap to [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class PoseTolerance:
    position_m: float = 0.10
    heading_rad: float = 0.15
    speed_mps: float = 0.10


@dataclass(frozen=True)
class MotionLimits:
    """Controller limits (at most the robot's physical ones)."""

    v_max_mps: float = 1.0
    a_max_mps2: float = 1.0
    omega_max_radps: float = 2.0
    lateral_accel_max_mps2: float = math.inf


@dataclass(frozen=True)
class PolarGains:
    k_rho: float = 3.0
    k_alpha: float = 8.0
    k_beta: float = -2.5
    k_turn: float = 3.0  # in-place final alignment
    beta_range_m: float = 1.5  # beyond this distance the beta term fades as beta_range_m / rho


class PolarPoseController:
    """Stateful (ramps and mode) pose controller; call ``reset`` before each episode."""

    def __init__(
        self,
        limits: MotionLimits = MotionLimits(),
        gains: PolarGains = PolarGains(),
        tolerance: PoseTolerance = PoseTolerance(),
        brake_decel_fraction: float = 0.8,
        stop_margin_m: float = 0.10,
        retreat_m: float = 1.0,
        lead_m: float = 0.3,
        close_m: float = 0.5,
        close_heading_rad: float = math.pi / 2,
        pre_goal_m: float = 0.8,
        front_pre_goal_m: float = 0.8,
        front_half_angle_rad: float = 0.0,
        cone_slope: float = 0.6,
        cone_heading_rad: float = 0.8,
        k_lateral: float = 3.0,
        k_heading: float = 4.0,
        fade_m: float = 0.25,
    ) -> None:
        self.limits = limits
        self.gains = gains
        self.tolerance = tolerance
        self.brake_decel_fraction = brake_decel_fraction
        self.stop_margin_m = stop_margin_m
        self.retreat_m = retreat_m
        self.lead_m = lead_m
        self.close_m = close_m
        self.close_heading_rad = close_heading_rad
        self.pre_goal_m = pre_goal_m
        self.front_pre_goal_m = front_pre_goal_m
        self.front_half_angle_rad = front_half_angle_rad
        self.cone_slope = cone_slope
        self.cone_heading_rad = cone_heading_rad
        self.k_lateral = k_lateral
        self.k_heading = k_heading
        self.fade_m = fade_m
        self.reset()

    def reset(self, v_mps: float = 0.0) -> None:
        self._v_cmd = v_mps
        self._omega_cmd = 0.0
        self._via: State | None = None
        self._pursuit = False
        self._aligning = False
        self._pre_goal_d: float | None = None  # decided on the episode's first command

    # -- predicates ------------------------------------------------------------------------
    def reached(self, state: State, goal: State) -> bool:
        tol = self.tolerance
        return (
            math.hypot(goal[0] - state[0], goal[1] - state[1]) <= tol.position_m
            and abs(wrap(state[2] - goal[2])) <= tol.heading_rad
            and abs(state[3] - goal[3]) <= tol.speed_mps
        )

    def _can_stop_at(self, goal: State) -> bool:
        return goal[3] <= self.tolerance.speed_mps

    # -- law -------------------------------------------------------------------------------
    def command(self, state: State, goal: State, dt_s: float) -> tuple[float, float]:
        """(v, omega) for the next control tick."""
        x, y, phi, _ = state
        rho = math.hypot(goal[0] - x, goal[1] - y)
        heading_error = wrap(goal[2] - phi)
        if self._pre_goal_d is None:
            self._pre_goal_d = self.front_pre_goal_m if self._starts_in_front(state, goal) else self.pre_goal_m
        can_stop = self._can_stop_at(goal)
        tol = self.tolerance.position_m
        if can_stop and (rho <= tol or (self._aligning and rho <= 2.0 * tol)):
            # final alignment: turn in place; sticky (with hysteresis on the position) so that
            # sensing noise at the tolerance circle cannot make it chatter with the pursuit
            self._via = None
            self._aligning = True
            if abs(heading_error) <= 0.5 * self.tolerance.heading_rad and rho > tol:
                # aligned but just outside the circle: creep onto the goal
                return self._ramp(0.1, self.gains.k_turn * heading_error, dt_s)
            return self._ramp(0.0, self.gains.k_turn * heading_error, dt_s)
        self._aligning = False
        badly_placed = rho < self.close_m and abs(heading_error) > self.close_heading_rad
        in_cone = self._in_approach_cone(state, goal)
        if can_stop and (self._pursuit or (rho < self.close_m and not in_cone)):
            # close to a goal we may stop at but not lined up: drive onto it, then turn in
            # place (sticky until the goal is reached, so the modes cannot chatter)
            self._pursuit = True
            return self._polar(state, goal, dt_s, use_beta=False)
        if badly_placed and self._via is None:
            # cannot stop there and cannot swing into the goal heading: back off and retry
            back = self.retreat_m
            self._via = (goal[0] - back * math.cos(goal[2]), goal[1] - back * math.sin(goal[2]), goal[2], 0.0)
        if self._via is not None:
            if math.hypot(self._via[0] - x, self._via[1] - y) > self.close_m:
                return self._polar(state, self._via, dt_s, use_beta=False)
            self._via = None
        if in_cone:
            return self._final_approach(state, goal, dt_s)
        if rho > self.close_m:
            return self._polar(state, self._pre_goal(goal), dt_s, use_beta=True)
        return self._polar(state, goal, dt_s, use_beta=True)

    def _final_approach(self, state: State, goal: State, dt_s: float) -> tuple[float, float]:
        """Inside the approach cone: follow the goal's approach line, braking to v_g. The
        lateral correction fades over the last ``fade_m`` so the heading, not the lateral
        offset, is what has converged on arrival."""
        c, s = math.cos(goal[2]), math.sin(goal[2])
        dx, dy = state[0] - goal[0], state[1] - goal[1]
        along, lateral = dx * c + dy * s, -dx * s + dy * c
        # a goal we may stop at gets the lateral correction to the end (the in-place turn fixes
        # the heading); a moving goal lets it fade so the heading has converged on arrival
        fade = 1.0 if self._can_stop_at(goal) else min(1.0, max(0.0, -along) / self.fade_m)
        heading_ref = goal[2] - math.atan(self.k_lateral * lateral) * fade
        heading_error = wrap(heading_ref - state[2])
        v = self._speed_profile(math.hypot(dx, dy), goal[3]) * max(0.0, math.cos(heading_error))
        return self._ramp(v, self.k_heading * heading_error, dt_s)

    def _speed_profile(self, rho: float, v_g: float) -> float:
        lim, g = self.limits, self.gains
        a_brake = self.brake_decel_fraction * lim.a_max_mps2
        return min(
            lim.v_max_mps,
            g.k_rho * rho + v_g,
            math.sqrt(v_g * v_g + 2.0 * a_brake * max(0.0, rho - self.stop_margin_m)),
        )

    def _in_approach_cone(self, state: State, goal: State) -> bool:
        """Behind the goal, near its approach line and roughly facing along it."""
        c, s = math.cos(goal[2]), math.sin(goal[2])
        dx, dy = state[0] - goal[0], state[1] - goal[1]
        along, lateral = dx * c + dy * s, -dx * s + dy * c
        return (
            along <= self.tolerance.position_m
            and abs(lateral) <= self.tolerance.position_m + self.cone_slope * max(0.0, -along)
            and abs(wrap(goal[2] - state[2])) <= self.cone_heading_rad
        )

    def _starts_in_front(self, state: State, goal: State) -> bool:
        """Whether the start's bearing seen from the goal is within ``front_half_angle_rad`` of
        the goal heading (the robot must pass the goal and turn around)."""
        c, s = math.cos(goal[2]), math.sin(goal[2])
        dx, dy = state[0] - goal[0], state[1] - goal[1]
        along, lateral = dx * c + dy * s, -dx * s + dy * c
        return along > 0.0 and abs(math.atan2(lateral, along)) < self.front_half_angle_rad

    def _pre_goal(self, goal: State) -> State:
        """The point ``pre_goal_m`` (or ``front_pre_goal_m``, see the module docstring) behind
        the goal, passed at the speed that still brakes to v_g."""
        d = self._pre_goal_d if self._pre_goal_d is not None else self.pre_goal_m
        a_brake = self.brake_decel_fraction * self.limits.a_max_mps2
        v_pass = min(self.limits.v_max_mps, math.sqrt(goal[3] ** 2 + 2.0 * a_brake * d))
        return (goal[0] - d * math.cos(goal[2]), goal[1] - d * math.sin(goal[2]), goal[2], v_pass)

    def _polar(self, state: State, goal: State, dt_s: float, use_beta: bool) -> tuple[float, float]:
        """The polar law towards ``goal``; without beta it is pure position pursuit."""
        x, y, phi, _ = state
        g = self.gains
        rho = math.hypot(goal[0] - x, goal[1] - y)
        lead = self.lead_m if use_beta else 0.0
        # steer at a point a little beyond the goal, so the heading has converged when the
        # robot enters the tolerance circle (the polar law only converges as rho -> 0)
        bearing = math.atan2(
            goal[1] + lead * math.sin(goal[2]) - y, goal[0] + lead * math.cos(goal[2]) - x
        )
        alpha = wrap(bearing - phi)
        v_g = goal[3]
        v = self._speed_profile(rho, v_g) * max(0.0, math.cos(alpha))
        omega = g.k_alpha * alpha
        if use_beta:
            beta = wrap(goal[2] - bearing)
            omega += g.k_beta * min(1.0, g.beta_range_m / max(rho, 1e-9)) * beta
        return self._ramp(v, omega, dt_s)

    def _ramp(self, v: float, omega: float, dt_s: float) -> tuple[float, float]:
        lim = self.limits
        omega = max(-lim.omega_max_radps, min(lim.omega_max_radps, omega))
        if abs(omega) > 1e-9:
            v = min(v, lim.lateral_accel_max_mps2 / abs(omega))
        dv = lim.a_max_mps2 * dt_s
        v = max(0.0, min(lim.v_max_mps, v, self._v_cmd + dv), self._v_cmd - dv)
        self._v_cmd, self._omega_cmd = v, omega
        return v, omega
