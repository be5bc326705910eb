"""``approach_ball``: goto_pose to the pose behind the ball, failing on touching the ball.

Parameters ``x, y, phi, v`` are the robot-centre start; ``x_g, y_g`` is the BALL position,
``phi_g, v_g`` the heading and speed of arrival. The robot goal is the point behind the ball
along ``phi_g`` at which the ball sits in the bar pocket with a gap of ``ball_gap_m``. The
controller is goto_pose's, unaware of the ball: any robot-ball contact before the goal is
reached fails the episode with cause ``collision``. On arrival the ball must lie in the bar's
pocket, within ``capture_m`` of the dribbling hold point (what dribble_ball can capture); a
ball that is not there (pushed away earlier, e.g. by a preceding goto_pose, or never where the
parameters said) fails the episode with cause ``ball_missed``.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Mapping

import numpy as np

from hri_pipeline.sim.soccer import SoccerWorld
from hri_pipeline.skills.base import FAILURE_COLLISION, Outcome, check_params
from hri_pipeline.skills.goto_pose import POSE_PARAMETERS, GotoPose, goal_of, run_pose_episode
from hri_pipeline.skills.pose_control import State

FAILURE_BALL_MISSED = "ball_missed"


def robot_goal_behind_ball(
    ball_x: float, ball_y: float, phi_g: float, v_g: float, centre_to_ball_m: float
) -> State:
    """Robot-centre pose with the ball ``centre_to_ball_m`` ahead along ``phi_g``."""
    return (
        ball_x - centre_to_ball_m * math.cos(phi_g),
        ball_y - centre_to_ball_m * math.sin(phi_g),
        phi_g,
        v_g,
    )


class ApproachBall:
    """goto_pose towards the ball, with collision detection."""

    name = "approach_ball"
    parameter_names = POSE_PARAMETERS

    def __init__(
        self, ball_gap_m: float = 0.01, goto_pose: GotoPose | None = None, capture_m: float = 0.15
    ) -> None:
        self.ball_gap_m = ball_gap_m
        self.capture_m = capture_m
        self.goto_pose = goto_pose if goto_pose is not None else GotoPose()

    def start_state(self, world: SoccerWorld) -> dict[str, float]:
        """The robot-centre state ``x, y, phi, v`` as the world is now."""
        return world.robot_state().as_dict()

    def ball(self, params: Mapping[str, float]) -> tuple[float, float]:
        """Where the parameters say the ball lies."""
        return params["x_g"], params["y_g"]

    def robot_goal(self, world: SoccerWorld, params: Mapping[str, float]) -> State:
        return robot_goal_behind_ball(
            params["x_g"], params["y_g"], params["phi_g"], params["v_g"],
            world.pocket_distance_m + self.ball_gap_m,
        )

    def reset_to(self, world: SoccerWorld, params: Mapping[str, float]) -> None:
        check_params(self, params)
        world.reset_episode()
        world.set_ball(*self.ball(params))
        world.set_robot_state(params["x"], params["y"], params["phi"], params["v"])

    def start_is_valid(self, world: SoccerWorld) -> bool:
        """After ``reset_to``: a start with the ball inside the robot is no state to start from
        (random starts redraw it, see ``collection.draw_episode``)."""
        return not world.ball_inside_robot()

    def execute(
        self,
        world: SoccerWorld,
        params: Mapping[str, float],
        rng: np.random.Generator,
        record_trajectory: bool = False,
    ) -> Outcome:
        check_params(self, params)
        outcome = run_pose_episode(
            world,
            self.goto_pose.controller,
            self.robot_goal(world, params),
            rng,
            self.goto_pose.timeout_s,
            record_trajectory,
            failure_check=lambda _world, touched: FAILURE_COLLISION if touched else None,
            watch_ball=True,
        )
        return self.checked_arrival(world, outcome)

    def checked_arrival(self, world: SoccerWorld, outcome: Outcome) -> Outcome:
        """On arrival the ball must lie in the bar's pocket (else ``ball_missed``)."""
        if outcome.success and world.ball_drift_m() > self.capture_m:
            return replace(outcome, success=False, failure=FAILURE_BALL_MISSED)
        return outcome


class GotoPoseNearBall(ApproachBall):
    """goto_pose with a ball lying at (``ball_x``, ``ball_y``) on the field: the same
    ball-unaware controller towards the pose goal, and touching the ball is a ``collision``
    failure. Its failure model predicts which drives pass the ball cleanly (the leg to an
    asserted subgoal near the ball); the ball parameters only lay out the world in
    ``reset_to``."""

    name = "goto_pose_near_ball"
    parameter_names = POSE_PARAMETERS + ("ball_x", "ball_y")

    def __init__(self, goto_pose: GotoPose | None = None) -> None:
        super().__init__(goto_pose=goto_pose)

    def ball(self, params: Mapping[str, float]) -> tuple[float, float]:
        return params["ball_x"], params["ball_y"]

    def robot_goal(self, world: SoccerWorld, params: Mapping[str, float]) -> State:
        return goal_of(params)

    def checked_arrival(self, world: SoccerWorld, outcome: Outcome) -> Outcome:
        return outcome  # a pose goal: the ball is only something not to touch
