"""Figures of executed plans: the search space of refinement (paper Fig. 9), letters in joint
space (Fig. 12), top-down paths with asserted subgoals (Fig. 11) for mobile robots, and the
prediction error and improvement over the blocks of an online evaluation."""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hri_pipeline.pipeline.execution import ChainOutcome  # noqa: E402
from hri_pipeline.pipeline.refinement import ChainObjective  # noqa: E402
from hri_pipeline.planning import InstantiatedPlan  # noqa: E402

Result = tuple[int, str, ChainOutcome]
COLOURS = ("tab:red", "tab:green", "tab:blue", "tab:purple", "tab:orange")


def search_space_figure(plan: InstantiatedPlan, predictors, vary: str, chosen: Mapping[str, Mapping[str, float]]):
    """Fig. 9: predicted duration of each step and their sum over one free parameter, the
    other free parameters at the last mode's choice; each mode's choice marked."""
    j = plan.free_names.index(vary)
    low, high = plan.bounds
    grid = np.linspace(low[j], high[j], 361)
    reference = list(chosen.values())[-1]
    base = np.array([reference.get(n, (lo + hi) / 2.0) for n, lo, hi in zip(plan.free_names, low, high)])
    X = np.repeat(base[None, :], len(grid), axis=0)
    X[:, j] = grid
    per_step = ChainObjective(plan, predictors, tuple(range(len(plan.steps)))).per_step(X)
    figure, axes = plt.subplots(1, len(plan.steps) + 1, figsize=(4 * (len(plan.steps) + 1), 3.6))
    is_angle = vary.endswith("phi")
    shown = np.degrees(grid) if is_angle else grid
    for k, axis in enumerate(axes[:-1]):
        axis.plot(shown, per_step[:, k])
        axis.set_title(f"step {k + 1}: {plan.steps[k].skill}", fontsize=9)
    axes[-1].plot(shown, per_step.sum(axis=1), color="black")
    axes[-1].set_title("sum (search space)", fontsize=9)
    for (mode, values), colour in zip(chosen.items(), COLOURS):
        if vary in values:
            x = np.degrees(values[vary]) if is_angle else values[vary]
            for axis in axes:
                axis.axvline(x, color=colour, ls="--", lw=1, label=mode)
    for axis in axes:
        axis.set_xlabel(f"{vary} ({'deg' if is_angle else ''})")
        axis.grid(alpha=0.3)
    axes[0].set_ylabel("predicted duration (s)")
    axes[-1].legend(fontsize=8)
    figure.tight_layout()
    return figure


def letters_figure(results: Sequence[Result], plans: Sequence[InstantiatedPlan], modes: Sequence[str]):
    """Fig. 12: joint-space trajectories of each mode (the first dashed)."""
    n = len(plans)
    cols = min(6, n)
    rows = int(np.ceil(n / cols))
    figure, axes = plt.subplots(rows, cols, figsize=(2.6 * cols, 2.6 * rows), squeeze=False)
    by_key = {(e, m): o for e, m, o in results}
    episodes = sorted({e for e, _, _ in results})
    for i, (episode, plan) in enumerate(zip(episodes, plans)):
        axis = axes[i // cols][i % cols]
        for m, (mode, colour) in enumerate(zip(modes, COLOURS)):
            outcome = by_key.get((episode, mode))
            if outcome is None:
                continue
            for trajectory in outcome.trajectories:
                if trajectory is not None and len(trajectory):
                    axis.plot(trajectory[:, 1], trajectory[:, 2], lw=1.2, color=colour, ls="--" if m == 0 else "-")
            axis.text(0.02, 0.02 + 0.1 * m, f"{mode}: {outcome.duration_s:.1f}s", transform=axis.transAxes, fontsize=7, color=colour)
        points = np.array([[p.value for p in step.parameters[:2]] for step in plan.steps] +
                          [[p.value for p in plan.steps[-1].parameters[4:6]]])
        axis.plot(points[:, 0], points[:, 1], "k.", ms=5)
        axis.set_title(plan.free_names[0].split(".")[0] if plan.free_names else "", fontsize=9)
        axis.set_xticks([]); axis.set_yticks([])
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    figure.suptitle(f"letters in joint space (q1 horizontal, q2 vertical): {', '.join(modes)}", fontsize=9)
    figure.tight_layout()
    return figure


def top_down_figure(results: Sequence[Result], modes: Sequence[str], title: str = ""):
    """Robot (and ball) paths of a few episodes seen from above, one panel per episode, every
    mode; asserted subgoals drawn as arrows (the pose their leg drives to)."""
    episodes = sorted({e for e, _, _ in results})
    figure, axes = plt.subplots(1, len(episodes), figsize=(4 * len(episodes), 3.6), squeeze=False)
    by_key = {(e, m): o for e, m, o in results}
    for axis, episode in zip(axes[0], episodes):
        for mode, colour in zip(modes, COLOURS):
            outcome = by_key.get((episode, mode))
            if outcome is None:
                continue
            for trajectory in outcome.trajectories:
                if trajectory is not None and len(trajectory):
                    axis.plot(trajectory[:, 1], trajectory[:, 2], color=colour, lw=1.2)
                    if np.isfinite(trajectory[0, 5]):
                        axis.add_patch(plt.Circle((trajectory[0, 5], trajectory[0, 6]), 0.11, color="orange", zorder=3))
            for leg in (s for s in outcome.steps if s.inserted):  # the subgoal is the leg's goal pose
                p = leg.parameters
                axis.arrow(p["x_g"], p["y_g"], 0.3 * np.cos(p["phi_g"]), 0.3 * np.sin(p["phi_g"]), width=0.03, color=colour)
            state = "ok" if outcome.success else outcome.failure
            axis.plot([], [], color=colour, label=f"{mode} {outcome.duration_s:.1f}s {state}")
        axis.set_aspect("equal")
        axis.legend(fontsize=7)
        axis.set_title(f"episode {episode}", fontsize=9)
        axis.grid(alpha=0.3)
    if title:
        figure.suptitle(title, fontsize=9)
    figure.tight_layout()
    return figure


def shown_asserted(table: Any, n: int) -> list[int]:
    """Up to ``n`` episodes in which a mode asserted subgoals, one with two if there is one."""
    asserted = table[table["subgoals"] > 0]
    first = sorted(asserted["episode"].unique())[:n]
    nested = sorted(asserted.loc[asserted["subgoals"] >= 2, "episode"].unique())
    if nested and n > 0 and not set(nested) & set(first):
        first = first[: n - 1] + nested[:1]
    return [int(e) for e in first]


def online_error_figure(table: Any, baseline: str, title: str):
    """Online learning: per skill, the duration models' MAE on each block's executed steps
    (solid: the models the block ran with; dashed: the initial models on the same steps), and
    each mode's improvement over ``baseline`` per block (``online_report.blocks_table``)."""
    figure, (error, gain) = plt.subplots(1, 2, figsize=(11, 4))
    blocks = table["block"].to_numpy()
    skills = [c.split(".", 1)[1] for c in table.columns if c.startswith("mae_s.")]
    for colour, skill in zip(COLOURS * 4, skills):
        error.plot(blocks, table[f"mae_s.{skill}"], "o-", color=colour, label=skill)
        error.plot(blocks, table[f"initial_mae_s.{skill}"], "x--", color=colour, alpha=0.6, label=f"{skill} (initial model)")
    error.set_xlabel("block")
    error.set_ylabel("MAE on the block's executed steps (s)")
    error.legend(fontsize=7)
    modes = [c.split(".", 1)[1] for c in table.columns if c.startswith("improvement.")]
    for colour, mode in zip(COLOURS * 4, modes):
        gain.plot(blocks, 100 * table[f"improvement.{mode}"], "o-", color=colour, label=f"{mode} vs {baseline} (paired)")
        gain.plot(blocks, 100 * table[f"all_improvement.{mode}"], "x--", color=colour, alpha=0.6, label=f"{mode}, all episodes")
    gain.axhline(0.0, color="grey", lw=0.8)
    gain.set_xlabel("block")
    gain.set_ylabel("improvement over the baseline (%)")
    gain.legend(fontsize=7)
    for axis in (error, gain):
        axis.set_xticks(blocks)
        axis.grid(alpha=0.3)
    figure.suptitle(title, fontsize=10)
    figure.tight_layout()
    return figure


def close(figure) -> None:
    plt.close(figure)
