"""``goto_pose``: drive the robot centre from (x, y, phi, v) to (x_g, y_g, phi_g, v_g).

Also home of ``run_pose_episode``, the control loop that ``approach_ball`` and
``dribble_ball`` reuse with their own goal transform, limits and failure check. It drives any
``MobileBaseWorld`` (the soccer Pioneer, the kitchen B21); each robot's limits are the
``GotoPose`` constructor's.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping, Protocol, TypeVar

import numpy as np

from hri_pipeline.sim.soccer import RobotState
from hri_pipeline.skills.base import FAILURE_TIMEOUT, Outcome, check_params
from hri_pipeline.skills.pose_control import (
    MotionLimits,
    PolarGains,
    PolarPoseController,
    PoseTolerance,
    State,
)

POSE_PARAMETERS = ("x", "y", "phi", "v", "x_g", "y_g", "phi_g", "v_g")
TRAJECTORY_COLUMNS = ("t", "x", "y", "phi", "v", "ball_x", "ball_y")



class MobileBaseWorld(Protocol):
    """What ``run_pose_episode`` and ``GotoPose`` need of a world with a unicycle base."""

    @property
    def time_s(self) -> float: ...

    @property
    def energy_j(self) -> float: ...

    def reset_energy(self) -> None: ...

    @property
    def dt_control_s(self) -> float: ...

    def reset_episode(self) -> None: ...

    def prepare_goto_pose(self) -> None:
        """Put task objects out of the way for a plain goto_pose episode."""
        ...

    def robot_state(self) -> RobotState: ...

    def set_robot_state(self, x: float, y: float, phi: float, v: float = 0.0) -> None: ...

    def sense_robot(self, rng: np.random.Generator) -> RobotState: ...

    def begin_episode(self, rng: np.random.Generator) -> None: ...

    def drive(
        self, v_mps: float, omega_radps: float, rng: np.random.Generator, watch_ball: bool = False
    ) -> bool:
        """One control period at (v, omega); whether the watched contact happened."""
        ...


W = TypeVar("W", bound=MobileBaseWorld)
FailureCheck = Callable[[W, bool], "str | None"]
"""Called after each control tick with (world, robot touched ball); returns a failure cause."""


def goal_of(params: Mapping[str, float]) -> State:
    return (params["x_g"], params["y_g"], params["phi_g"], params["v_g"])


def run_pose_episode(
    world: W,
    controller: PolarPoseController,
    goal: State,
    rng: np.random.Generator,
    timeout_s: float,
    record_trajectory: bool = False,
    failure_check: FailureCheck[W] | None = None,
    watch_ball: bool = False,
    final_state: Callable[[W], Mapping[str, float]] | None = None,
) -> Outcome:
    """Run ``controller`` on the observed pose until it reports the goal reached, a failure,
    or ``timeout_s`` of simulated time passed."""
    world.begin_episode(rng)
    start_s = world.time_s
    world.reset_energy()
    controller.reset(world.robot_state().v)
    rows: list[tuple[float, ...]] = []
    failure: str | None = None
    dt_s = world.dt_control_s
    while True:
        observed = world.sense_robot(rng)
        obs: State = (observed.x, observed.y, observed.phi, observed.v)
        if record_trajectory:
            rows.append(_row(world, world.time_s - start_s))
        if controller.reached(obs, goal):
            break
        if world.time_s - start_s >= timeout_s - 1e-9:
            failure = FAILURE_TIMEOUT
            break
        v, omega = controller.command(obs, goal, dt_s)
        touched = world.drive(v, omega, rng, watch_ball=watch_ball)
        if failure_check is not None:
            failure = failure_check(world, touched)
            if failure is not None:
                if record_trajectory:
                    rows.append(_row(world, world.time_s - start_s))
                break
    state = final_state(world) if final_state else world.robot_state().as_dict()
    return Outcome(
        duration_s=world.time_s - start_s,
        success=failure is None,
        failure=failure,
        final_state=dict(state),
        trajectory=np.asarray(rows, dtype=float) if record_trajectory else None,
        trajectory_columns=TRAJECTORY_COLUMNS if record_trajectory else (),
        energy_j=world.energy_j,
    )


def _row(world: MobileBaseWorld, t_s: float) -> tuple[float, ...]:
    s: RobotState = world.robot_state()
    ball = getattr(world, "ball_position", None)  # a world without a ball records NaN
    bx, by = ball() if ball is not None else (math.nan, math.nan)
    return (t_s, s.x, s.y, s.phi, s.v, bx, by)


class GotoPose:
    """Hand-coded pose controller with no awareness of the ball."""

    name = "goto_pose"
    parameter_names = POSE_PARAMETERS

    def __init__(
        self,
        v_max_mps: float = 1.0,
        a_max_mps2: float = 1.0,
        omega_max_radps: float = 2.0,
        k_rho: float = 3.0,
        k_alpha: float = 8.0,
        k_beta: float = -2.5,
        beta_range_m: float = 1.5,
        position_tolerance_m: float = 0.10,
        heading_tolerance_rad: float = 0.15,
        speed_tolerance_mps: float = 0.10,
        pre_goal_m: float = 1.2,
        front_pre_goal_m: float = 0.8,
        front_half_angle_rad: float = 1.05,
        timeout_s: float = 30.0,
    ) -> None:
        self.timeout_s = timeout_s
        self.controller = PolarPoseController(
            MotionLimits(v_max_mps, a_max_mps2, omega_max_radps),
            PolarGains(k_rho, k_alpha, k_beta, beta_range_m=beta_range_m),
            PoseTolerance(position_tolerance_m, heading_tolerance_rad, speed_tolerance_mps),
            pre_goal_m=pre_goal_m,
            front_pre_goal_m=front_pre_goal_m,
            front_half_angle_rad=front_half_angle_rad,
        )

    def start_state(self, world: MobileBaseWorld) -> dict[str, float]:
        """The robot-centre state ``x, y, phi, v`` as the world is now."""
        return world.robot_state().as_dict()

    def reset_to(self, world: MobileBaseWorld, params: Mapping[str, float]) -> None:
        check_params(self, params)
        world.reset_episode()
        world.prepare_goto_pose()
        world.set_robot_state(params["x"], params["y"], params["phi"], params["v"])

    def execute(
        self,
        world: MobileBaseWorld,
        params: Mapping[str, float],
        rng: np.random.Generator,
        record_trajectory: bool = False,
    ) -> Outcome:
        check_params(self, params)
        return run_pose_episode(
            world, self.controller, goal_of(params), rng, self.timeout_s, record_trajectory
        )
