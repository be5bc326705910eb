"""Actuator model of a differential-drive base: latency, acceleration limits, noise and slip.

Pure numpy (no pybullet): turns commanded (v, omega) at the control rate into the body
velocity to apply at every physics substep.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from hri_pipeline.sim.noise import BaseNoise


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
    """Wheel-speed state of the base; ``substep`` ramps it towards the (delayed) command."""

    def __init__(self, limits: DriveLimits, noise: BaseNoise) -> None:
        self.limits = limits
        self.noise = noise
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
        v = float(np.clip(v_mps, 0.0, lim.v_max_mps))
        omega = float(np.clip(omega_radps, -lim.omega_max_radps, lim.omega_max_radps))
        v, omega = self.noise.perturb_command(v, omega, rng)
        self.slip = self.noise.next_slip(self.slip, rng)
        self._queue.append((max(v, 0.0), omega))
        self._target = self._queue.popleft()

    def substep(self, dt_s: float) -> tuple[float, float]:
        """Ramp wheel speeds for one physics substep; return the body (v, omega) after slip."""
        lim = self.limits
        v_t, w_t = self._target
        self.v_mps += _clamp(v_t - self.v_mps, lim.a_max_mps2 * dt_s)
        self.omega_radps += _clamp(w_t - self.omega_radps, lim.alpha_max_radps2 * dt_s)
        grip = 1.0 - min(max(self.slip, 0.0), 0.5)
        return self.v_mps * grip, self.omega_radps * grip


def _clamp(value: float, bound: float) -> float:
    """Clamp to [-bound, bound] (plain floats: this runs every physics substep)."""
    return bound if value > bound else (-bound if value < -bound else value)
