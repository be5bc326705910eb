"""Energy the drives spend: the work of a wheeled base's drives and of an arm's joint motors.

Pure math (like ``diff_drive``'s actuator), no simulator:

- ``WheelDrive.power_w(v, omega, a, alpha)``: two driven wheels ``track_m`` apart carry a base
  of ``mass_kg`` (yaw inertia of a solid disc of ``radius_m``). Each wheel pushes half the
  mass's inertial force, +- the differential force that turns the base, and rolls against
  ``rolling_resistance`` x its share of the weight. Its drive's power is |force x wheel speed|
  (no recuperation: braking costs too). The speeds and accelerations are the commanded wheel
  state (the actuator's ramp), before slip.
- ``joint_power_w(torques, velocities)``: sum of |torque x joint velocity| over the joints.

Worlds integrate these into a cumulative meter (``SimWorld.energy_j``) as they integrate time,
and a skill reports the difference over its episode, as it reports its duration.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

GRAVITY_MPS2 = 9.81


@dataclass(frozen=True)
class WheelDrive:
    """The drive train a base's wheel work is computed for (see the module docstring)."""

    mass_kg: float
    track_m: float
    radius_m: float
    rolling_resistance: float = 0.02
    _per_wheel: tuple[float, float, float, float] = field(init=False, repr=False, compare=False)
    """Half track, half mass, yaw inertia over the track, rolling force: constant per drive,
    computed once (``power_w`` runs at every physics substep)."""

    def __post_init__(self) -> None:
        if min(self.mass_kg, self.track_m, self.radius_m) <= 0 or self.rolling_resistance < 0:
            raise ValueError(f"wheel drive needs positive mass, track and radius and rolling_resistance >= 0, got {self}")
        half_mass = 0.5 * self.mass_kg
        yaw_inertia = 0.5 * self.mass_kg * self.radius_m**2
        object.__setattr__(self, "_per_wheel", (0.5 * self.track_m, half_mass, yaw_inertia / self.track_m,
                                                self.rolling_resistance * half_mass * GRAVITY_MPS2))

    def power_w(self, v_mps: float, omega_radps: float, a_mps2: float, alpha_radps2: float) -> float:
        """Summed |force x speed| of both wheel drives."""
        half_track, half_mass, inertia_per_track, rolling_n = self._per_wheel
        turning_n = inertia_per_track * alpha_radps2  # each wheel's share of the yaw torque
        total = 0.0
        for side in (-1.0, 1.0):
            speed = v_mps + side * omega_radps * half_track
            force = half_mass * a_mps2 + side * turning_n
            if speed > 0.0:
                force += rolling_n
            elif speed < 0.0:
                force -= rolling_n
            total += abs(force * speed)
        return total


def joint_power_w(torques_nm: Sequence[float], velocities_radps: Sequence[float]) -> float:
    """Summed |torque x velocity| over the joints (W)."""
    return sum(abs(t * v) for t, v in zip(torques_nm, velocities_radps, strict=True))
