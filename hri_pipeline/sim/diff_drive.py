"""Actuator model of a differential-drive base: latency, acceleration limits, noise and slip.

``DiffDriveActuator`` is pure numpy: it turns commanded (v, omega) at the control rate into
the body velocity to apply at every physics substep. ``drive_base`` is the one per-substep
loop that applies it to a pybullet body (shared by the soccer Pioneer and the kitchen B21); it
only calls methods of the world's client, so this module still does not import pybullet.
"""

from __future__ import annotations

from collections import deque
import math
from dataclasses import dataclass
from typing import Callable, Protocol, Sequence

import numpy as np

from hri_pipeline.sim.energy import WheelDrive
from hri_pipeline.sim.noise import BaseNoise, PoseSensor


@dataclass(frozen=True)
class DriveLimits:
    """Physical limits of the base."""

    v_max_mps: float = 1.0
    a_max_mps2: float = 1.0
    omega_max_radps: float = 2.0
    alpha_max_radps2: float = 6.0

    def __post_init__(self) -> None:
        if min(self.v_max_mps, self.a_max_mps2, self.omega_max_radps, self.alpha_max_radps2) <= 0:
            raise ValueError("drive limits must be positive")


class DiffDriveActuator:
    """Wheel-speed state of the base; ``ramp`` ramps it towards the (delayed) command."""

    def __init__(self, limits: DriveLimits, noise: BaseNoise, drive: WheelDrive | None = None) -> None:
        self.limits = limits
        self.noise = noise
        self.drive = drive
        self.reset(0.0, 0.0)

    def reset(self, v_mps: float, omega_radps: float = 0.0) -> None:
        """Set the wheel speeds; the latency queue holds the current speed as command."""
        self.v_mps = float(v_mps)
        self.omega_radps = float(omega_radps)
        self._target = (self.v_mps, self.omega_radps)
        self._queue: deque[tuple[float, float]] = deque(
            [self._target] * self.noise.effective_latency_ticks
        )
        self.slip = 0.0

    def begin_episode(self, rng: np.random.Generator) -> None:
        """Draw the per-episode noise state (the slip level)."""
        self.slip = self.noise.initial_slip(rng)

    def command(self, v_mps: float, omega_radps: float, rng: np.random.Generator) -> None:
        """Accept a control-tick command; it takes effect after the latency."""
        lim = self.limits
        v = min(max(float(v_mps), 0.0), lim.v_max_mps)
        omega = _clamp(float(omega_radps), lim.omega_max_radps)
        v, omega = self.noise.perturb_command(v, omega, rng)
        self.slip = self.noise.next_slip(self.slip, rng)
        self._queue.append((max(v, 0.0), omega))
        self._target = self._queue.popleft()

    def ramp(self, substeps: int, dt_s: float) -> list[tuple[float, float, float]]:
        """Ramp the wheel speeds through ``substeps`` physics substeps towards the (delayed)
        command: per substep the body (v, omega) after slip and the wheel drives' work (J; 0
        without a ``drive``). The command and slip are fixed within a control period, so the
        whole period is computed at once, outside the physics loop."""
        lim = self.limits
        v_t, w_t = self._target
        dv_max, dw_max = lim.a_max_mps2 * dt_s, lim.alpha_max_radps2 * dt_s
        grip = 1.0 - min(max(self.slip, 0.0), 0.5)
        power_w = self.drive.power_w if self.drive is not None else None
        v, w = self.v_mps, self.omega_radps
        out = []
        for _ in range(substeps):
            dv = _clamp(v_t - v, dv_max)
            dw = _clamp(w_t - w, dw_max)
            v += dv
            w += dw
            work_j = power_w(v, w, dv / dt_s, dw / dt_s) * dt_s if power_w is not None else 0.0
            out.append((v * grip, w * grip, work_j))
        self.v_mps, self.omega_radps = v, w
        return out


def _clamp(value: float, bound: float) -> float:
    """Clamp to [-bound, bound] (plain floats: this runs every physics substep)."""
    return bound if value > bound else (-bound if value < -bound else value)


def yaw_of(quaternion_xyzw: Sequence[float]) -> float:
    """Yaw (rad) of an xyzw quaternion."""
    x, y, z, w = quaternion_xyzw
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def planar_state(client: object, body_id: int) -> tuple[float, float, float, float]:
    """A base's true (x, y, heading, forward speed)."""
    pos, orn = client.getBasePositionAndOrientation(body_id)  # type: ignore[attr-defined]
    lin, _ = client.getBaseVelocity(body_id)  # type: ignore[attr-defined]
    phi = yaw_of(orn)
    return pos[0], pos[1], phi, lin[0] * math.cos(phi) + lin[1] * math.sin(phi)


class DrivenWorld(Protocol):
    """What ``drive_base`` needs of a world (``SimWorld`` has all of it)."""

    client: object
    substeps_per_control: int

    @property
    def dt_physics_s(self) -> float: ...

    def step_physics(self) -> None: ...

    def base_pose(self, body: int) -> tuple[Sequence[float], Sequence[float]]: ...

    def set_base_velocity(self, body: int, linear: Sequence[float], angular: Sequence[float]) -> None: ...

    def add_energy(self, joules: float) -> None: ...


def drive_base(
    world: DrivenWorld,
    body_id: int,
    actuator: DiffDriveActuator,
    v_mps: float,
    omega_radps: float,
    rng: np.random.Generator,
    contact: Callable[[], bool] | None = None,
    sensor: PoseSensor | None = None,
) -> bool:
    """Command (v, omega) for one control period and drive ``body_id`` through it: at every
    physics substep the actuator's body velocity is set along the body's current heading (a
    base driven by ``resetBaseVelocity`` must be set every substep, or it skids). The period
    then passes for ``sensor`` (its latency and localisation drift).

    ``contact`` (optional) is queried after each substep until it first returns True; the
    return value is whether it did during this period (False without a check)."""
    actuator.command(v_mps, omega_radps, rng)
    pose_of, set_velocity = world.base_pose, world.set_base_velocity
    add_energy, step = world.add_energy, world.step_physics
    touched = False
    for v, omega, work_j in actuator.ramp(world.substeps_per_control, world.dt_physics_s):
        phi = yaw_of(pose_of(body_id)[1])
        add_energy(work_j)
        set_velocity(body_id, (v * math.cos(phi), v * math.sin(phi), 0.0), (0.0, 0.0, omega))
        step()
        if contact is not None and not touched:
            touched = contact()
    if sensor is not None and sensor.active:
        sensor.record(planar_state(world.client, body_id), rng)
    return touched
