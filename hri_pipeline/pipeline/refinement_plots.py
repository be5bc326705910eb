"""Figures of subgoal refinement: the search space (paper Figs. 9, 10) and executed
trajectories (Fig. 12 for letters, a top-down view for mobile robots)."""

from __future__ import annotations

from typing import Any, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hri_pipeline.pipeline.evaluation import EpisodeJob, ExecutionSetup, run_parallel  # noqa: E402
from hri_pipeline.pipeline.refinement import ChainObjective  # noqa: E402
from hri_pipeline.planning import InstantiatedPlan  # noqa: E402


def search_space_figure(plan: InstantiatedPlan, predictors, vary: str, chosen: dict[str, dict[str, float]]):
    """Fig. 9: predicted duration of each step and their sum over one free parameter, the
    other free parameters at the refined choice; the modes' choices marked."""
    j = plan.free_names.index(vary)
    low, high = plan.bounds
    grid = np.linspace(low[j], high[j], 361)
    base = np.array([chosen["refined"][n] for n in plan.free_names])
    X = np.repeat(base[None, :], len(grid), axis=0)
    X[:, j] = grid
    objective = ChainObjective(plan, predictors, tuple(range(len(plan.steps))))
    per_step = objective.per_step(X)
    figure, axes = plt.subplots(1, len(plan.steps) + 1, figsize=(4 * (len(plan.steps) + 1), 3.6), sharey=False)
    is_angle = vary.endswith("phi")
    shown = np.degrees(grid) if is_angle else grid
    for k, axis in enumerate(axes[:-1]):
        axis.plot(shown, per_step[:, k])
        axis.set_title(f"step {k + 1}: {plan.steps[k].skill}", fontsize=9)
    axes[-1].plot(shown, per_step.sum(axis=1), color="black")
    axes[-1].set_title("sum (search space)", fontsize=9)
    for mode, colour in (("greedy", "tab:red"), ("refined", "tab:green")):
        if mode in chosen:
            x = chosen[mode][vary]
            for axis in axes:
                axis.axvline(np.degrees(x) if is_angle else x, color=colour, ls="--", lw=1, label=mode)
    for axis in axes:
        axis.set_xlabel(f"{vary} ({'deg' if is_angle else ''})")
        axis.grid(alpha=0.3)
    axes[0].set_ylabel("predicted duration (s)")
    axes[-1].legend(fontsize=8)
    figure.tight_layout()
    return figure


def letters_figure(results: Sequence[tuple[int, str, Any]], plans: Sequence[InstantiatedPlan], modes: tuple[str, str]):
    """Fig. 12: joint-space trajectories without (green dashed) and with refinement (blue)."""
    n = len(plans)
    cols = min(6, n)
    rows = int(np.ceil(n / cols))
    figure, axes = plt.subplots(rows, cols, figsize=(2.6 * cols, 2.6 * rows), squeeze=False)
    by_key = {(e, m): o for e, m, o in results}
    for i, plan in enumerate(plans):
        axis = axes[i // cols][i % cols]
        for mode, style in ((modes[0], dict(color="tab:green", ls="--")), (modes[1], dict(color="tab:blue", ls="-"))):
            outcome = by_key.get((i, mode))
            if outcome is None:
                continue
            for trajectory in outcome.trajectories:
                if trajectory is not None and len(trajectory):
                    axis.plot(trajectory[:, 1], trajectory[:, 2], lw=1.2, **style)
            axis.text(0.02, 0.02 if mode == modes[0] else 0.12, f"{mode}: {outcome.duration_s:.1f}s",
                      transform=axis.transAxes, fontsize=7, color=style["color"])
        points = np.array([[p.value for p in step.parameters[:2]] for step in plan.steps] +
                          [[p.value for p in plan.steps[-1].parameters[4:6]]])
        axis.plot(points[:, 0], points[:, 1], "k.", ms=5)
        axis.set_title(plan.free_names[0].split(".")[0] if plan.free_names else "", fontsize=9)
        axis.set_xticks([]); axis.set_yticks([])
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    figure.suptitle("letters in joint space (q1 horizontal, q2 vertical): zero velocities (green dashed) vs refined (blue)", fontsize=9)
    figure.tight_layout()
    return figure


def top_down_figure(results: Sequence[tuple[int, str, Any]], modes: tuple[str, str]):
    """Robot (and ball) paths of a few episodes seen from above, both modes."""
    episodes = sorted({e for e, _, _ in results})
    figure, axes = plt.subplots(1, len(episodes), figsize=(4 * len(episodes), 3.4), squeeze=False)
    by_key = {(e, m): o for e, m, o in results}
    for axis, episode in zip(axes[0], episodes):
        for mode, colour in ((modes[0], "tab:red"), (modes[1], "tab:green")):
            outcome = by_key.get((episode, mode))
            if outcome is None:
                continue
            for trajectory in outcome.trajectories:
                if trajectory is not None and len(trajectory):
                    axis.plot(trajectory[:, 1], trajectory[:, 2], color=colour, lw=1.2)
            axis.plot([], [], color=colour, label=f"{mode} {outcome.duration_s:.1f}s")
        axis.set_aspect("equal")
        axis.legend(fontsize=7)
        axis.set_title(f"episode {episode}", fontsize=9)
        axis.grid(alpha=0.3)
    figure.tight_layout()
    return figure


def log_scenario_figures(ctx, setup: ExecutionSetup, tasks, jobs: Sequence[EpisodeJob], results, base_mode: str, refined_mode: str) -> None:
    """Search space of the first episode and trajectories of a few episodes (their evaluation
    jobs run again, recording trajectories; seeded, so the same executions)."""
    s = ctx.scenario_settings
    figure_spec = s.get("figures") or {}
    n_show = int(figure_spec.get("n_trajectories", 3))
    shown = list(range(min(n_show, len(tasks))))
    recorded = run_parallel(setup, [j for j in jobs if j.episode in shown], ctx.executor, "figure rollouts",
                            ctx.show_progress, record_trajectory=True)
    if s.get("tasks") == "letters":
        figure = letters_figure(recorded, [tasks[e] for e in shown], (base_mode, refined_mode))
        ctx.tracker.log_figure(figure, "figures/letters_joint_space.png")
    else:
        figure = top_down_figure(recorded, (base_mode, refined_mode))
        ctx.tracker.log_figure(figure, "figures/trajectories_top_down.png")
    plt.close(figure)
    vary = figure_spec.get("search_space_parameter")
    if vary:
        by_key = {(e, m): o for e, m, o in results}
        chosen = {"greedy" if m == base_mode else "refined": dict(by_key[(0, m)].free_values) for m in (base_mode, refined_mode)}
        figure = search_space_figure(tasks[0], setup.predictors, vary, chosen)
        ctx.tracker.log_figure(figure, f"figures/search_space_{vary}.png")
        plt.close(figure)
