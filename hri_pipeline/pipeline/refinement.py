"""Subgoal refinement (paper Sec. IV): choose free action parameters by minimising the summed
predicted duration of the action chain.

A ``ChainObjective`` is vectorised over candidate vectors of the plan's free parameters: each
step's parameters come from the instantiated plan (bound values, shared free parameters), the
step that is about to run may have its start overridden by the observed state, and each
selected step's duration model predicts its cost. A validity check per step (a failure model)
turns points into INVALID (``inf``), the paper's mechanism for subgoal assertion.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from hri_pipeline.optimization import Bounds, OptimizeResult
from hri_pipeline.planning import InstantiatedPlan

Predictor = Callable[[Mapping[str, np.ndarray]], np.ndarray]
"""Parameter columns -> predicted duration per row (a TrainedModel's ``predict``). Row-wise:
a row's prediction does not depend on the other rows (the objective asks about the rows of
all steps of one skill in one call)."""

Validity = Callable[[Mapping[str, np.ndarray]], np.ndarray]
"""Parameter columns -> boolean mask, True where the step is predicted to succeed. A validity
may offer ``relaxed() -> Validity | None``: a weaker check for when no point passes this one,
and ``assess(columns) -> (mask, seconds)``: the mask and the expected time a failure costs
(its probability times its price), which the objective adds to the predicted durations.
Row-wise, as a ``Predictor``."""

WINDOWS = ("greedy", "refined", "chain")


def window(mode: str, step: int, inserted: Sequence[bool]) -> tuple[int, ...]:
    """The steps whose predicted durations are summed when optimising at ``step``: greedy =
    the current action only, refined = current and next, chain = all remaining. ``inserted``
    marks the plan's asserted subgoal legs: a leg belongs to the action it serves, so greedy
    at a leg also sums the action after it, and refined the action after that."""
    n_steps = len(inserted)
    if mode not in WINDOWS:
        raise ValueError(f"refinement mode must be one of {WINDOWS}, got {mode!r}")
    actions = [k for k in range(step, n_steps) if not inserted[k]]
    wanted = {"greedy": 1, "refined": 2, "chain": len(actions)}[mode]
    last = actions[wanted - 1] if len(actions) >= wanted and wanted > 0 else n_steps - 1
    return tuple(range(step, last + 1))


def checks_by_skill(plan: InstantiatedPlan, validity: Mapping[str, Validity]) -> tuple[Validity | None, ...]:
    """Each step's failure check: the one of its skill, if any."""
    return tuple(validity.get(step.skill) for step in plan.steps)


def assessed(check: Validity, columns: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """A check's mask and the seconds its failures are expected to cost (0 if it prices none)."""
    if hasattr(check, "assess"):
        passed, cost_s = check.assess(columns)
    else:
        passed = check(columns)
        cost_s = np.zeros(len(passed))
    return np.asarray(passed, dtype=bool), np.asarray(cost_s, dtype=float)


@dataclass(frozen=True)
class ChainObjective:
    """Summed predicted duration of ``steps`` of ``plan`` for (n, d) free-parameter arrays."""

    plan: InstantiatedPlan
    predictors: Mapping[str, Predictor]
    steps: tuple[int, ...]
    start_overrides: Mapping[int, Mapping[str, float]] = field(default_factory=dict)
    checks: tuple[Validity | None, ...] = ()
    """The failure check of each plan step (None: unchecked); empty: no step is checked."""
    constrained_steps: tuple[int, ...] = ()
    """Steps whose failure models must accept the point although their durations are not
    summed (greedy mode still may not pick a stand pose from which the next step fails)."""

    check_order: CheckOrder = field(init=False, repr=False, compare=False)
    """Which check runs first (learned from this objective's calls; see ``CheckOrder``)."""

    def __post_init__(self) -> None:
        missing = sorted({self.plan.steps[k].predicted_by for k in self.steps} - set(self.predictors))
        if missing:
            raise KeyError(f"no duration model for skills {missing} of the plan")
        if self.checks and len(self.checks) != len(self.plan.steps):
            raise ValueError(f"{len(self.checks)} failure checks for a plan of {len(self.plan.steps)} steps")
        object.__setattr__(self, "check_order", CheckOrder())

    def step_columns(self, X: np.ndarray) -> list[dict[str, np.ndarray]]:
        per_step = self.plan.parameters_for_batch(np.atleast_2d(X))
        for k, override in self.start_overrides.items():
            for name, value in override.items():
                per_step[k][name] = np.full(len(X), float(value))
        return per_step

    def assess(self, columns: list[dict[str, np.ndarray]], n: int) -> tuple[np.ndarray, np.ndarray]:
        """True where every checked step's failure model predicts success, and the expected
        seconds lost to failures (checks that price them, see ``Validity``). A check sees only
        the rows the checks before it accepted: a rejected row's risk is not summed (the
        objective is INVALID there anyway). Row-wise checks make the result independent of
        the order in which they run, so ``check_order`` runs the cheap, selective ones first."""
        ok = np.ones(n, dtype=bool)
        checked = [k for k in sorted(set(self.steps) | set(self.constrained_steps)) if self.checks and self.checks[k] is not None]
        cost_of: dict[int, np.ndarray] = {}
        for check, ks in self.check_order.arrange(_groups(checked, lambda k: self.checks[k], columns)):
            rows = np.flatnonzero(ok)
            if not len(rows):
                break
            started = time.perf_counter()
            passed, cost_s = assessed(check, _stacked([_rows(columns[k], rows, n) for k in ks]))
            for k, part in zip(ks, cost_s.reshape(len(ks), len(rows))):
                cost_of[k] = np.zeros(n)
                cost_of[k][rows] = part
            ok[rows] = passed.reshape(len(ks), len(rows)).all(axis=0)
            self.check_order.record(check, ks, len(rows), len(rows) - int(ok[rows].sum()), time.perf_counter() - started)
        risk_s = np.zeros(n)
        for k in checked:  # summed in step order, whatever the grouping
            if k in cost_of:
                risk_s += cost_of[k]
        return ok, risk_s

    def per_step(self, X: np.ndarray) -> np.ndarray:
        """(n, len(steps)) predicted durations; rows of INVALID points are ``inf``."""
        return self._evaluate(np.atleast_2d(X))[0]

    def _evaluate(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Durations and risks; the checks come first, and the duration models predict only
        the rows they accept (the others are INVALID whatever their durations)."""
        columns = self.step_columns(X)
        n = len(X)
        ok, risk_s = self.assess(columns, n)
        rows = np.flatnonzero(ok)
        out = np.full((n, len(self.steps)), np.inf)
        at = {k: j for j, k in enumerate(self.steps)}
        for predictor, ks in _groups(self.steps, lambda k: self.predictors[self.plan.steps[k].predicted_by], columns):
            if not len(rows):
                break
            predicted = np.asarray(predictor(_stacked([_rows(columns[k], rows, n) for k in ks])), dtype=float)
            if not np.all(np.isfinite(predicted)):
                raise ValueError(f"duration model of {self.plan.steps[ks[0]].predicted_by!r} predicted non-finite values")
            out[rows[:, None], [at[k] for k in ks]] = predicted.reshape(len(ks), len(rows)).T
        return out, risk_s

    def __call__(self, X: np.ndarray) -> np.ndarray:
        """Summed predicted durations plus the expected cost of failures."""
        durations, risk_s = self._evaluate(np.atleast_2d(X))
        return durations.sum(axis=1) + risk_s


@dataclass
class CheckOrder:
    """The order in which an objective's check groups run: a point is INVALID as soon as one
    check rejects it, so checks that reject many rows for little time go first (by seconds spent
    per row rejected on the calls so far: the order that minimises the expected time of
    independent tests). Groups not yet measured run first, in
    their given order; ties keep it. Timing decides only which rows a later check is asked
    about, never the result: that is the same in every order."""

    seen: dict[tuple[int, tuple[int, ...]], list[float]] = field(default_factory=dict)
    """Per group (check id, steps): rows asked about, rows rejected, seconds."""

    def arrange(self, groups: list[tuple[Any, list[int]]]) -> list[tuple[Any, list[int]]]:
        def rank(group: tuple[Any, list[int]]) -> float:
            rows, rejected, seconds = self.seen.get((id(group[0]), tuple(group[1])), (0, 0, 0.0))
            if not rows:
                return -np.inf
            return np.inf if not rejected else seconds / rejected
        return sorted(groups, key=rank)

    def record(self, check: Any, steps: Sequence[int], rows: int, rejected: int, seconds: float) -> None:
        totals = self.seen.setdefault((id(check), tuple(steps)), [0, 0, 0.0])
        totals[0] += rows
        totals[1] += rejected
        totals[2] += seconds


def _groups(steps: Sequence[int], model_of: Callable[[int], Any], columns: Sequence[Mapping[str, np.ndarray]]) -> list[tuple[Any, list[int]]]:
    """``steps`` grouped by the model (predictor or check) that evaluates them and their
    parameter names, in order of first appearance: one call per group instead of per step."""
    groups: dict[tuple[int, tuple[str, ...]], tuple[Any, list[int]]] = {}
    for k in steps:
        model = model_of(k)
        groups.setdefault((id(model), tuple(columns[k])), (model, []))[1].append(k)
    return list(groups.values())


def _rows(columns: Mapping[str, np.ndarray], rows: np.ndarray, n: int) -> Mapping[str, np.ndarray]:
    """``columns`` at ``rows`` (all ``n`` rows: as they are)."""
    return columns if len(rows) == n else {name: values[rows] for name, values in columns.items()}


def _stacked(parts: Sequence[Mapping[str, np.ndarray]]) -> Mapping[str, np.ndarray]:
    """The rows of several steps' parameter columns one after the other."""
    if len(parts) == 1:
        return parts[0]
    return {name: np.concatenate([part[name] for part in parts]) for name in parts[0]}


@dataclass(frozen=True)
class Refinement:
    """The optimiser's choice at one step of execution."""

    step: int
    steps: tuple[int, ...]
    values: np.ndarray
    predicted_s: np.ndarray
    wall_time_s: float
    result: OptimizeResult | None
    relaxations: int = 0
    """How often the failure models' checks were relaxed before a valid point was found."""

    @property
    def valid(self) -> bool:
        """Whether the chosen point passes the (possibly relaxed) failure checks; a step with
        nothing to choose is valid."""
        return self.result is None or self.result.valid


@dataclass(frozen=True)
class AllChecks:
    """Several failure checks of one step: it passes where all do; its risk is the largest any
    of them prices; relaxing it relaxes each check that can be. A check is asked only about
    the rows the checks before it accepted (a rejected row's risk is that of the checks that
    saw it: the objective is INVALID there whatever it is)."""

    checks: tuple[Validity, ...]

    def __call__(self, columns: Mapping[str, np.ndarray]) -> np.ndarray:
        return self.assess(columns)[0]

    def assess(self, columns: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        n = len(next(iter(columns.values())))
        ok, risk_s = np.ones(n, dtype=bool), np.zeros(n)
        for check in self.checks:
            rows = np.flatnonzero(ok)
            if not len(rows):
                break
            passed, cost_s = assessed(check, _rows(columns, rows, n))
            risk_s[rows] = np.maximum(risk_s[rows], cost_s)
            ok[rows] = passed
        return ok, risk_s

    def relaxed(self) -> "AllChecks | None":
        weaker = relaxed(self.checks)
        return AllChecks(tuple(c for c in weaker if c is not None)) if weaker is not None else None


def relaxed(checks: Sequence[Validity | None]) -> tuple[Validity | None, ...] | None:
    """Each check's next weaker form (see ``Validity``), or None when none can be relaxed."""
    weaker = [getattr(check, "relaxed", lambda: None)() if check is not None else None for check in checks]
    if all(w is None for w in weaker):
        return None
    return tuple(w if w is not None else c for w, c in zip(weaker, checks))


def relaxed_times(checks: Sequence[Validity | None], times: int) -> tuple[Validity | None, ...]:
    """The checks relaxed ``times`` times in a row, as ``refine_step`` relaxes them (fewer where
    none can be relaxed further)."""
    checks = tuple(checks)
    for _ in range(times):
        weaker = relaxed(checks)
        if weaker is None:
            break
        checks = weaker
    return checks


def bounds_with_fixed(plan: InstantiatedPlan, fixed: Mapping[str, float]) -> Bounds:
    """The plan's free-parameter box with already executed subgoals pinned (zero width)."""
    low, high = plan.bounds
    low, high = low.copy(), high.copy()
    for j, name in enumerate(plan.free_names):
        if name in fixed:
            low[j] = high[j] = fixed[name]
    return Bounds(low, high, plan.free_names)


def relevant_free(plan: InstantiatedPlan, steps: Sequence[int]) -> set[str]:
    return {name for k in steps for name in plan.steps[k].free.values()}


@dataclass(frozen=True)
class StepProblem:
    """What refinement optimises at one step: the objective, and the box of the wanted free
    parameters (the others held at their ``mid``)."""

    objective: ChainObjective
    bounds: Bounds
    mid: np.ndarray
    wanted: set[str]


def step_problem(
    plan: InstantiatedPlan,
    predictors: Mapping[str, Predictor],
    step: int,
    steps: tuple[int, ...],
    fixed: Mapping[str, float],
    start_override: Mapping[str, float] | None = None,
    checks: tuple[Validity | None, ...] = (),
) -> StepProblem:
    """The free parameters that matter for the window ``steps`` of ``step``, and their
    objective; other free parameters keep the midpoint of their range (they are refined when
    their own step comes), ``fixed`` ones (executed, or fixed by the mode) keep their value."""
    bounds = bounds_with_fixed(plan, fixed)
    wanted = relevant_free(plan, steps) - set(fixed)
    constrained = tuple(k for k, s in enumerate(plan.steps) if k >= step and set(s.free.values()) & wanted)
    objective = ChainObjective(plan, predictors, steps, {step: dict(start_override or {})}, tuple(checks), constrained)
    mid = (bounds.low + bounds.high) / 2.0
    low = np.where([n in wanted for n in plan.free_names], bounds.low, mid)
    high = np.where([n in wanted for n in plan.free_names], bounds.high, mid)
    return StepProblem(objective, Bounds(low, high, plan.free_names), mid, wanted)


def refine_step(
    plan: InstantiatedPlan,
    predictors: Mapping[str, Predictor],
    step: int,
    steps: tuple[int, ...],
    optimizer: Any,
    rng: np.random.Generator,
    fixed: Mapping[str, float],
    start_override: Mapping[str, float] | None = None,
    checks: tuple[Validity | None, ...] = (),
    relax: bool = True,
) -> Refinement:
    """Optimise the free parameters that matter for the window ``steps`` of ``step``
    (``step_problem``). When no candidate passes the failure checks and ``relax``, the checks
    are relaxed step by step (see ``Validity``) and the best point that passes is taken; the
    result says whether the chosen point is valid."""
    problem = step_problem(plan, predictors, step, steps, fixed, start_override, checks)
    objective = problem.objective
    if not problem.wanted:  # nothing to choose: the duration models' prediction, whatever the checks say
        unchecked = replace(objective, checks=())
        return Refinement(step, steps, problem.mid, unchecked.per_step(problem.mid[None, :])[0], 0.0, None)
    started = time.perf_counter()
    result = optimizer.minimize(objective, problem.bounds, rng)
    relaxations = 0
    while relax and not result.valid and (weaker := relaxed(objective.checks)) is not None:
        # no candidate passes the failure models: rather than run an arbitrary point, ask less
        # of them (e.g. drop the margins, then the certainty) and take the best of what passes
        objective = replace(objective, checks=weaker)
        result = optimizer.minimize(objective, problem.bounds, rng)
        relaxations += 1
    wall = time.perf_counter() - started
    values = np.asarray(result.x, dtype=float)
    return Refinement(step, steps, values, objective.per_step(values[None, :])[0], wall, result, relaxations)


RISK_ROUNDING_S = 1e-9
"""Risks this close count as equal (the same risk computed in another order)."""


def no_riskier_than_greedy(
    plan: InstantiatedPlan,
    predictors: Mapping[str, Predictor],
    step: int,
    greedy_steps: tuple[int, ...],
    optimizer: Any,
    rng: np.random.Generator,
    fixed: Mapping[str, float],
    start_override: Mapping[str, float],
    checks: tuple[Validity | None, ...],
    relax: bool,
    choice: Refinement,
    tolerance_s: float = 0.0,
) -> Refinement:
    """``choice`` (refined over a wider window) if its step's expected failure cost exceeds the
    greedy choice's (window ``greedy_steps``) by at most ``tolerance_s``, else the best choice
    over the same window that does not, else the greedy choice: refinement does not buy speed
    with a likelier failure."""
    greedy = refine_step(plan, predictors, step, greedy_steps, optimizer, rng, fixed, start_override, checks, relax)
    limit_s = risk_limit(plan, predictors, step, greedy, start_override, checks, tolerance_s)
    if limit_s is None:
        return choice
    if assessed_step(plan, predictors, step, choice.values, start_override, checks)[1] <= limit_s + RISK_ROUNDING_S:
        return replace(choice, wall_time_s=choice.wall_time_s + greedy.wall_time_s)
    capped = tuple(NoRiskierThan(c, limit_s) if k == step and c is not None else c for k, c in enumerate(checks))
    safer = refine_step(plan, predictors, step, choice.steps, optimizer, rng, fixed, start_override, capped, relax=False)
    pick = safer if safer.valid else greedy
    return replace(pick, wall_time_s=choice.wall_time_s + greedy.wall_time_s + safer.wall_time_s,
                   relaxations=max(choice.relaxations, pick.relaxations))


def risk_limit(plan: InstantiatedPlan, predictors: Mapping[str, Predictor], step: int, greedy: Refinement,
               start_override: Mapping[str, float] | None, checks: tuple[Validity | None, ...],
               tolerance_s: float) -> float | None:
    """The most expected failure cost a choice of ``step`` may have under ``risk_over_greedy_s
    = tolerance_s``: that of ``greedy``'s choice plus the tolerance (None when greedy found no
    valid choice, and nothing is bounded)."""
    if not greedy.valid:
        return None
    return assessed_step(plan, predictors, step, greedy.values, start_override or {}, checks)[1] + tolerance_s


def assessed_step(plan: InstantiatedPlan, predictors: Mapping[str, Predictor], step: int, values: np.ndarray,
                  start_override: Mapping[str, float], checks: tuple[Validity | None, ...]) -> tuple[bool, float]:
    """Whether the step's failure check accepts ``values`` from the observed start, and the
    seconds its failure is expected to cost there (True, 0 for a step without a check)."""
    check = checks[step] if checks else None
    if check is None:
        return True, 0.0
    columns = ChainObjective(plan, predictors, (), {step: dict(start_override)}).step_columns(values[None, :])[step]
    passed, cost_s = assessed(check, columns)
    return bool(passed[0]), float(cost_s[0])


def passes(plan: InstantiatedPlan, predictors: Mapping[str, Predictor], step: int, values: np.ndarray,
           start_override: Mapping[str, float], checks: tuple[Validity | None, ...]) -> bool:
    """Whether the step's failure check accepts ``values`` from the observed start (a step with
    nothing left to choose that is predicted to fail is one to assert a subgoal before)."""
    return assessed_step(plan, predictors, step, values, start_override, checks)[0]


@dataclass(frozen=True)
class NoRiskierThan:
    """A check that also rejects the rows whose expected failure cost exceeds ``limit_s`` (a
    refined choice may be no riskier than the greedy one); it is not relaxed."""

    check: Validity
    limit_s: float

    def __call__(self, columns: Mapping[str, np.ndarray]) -> np.ndarray:
        return self.assess(columns)[0]

    def assess(self, columns: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        passed, cost_s = assessed(self.check, columns)
        return passed & (cost_s <= self.limit_s + RISK_ROUNDING_S), cost_s
