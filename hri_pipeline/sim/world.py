"""A minimal pybullet world: its own physics client, a physics and a controller rate, a clock.

Subclasses (``SoccerWorld``, the arm world, ...) load their bodies in ``__init__`` and call
``mark_baseline()`` once everything is built. An episode reset calls ``restore_baseline()``
first, which puts every body, joint and contact cache back to that snapshot, so that an
episode's outcome depends only on its parameters and rng, never on earlier episodes run in the
same world (``deterministicOverlappingPairs`` makes the broadphase order reproducible too).

Only ``hri_pipeline.sim`` imports pybullet.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import os
import sys
from typing import Iterator, Sequence

import pybullet as p
import pybullet_data
from pybullet_utils.bullet_client import BulletClient

ALL_LINKS = -2
"""``getContactPoints``' link index for "any link" (its default)."""


@contextlib.contextmanager
def _native_stdout_silenced() -> Iterator[None]:
    """Drop what native code prints to stdout meanwhile (pybullet's ``argv[0]=`` on every
    connect, which would interleave with the progress bars of every worker)."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # no real stdout (e.g. captured): nothing to do
        yield
        return
    sys.stdout.flush()
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), fd)
            try:
                yield
            finally:
                ctypes.CDLL(None).fflush(None)  # C's buffered output goes to /dev/null, not later
                os.dup2(saved, fd)
    finally:
        os.close(saved)


class PhysicsClient(BulletClient):
    """A ``BulletClient`` that binds each pybullet function to its client once: the base
    class rebuilds the binding (``inspect`` plus a ``functools.partial``) on every call, a
    tenth of a skill's wall time at the physics rate."""

    def __getattr__(self, name: str):
        attribute = super().__getattr__(name)
        if isinstance(attribute, functools.partial) and name != "disconnect":
            self.__dict__[name] = attribute
        return attribute


def new_client(gui: bool = False) -> BulletClient:
    """A physics client of its own (DIRECT, or GUI), connected quietly."""
    with _native_stdout_silenced():
        return PhysicsClient(connection_mode=p.GUI if gui else p.DIRECT)


class SimWorld:
    """Owns one pybullet client, steps physics at ``physics_hz`` and control at ``control_hz``."""

    def __init__(
        self,
        physics_hz: float = 120.0,
        control_hz: float = 20.0,
        gravity_mps2: float = 9.81,
        gui: bool = False,
    ) -> None:
        substeps = physics_hz / control_hz
        if physics_hz <= 0 or control_hz <= 0 or abs(substeps - round(substeps)) > 1e-9:
            raise ValueError(
                f"physics_hz ({physics_hz}) must be a positive multiple of control_hz ({control_hz})"
            )
        self.physics_hz = float(physics_hz)
        self.control_hz = float(control_hz)
        self.substeps_per_control = int(round(substeps))
        self.client = new_client(gui)
        self.client_id: int = self.client._client
        """The client's id, for the per-substep calls below: pybullet's functions with the id
        passed positionally cost ~0.5 us less a call than through the client's keyword binding."""
        self.client.setAdditionalSearchPath(pybullet_data.getDataPath())
        self.client.setPhysicsEngineParameter(
            fixedTimeStep=self.dt_physics_s, deterministicOverlappingPairs=1
        )
        self.client.setGravity(0.0, 0.0, -gravity_mps2)
        self._physics_steps = 0
        self._energy_j = 0.0
        self._baseline_state: int | None = None
        self._closed = False

    # -- rates and clock -------------------------------------------------------------------
    @property
    def dt_physics_s(self) -> float:
        return 1.0 / self.physics_hz

    @property
    def dt_control_s(self) -> float:
        return 1.0 / self.control_hz

    @property
    def time_s(self) -> float:
        """Simulated time since the last clock reset (counted in whole physics steps)."""
        return self._physics_steps / self.physics_hz

    def reset_clock(self) -> None:
        self._physics_steps = 0

    @property
    def energy_j(self) -> float:
        """Energy the robot's drives spent since ``reset_energy`` (J; see ``sim.energy``)."""
        return self._energy_j

    def reset_energy(self) -> None:
        """Start metering afresh (a skill does at the start of its episode, so what it reports
        does not depend on what ran before, not even in the last bit)."""
        self._energy_j = 0.0

    def add_energy(self, joules: float) -> None:
        self._energy_j += joules

    # -- stepping --------------------------------------------------------------------------
    def step_physics(self) -> None:
        """Advance physics by one substep and the clock by ``dt_physics_s``."""
        p.stepSimulation(self.client_id)
        self._physics_steps += 1

    def base_pose(self, body: int) -> tuple[Sequence[float], Sequence[float]]:
        """A body's base position and xyzw orientation (read every substep by a driven base)."""
        return p.getBasePositionAndOrientation(body, self.client_id)

    def set_base_velocity(self, body: int, linear: Sequence[float], angular: Sequence[float]) -> None:
        """Set a body's base velocity (every substep of a driven base)."""
        p.resetBaseVelocity(body, linear, angular, self.client_id)

    # -- state -----------------------------------------------------------------------------
    def mark_baseline(self) -> None:
        """Snapshot the freshly built world; ``restore_baseline`` returns to it."""
        if self._baseline_state is not None:
            self.client.removeState(self._baseline_state)
        self._baseline_state = self.client.saveState()

    def restore_baseline(self) -> None:
        """Return all bodies, joints and contact caches to the baseline and zero the clock."""
        if self._baseline_state is None:
            raise RuntimeError("mark_baseline() was never called")
        self.client.restoreState(stateId=self._baseline_state)
        self.reset_clock()

    def set_body_pose(
        self,
        body: int,
        position: Sequence[float],
        orientation_xyzw: Sequence[float] = (0.0, 0.0, 0.0, 1.0),
        linear_velocity: Sequence[float] = (0.0, 0.0, 0.0),
        angular_velocity: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        """Place a body's base and set its base velocity explicitly."""
        self.client.resetBasePositionAndOrientation(body, position, orientation_xyzw)
        self.client.resetBaseVelocity(body, linear_velocity, angular_velocity)

    def in_contact(self, body_a: int, body_b: int) -> bool:
        """Whether the two bodies have a contact point after the last physics step."""
        return len(p.getContactPoints(body_a, body_b, ALL_LINKS, ALL_LINKS, self.client_id)) > 0

    # -- lifetime --------------------------------------------------------------------------
    def close(self) -> None:
        if not self._closed:
            self._closed = True
            try:
                self.client.disconnect()
            except p.error:
                pass

    def __enter__(self) -> "SimWorld":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass
