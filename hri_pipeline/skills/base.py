"""The Skill interface: procedural knowledge as parameterised controllers over a sim world.

A skill takes named continuous parameters (start state and goal state, e.g. ``x, y, phi, v,
x_g, y_g, phi_g, v_g``), runs a controller in a simulated world and returns an ``Outcome``.

Two entry points:

* ``reset_to(world, params)`` puts the world into the start state that the parameters
  describe (used by experience collection, where start states are sampled);
* ``execute(world, params, rng)`` runs the controller from the world's *current* state towards
  the goal parameters (used both by collection, after ``reset_to``, and by plan execution, where
  the start state is whatever the previous step left).

Same world state + same params + same ``rng`` state -> same outcome.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, Protocol, runtime_checkable

import numpy as np

FAILURE_TIMEOUT = "timeout"
FAILURE_BALL_LOST = "ball_lost"
FAILURE_COLLISION = "collision"
FAILURE_UNREACHABLE = "unreachable"


@dataclass(frozen=True)
class Outcome:
    """What executing a skill once produced.

    ``duration_s`` is simulated time until the goal was reached (or until failure);
    ``energy_j`` the energy the robot's drives spent meanwhile (``sim.energy``).
    ``failure`` is ``None`` on success, else one of the ``FAILURE_*`` causes.
    ``trajectory`` optionally holds one row per controller tick (columns in
    ``trajectory_columns``). ``final_state`` is the observed state at the end (same keys as
    the start-state parameters, e.g. ``x, y, phi, v``).
    """

    duration_s: float
    success: bool
    failure: str | None = None
    final_state: Mapping[str, float] = field(default_factory=dict)
    trajectory: np.ndarray | None = None
    trajectory_columns: tuple[str, ...] = ()
    energy_j: float = 0.0

    def __post_init__(self) -> None:
        if self.success and self.failure is not None:
            raise ValueError(f"successful outcome cannot have failure cause {self.failure!r}")
        if not self.success and self.failure is None:
            raise ValueError("failed outcome needs a failure cause")
        if not np.isfinite(self.duration_s) or self.duration_s < 0:
            raise ValueError(f"duration_s must be finite and >= 0, got {self.duration_s}")
        if not np.isfinite(self.energy_j) or self.energy_j < 0:
            raise ValueError(f"energy_j must be finite and >= 0, got {self.energy_j}")


@runtime_checkable
class Skill(Protocol):
    """A parameterised controller. ``name`` matches the PDDL action and ``conf/action/<name>.yaml``."""

    name: str
    parameter_names: tuple[str, ...]

    def reset_to(self, world: Any, params: Mapping[str, float]) -> None:
        """Put ``world`` into the start state given by ``params`` (collection only)."""
        ...

    def execute(
        self,
        world: Any,
        params: Mapping[str, float],
        rng: np.random.Generator,
        record_trajectory: bool = False,
    ) -> Outcome:
        """Run from the world's current state towards the goal in ``params``."""
        ...

    def start_state(self, world: Any) -> dict[str, float]:
        """The start-state parameters (e.g. ``x, y, phi, v``) as the world is now, in this
        skill's own convention; plan execution feeds them to the duration model."""
        ...


def check_params(skill: Skill, params: Mapping[str, float]) -> None:
    """Raise ``KeyError`` naming the skill and the missing or non-finite parameters."""
    missing = [p for p in skill.parameter_names if p not in params]
    if missing:
        raise KeyError(f"skill {skill.name!r} is missing parameters {missing}")
    bad = [p for p in skill.parameter_names if not np.isfinite(params[p])]
    if bad:
        raise ValueError(f"skill {skill.name!r} got non-finite parameters {bad}")
