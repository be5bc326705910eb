"""Text rules for a FlatTree: one ``IF ... THEN target = linear model  [n=..]`` line per leaf."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ._flat_tree import FlatTree


def _num(value: float, precision: int) -> str:
    text = f"{value:.{precision}f}"
    return "0" if float(text) == 0.0 else text


def format_linear(coef: np.ndarray, intercept: float, names: Sequence[str], precision: int) -> str:
    """``0.91*dist + 0.43*angle_at - 0.02*v + 1.20``; terms that round to 0 are left out."""
    parts: list[str] = []
    for c, name in zip(coef, names):
        magnitude = _num(abs(float(c)), precision)
        if magnitude == "0":
            continue
        sign = "-" if c < 0 else "+"
        parts.append(f"{sign if parts or c < 0 else ''}{' ' if parts else ''}{magnitude}*{name}")
    b = float(intercept)
    if not parts:
        return _num(b, precision)
    if _num(abs(b), precision) != "0":
        parts.append(f"{'-' if b < 0 else '+'} {_num(abs(b), precision)}")
    return " ".join(parts)


def path_conditions(tree: FlatTree, leaf: int, names: Sequence[str], precision: int) -> list[str]:
    """The root-to-leaf tests, merged per feature to the tightest bounds."""
    lower: dict[int, float] = {}
    upper: dict[int, float] = {}
    seen: list[int] = []
    for node, went_left in tree.path(leaf):
        f, t = int(tree.feature[node]), float(tree.threshold[node])
        if f not in seen:
            seen.append(f)
        if went_left:
            upper[f] = min(upper.get(f, np.inf), t)
        else:
            lower[f] = max(lower.get(f, -np.inf), t)
    conditions: list[str] = []
    for f in seen:
        if f in lower:
            conditions.append(f"{names[f]} > {_num(lower[f], precision)}")
        if f in upper:
            conditions.append(f"{names[f]} <= {_num(upper[f], precision)}")
    return conditions


def tree_rules(tree: FlatTree, names: Sequence[str], target_name: str, precision: int) -> str:
    """One rule per leaf, in depth-first order."""
    lines = []
    for leaf in tree.leaves():
        conditions = path_conditions(tree, int(leaf), names, precision)
        model = format_linear(tree.coef[leaf], tree.intercept[leaf], names, precision)
        lhs = " AND ".join(conditions) if conditions else "TRUE"
        lines.append(f"IF {lhs} THEN {target_name} = {model}  [n={int(tree.n_samples[leaf])}]")
    return "\n".join(lines)
