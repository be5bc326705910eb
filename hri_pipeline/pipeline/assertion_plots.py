"""Fig. 11: ball approaches with their asserted subgoals, seen from above."""

from __future__ import annotations

from typing import Any, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hri_pipeline.pipeline.evaluation import EpisodeJob  # noqa: E402


def approaches_figure(recorded: Sequence[tuple[int, str, Any]], jobs: Sequence[EpisodeJob], world: Any):
    """Each asserted approach: start, ball, the refined subgoal and the executed path
    (``recorded``: the jobs' results with trajectories, in the jobs' order)."""
    figure, axis = plt.subplots(figsize=(8, 5))
    colours = plt.cm.tab10(np.linspace(0, 1, 10))
    for (episode, _, outcome), job, colour in zip(recorded, jobs, colours):
        params = dict(job.setup[1])
        for trajectory in outcome.trajectories:
            if trajectory is not None and len(trajectory):
                axis.plot(trajectory[:, 1], trajectory[:, 2], color=colour, lw=1.2)
        axis.plot(params["x"], params["y"], "o", color=colour, ms=5)
        axis.add_patch(plt.Circle((params["x_g"], params["y_g"]), 0.11, color="orange", zorder=3))
        for sub in subgoals(outcome.free_values).values():
            heading = sub.get("phi", params["phi_g"])  # an aligned subgoal faces the approach heading
            axis.arrow(sub["x"], sub["y"], 0.3 * np.cos(heading), 0.3 * np.sin(heading), width=0.03, color=colour)
        axis.plot([], [], color=colour, label=f"episode {episode}: {'success' if outcome.success else outcome.steps[-1].failure}")
    axis.set_aspect("equal")
    axis.grid(alpha=0.3)
    axis.legend(fontsize=7)
    axis.set_title("asserted subgoals (arrows), start (dots), ball (orange)", fontsize=10)
    figure.tight_layout()
    return figure


def subgoals(free_values: dict[str, float]) -> dict[str, dict[str, float]]:
    """The chosen subgoals by name (``subgoal0``, ``subgoal0_1``, ...): their free values."""
    grouped: dict[str, dict[str, float]] = {}
    for name, value in free_values.items():
        prefix, _, parameter = name.partition(".")
        if prefix.startswith("subgoal"):
            grouped.setdefault(prefix, {})[parameter] = value
    return grouped


def close(figure) -> None:
    plt.close(figure)
