"""Noise model of a real Pioneer I base: actuation noise, wheel slip, latency, sensing noise,
and (``PoseSensor``) sensing latency and a drifting localisation error.

Every random draw comes from the ``numpy.random.Generator`` passed in by the caller, so a
seeded episode is reproducible. ``enabled=False`` gives an ideal, deterministic robot that
never touches the generator.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, fields, replace
from typing import Any, Mapping

import numpy as np


@dataclass(frozen=True)
class BaseNoise:
    """Noise levels; the defaults are a realistic but learnable proxy of the real robot.

    Actuation noise is multiplicative on the commanded speeds, drawn per control tick. Wheel
    slip is the fraction of the wheel speed that is lost, an AR(1) process per control tick
    (mean ``slip_mean``, stationary std ``slip_std``, lag-1 correlation ``slip_corr``).
    ``latency_ticks`` delays every command by whole control ticks. Sensing noise is white
    Gaussian on the pose and speed the controller sees; on top of it, the pose may be
    ``sensing_latency_ticks`` control ticks old and offset by a localisation error that drifts
    (an AR(1) process per axis and control tick: stationary std ``localisation_drift_std_m``,
    lag-1 correlation ``localisation_drift_corr``). Both are off by default.
    """

    enabled: bool = True
    v_rel_std: float = 0.03
    omega_rel_std: float = 0.05
    omega_abs_std_radps: float = 0.02
    slip_mean: float = 0.02
    slip_std: float = 0.015
    slip_corr: float = 0.95
    latency_ticks: int = 1
    position_std_m: float = 0.01
    heading_std_rad: float = 0.01
    speed_std_mps: float = 0.01
    sensing_latency_ticks: int = 0
    localisation_drift_std_m: float = 0.0
    localisation_drift_corr: float = 0.98

    def __post_init__(self) -> None:
        if self.latency_ticks < 0 or self.sensing_latency_ticks < 0:
            raise ValueError("latency_ticks and sensing_latency_ticks must be >= 0")
        if not 0.0 <= self.localisation_drift_corr < 1.0:
            raise ValueError("localisation_drift_corr must be in [0, 1)")
        if not 0.0 <= self.slip_corr < 1.0:
            raise ValueError("slip_corr must be in [0, 1)")

    @classmethod
    def from_config(cls, config: Mapping[str, Any] | "BaseNoise" | None) -> "BaseNoise":
        """Build from a plain mapping (YAML); ``None`` gives the defaults."""
        if config is None:
            return cls()
        if isinstance(config, cls):
            return config
        known = {f.name for f in fields(cls)}
        unknown = set(config) - known
        if unknown:
            raise KeyError(f"unknown noise settings {sorted(unknown)}; known: {sorted(known)}")
        return cls(**dict(config))

    @classmethod
    def off(cls) -> "BaseNoise":
        """An ideal robot: no noise, no slip, no latency."""
        return cls(enabled=False)

    @property
    def effective_latency_ticks(self) -> int:
        return self.latency_ticks if self.enabled else 0

    def with_overrides(self, **changes: Any) -> "BaseNoise":
        return replace(self, **changes)

    # -- draws (never called when disabled) ---------------------------------------------------
    def initial_slip(self, rng: np.random.Generator) -> float:
        if not self.enabled:
            return 0.0
        return float(self.slip_mean + self.slip_std * rng.standard_normal())

    def next_slip(self, slip: float, rng: np.random.Generator) -> float:
        if not self.enabled:
            return 0.0
        innovation = self.slip_std * math.sqrt(1.0 - self.slip_corr**2) * rng.standard_normal()
        return self.slip_mean + self.slip_corr * (slip - self.slip_mean) + innovation

    def perturb_command(
        self, v_mps: float, omega_radps: float, rng: np.random.Generator
    ) -> tuple[float, float]:
        if not self.enabled:
            return v_mps, omega_radps
        e_v, e_w, e_w_abs = rng.standard_normal(3).tolist()  # plain floats: this runs every control tick
        v = v_mps * (1.0 + self.v_rel_std * e_v)
        omega = omega_radps * (1.0 + self.omega_rel_std * e_w) + self.omega_abs_std_radps * e_w_abs
        return v, omega

    def perturb_observation(
        self, x_m: float, y_m: float, phi_rad: float, v_mps: float, rng: np.random.Generator
    ) -> tuple[float, float, float, float]:
        if not self.enabled:
            return x_m, y_m, phi_rad, v_mps
        e_x, e_y, e_phi, e_v = rng.standard_normal(4).tolist()
        return (
            x_m + self.position_std_m * e_x,
            y_m + self.position_std_m * e_y,
            phi_rad + self.heading_std_rad * e_phi,
            v_mps + self.speed_std_mps * e_v,
        )


class PoseSensor:
    """What the controller sees of the base pose: the true state ``sensing_latency_ticks``
    control ticks ago, offset by the drifting localisation error, plus white sensing noise.
    ``record`` the true state every control tick; ``reset`` when the base is placed."""

    def __init__(self, noise: BaseNoise) -> None:
        self.noise = noise
        self.latency = noise.sensing_latency_ticks if noise.enabled else 0
        self.drifts = noise.enabled and noise.localisation_drift_std_m > 0.0
        self._history: deque[tuple[float, float, float, float]] = deque(maxlen=self.latency + 1)
        self.drift = np.zeros(2)

    @property
    def active(self) -> bool:
        """Whether control ticks matter to it (latency or drift): else ``record`` is a no-op."""
        return bool(self.latency) or self.drifts

    def reset(self) -> None:
        self._history.clear()

    def begin_episode(self, rng: np.random.Generator) -> None:
        """Draw the episode's initial localisation error (from its stationary distribution)."""
        if self.drifts:
            self.drift = self.noise.localisation_drift_std_m * rng.standard_normal(2)

    def record(self, state: tuple[float, float, float, float], rng: np.random.Generator) -> None:
        """One control tick passed at true ``state`` (x, y, phi, v): remember it, drift the error."""
        if self.latency:
            self._history.append(state)
        if self.drifts:
            corr, std = self.noise.localisation_drift_corr, self.noise.localisation_drift_std_m
            self.drift = corr * self.drift + std * np.sqrt(1.0 - corr**2) * rng.standard_normal(2)

    def sense(self, now: tuple[float, float, float, float], rng: np.random.Generator) -> tuple[float, float, float, float]:
        """The observed (x, y, phi, v), ``now`` being the true state."""
        x, y, phi, v = self._history[0] if self.latency and len(self._history) == self._history.maxlen else now
        if self.drifts:
            x, y = x + float(self.drift[0]), y + float(self.drift[1])
        return self.noise.perturb_observation(x, y, phi, v, rng)
