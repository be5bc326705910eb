"""``dribble_ball``: move the ball held at the bar from (x, y) to (x_g, y_g).

Parameters ``x, y`` and ``x_g, y_g`` are BALL positions (so approach_ball's goal is
dribble_ball's start), ``phi, phi_g`` robot headings, ``v, v_g`` robot speeds. The goto_pose
controller runs on the robot centre behind the ball, with dribbling limits: slower, gentle
acceleration and a cap on |v * omega|, so turning with the ball is slow and costly (which is
what makes the angle of approach matter for the next step). The ball is held by a
point-to-point constraint of small ``max_force_n``; when it drifts more than
``ball_lost_m`` from the bar the constraint is removed and the step fails with ``ball_lost``.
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
)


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
        self.controller = PolarPoseController(
            MotionLimits(v_max_mps, a_max_mps2, omega_max_radps, lateral_accel_max_mps2),
            PolarGains(),
            PoseTolerance(position_tolerance_m, heading_tolerance_rad, speed_tolerance_mps),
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
