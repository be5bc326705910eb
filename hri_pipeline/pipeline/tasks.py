"""Evaluation tasks: instantiated plans, one per episode.

Planned scenarios sample a belief state per episode and instantiate the scenario's PDDL plan
for it (the plan is searched once); single-action scenarios bind one step to each random
episode of the action's sampler; the letters scenario builds its reach chains directly from
joint-space waypoints (no planner, as in the paper).

Beliefs are written nested per object in scenario files (``robot: {x: .., y: ..}``) so that
every value is reachable by a Hydra override (``scenario.task.belief_sampler.robot.x.low=-3``);
``flatten_belief`` turns them into the dotted fields the bindings read (``robot.x``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from hri_pipeline.pipeline.sampling import DISTRIBUTION_KEYS, episode_rng, parse_sampler, sample_parameters
from hri_pipeline.planning import FreeParameter, InstantiatedPlan, InstantiatedStep, StepParameter

MAX_BELIEF_DRAWS = 1000


@dataclass(frozen=True)
class EpisodeTask:
    """One evaluation episode: its plan, and how its world is laid out (``belief`` for
    ``apply_belief`` scenarios; ``setup``: a skill and parameters whose ``reset_to`` starts it;
    neither: the first step's ``reset_to``)."""

    episode: int
    plan: InstantiatedPlan
    belief: Mapping[str, float] | None = None
    setup: tuple[str, Mapping[str, float]] | None = None


def flatten_belief(nested: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{robot: {x: 1}}`` -> ``{"robot.x": 1}``; a sampler's distributions (mappings of
    ``low``/``high``/``value``/``like``/``plus``) are leaves."""
    out: dict[str, Any] = {}
    for key, value in nested.items():
        name = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping) and value and not set(value) <= DISTRIBUTION_KEYS:
            out.update(flatten_belief(value, name))
        else:
            out[name] = value
    return out


def sample_beliefs(
    sampler: Mapping[str, Any],
    seed: int,
    episodes: Sequence[int],
    is_physical: Callable[[Mapping[str, float]], bool] | None = None,
) -> list[dict[str, float]]:
    """One belief state per episode id, episode ``i`` drawn from ``(seed, "eval", i)``;
    a belief that ``is_physical`` rejects (the ball inside the robot) is redrawn from the same
    generator, so episode ``i`` stays a function of its seed."""
    flat = flatten_belief(sampler)
    distributions = parse_sampler(flat, tuple(flat))
    beliefs = []
    for i in episodes:
        rng = episode_rng(seed, "eval", i)
        for _ in range(MAX_BELIEF_DRAWS):
            belief = sample_parameters(distributions, rng)
            if is_physical is None or is_physical(belief):
                break
        else:
            raise RuntimeError(f"belief sampler: no physical start in {MAX_BELIEF_DRAWS} draws for episode {i}")
        beliefs.append(belief)
    return beliefs


def bound_plan(skill: str, params: Mapping[str, float], order: Sequence[str]) -> InstantiatedPlan:
    """A one-step plan with every parameter bound (a single action's random episode)."""
    step = InstantiatedStep(0, skill, skill, ("start", "goal"), tuple(StepParameter(p, value=float(params[p])) for p in order))
    return InstantiatedPlan((step,), ())


def waypoint_velocity_range(q_before: float, q: float, q_after: float, limit: float, eps: float = 1e-6) -> tuple[float, float] | None:
    """The velocity range of one joint passing through a waypoint: in the direction of travel
    when the joint keeps moving that way, ``None`` (it must stop) when it reverses or rests."""
    d_in, d_out = q - q_before, q_after - q
    if d_in * d_out <= 0 or abs(d_in) < eps or abs(d_out) < eps:
        return None
    return (0.0, float(limit)) if d_out > 0 else (-float(limit), 0.0)


def letter_plan(
    name: str,
    waypoints: Sequence[Sequence[float]],
    velocity_limits: Sequence[float],
    skill: str = "reach",
) -> InstantiatedPlan:
    """A chain of ``reach`` steps through joint-space waypoints, at rest at both ends. The
    velocity of a joint at an intermediate waypoint is free within the direction of travel
    when the joint keeps moving that way, and zero where it reverses (it has to stop there)."""
    points = np.asarray(waypoints, dtype=float)
    if points.ndim != 2 or points.shape[1] != len(velocity_limits) or len(points) < 2:
        raise ValueError(f"letter {name!r}: waypoints must be >= 2 rows of {len(velocity_limits)} joint angles")
    joints = range(1, points.shape[1] + 1)
    free: list[FreeParameter] = []
    velocity: dict[tuple[int, int], StepParameter] = {}
    for k in range(len(points)):
        for j in joints:
            interior = 0 < k < len(points) - 1
            span = (
                waypoint_velocity_range(points[k - 1, j - 1], points[k, j - 1], points[k + 1, j - 1], velocity_limits[j - 1])
                if interior
                else None
            )
            if span is None:
                velocity[k, j] = StepParameter(f"qd{j}", value=0.0)
            else:
                free.append(FreeParameter(f"{name}.wp{k}.qd{j}", *span))
                velocity[k, j] = StepParameter(f"qd{j}", free=free[-1].name)

    def state(k: int, suffix: str) -> list[StepParameter]:
        positions = [StepParameter(f"q{j}{suffix}", value=float(points[k, j - 1])) for j in joints]
        speeds = [StepParameter(f"qd{j}{suffix}", value=velocity[k, j].value, free=velocity[k, j].free) for j in joints]
        return positions + speeds

    steps = tuple(
        InstantiatedStep(k, skill, skill, (f"{name}.wp{k}", f"{name}.wp{k + 1}"), tuple(state(k, "") + state(k + 1, "_g")))
        for k in range(len(points) - 1)
    )
    return InstantiatedPlan(steps, tuple(free))


def pen_to_joint_space(
    stroke: Sequence[Sequence[float]],
    link_lengths_m: Sequence[float],
    origin_m: Sequence[float],
    size_m: float,
    elbow: str = "up",
) -> list[list[float]]:
    """Letter coordinates in the unit square, drawn with the pen on the table: the square is
    scaled to ``size_m`` and placed at ``origin_m`` (its lower-left corner, in the arm's base
    frame), and each point is mapped to joint angles by the planar arm's inverse kinematics."""
    l1, l2 = (float(v) for v in link_lengths_m)
    sign = 1.0 if elbow == "up" else -1.0
    out = []
    for u, v in stroke:
        x, y = origin_m[0] + size_m * u, origin_m[1] + size_m * v
        c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2 * l1 * l2)
        if not -1.0 <= c2 <= 1.0:
            raise ValueError(f"letter point ({u}, {v}) -> pen ({x:.3f}, {y:.3f}) m is out of the arm's reach")
        q2 = sign * float(np.arccos(c2))
        q1 = float(np.arctan2(y, x) - np.arctan2(l2 * np.sin(q2), l1 + l2 * np.cos(q2)))
        out.append([q1, q2])
    return out


def box_to_joint_space(stroke: Sequence[Sequence[float]], box: Mapping[str, Sequence[float]]) -> list[list[float]]:
    """Letter coordinates in the unit square drawn directly in joint space (q1 from u, q2 from v),
    as the paper's Fig. 12 shows them."""
    (q1_lo, q1_hi), (q2_lo, q2_hi) = box["q1"], box["q2"]
    return [[q1_lo + u * (q1_hi - q1_lo), q2_lo + v * (q2_hi - q2_lo)] for u, v in stroke]


def letter_waypoints(stroke: Sequence[Sequence[float]], space: Any) -> list[list[float]]:
    """Joint waypoints of a letter: ``space.kind`` is ``joint`` (a box in joint space) or
    ``pen`` (a square on the table, through inverse kinematics); see ``LetterSpace``."""
    if space.kind == "joint":
        return box_to_joint_space(stroke, space.box)
    if space.kind == "pen":
        return pen_to_joint_space(stroke, space.link_lengths_m, space.origin_m, space.size_m, space.elbow)
    raise ValueError(f"letter space kind must be 'joint' or 'pen', got {space.kind!r}")
