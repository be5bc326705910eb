"""The scenario file as one typed structure: what a scenario may say, checked before any work.

Four kinds of scenario exist:

- ``action_models``: learn the robot's action models and report the paper's Table I;
- ``active_learning``: learning curves of random and active experience collection;
- ``execution``: execute a task (a PDDL problem, one action's random episodes, or letters) in
  two or more named *execution modes* on the same episodes and compare them (Table III,
  Sec. V). A mode says how free parameters are chosen, whether subgoal assertion is on (and
  with which subgoal spec), and how failure models count;
- ``report``: run (or reuse) other scenarios for several seeds and report their figures
  over the seeds beside the paper's (``pipeline/report``).

``load_scenario(mapping)`` reads a composed ``scenario`` node (plain values); a misspelt or
unknown key, a value of the wrong type or out of its range is a ``ConfigError`` naming it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal, Mapping

from hri_pipeline.pipeline.assertion import SubgoalSpec
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.settings import NON_NEGATIVE, POSITIVE, PROBABILITY, Interval, bounded, load

DEFAULT_EPISODES = 100
OBJECTIVE_CRITERIA = ("duration_s", "energy_j")
"""What refinement can minimise: the predicted duration and the predicted energy of the drives."""
DURATION_ONLY = {"duration_s": 1.0}
ON_POLICY_FIRST_EPISODE = 10**9
"""The first episode id of on-policy training rounds (``on_policy``): evaluations stay below it."""
ROUND_SPAN = 10**6
"""Episode ids per on-policy round."""


def check_objective(where: str, weights: Mapping[str, float]) -> None:
    unknown = sorted(set(weights) - set(OBJECTIVE_CRITERIA))
    if unknown:
        raise ValueError(f"{where} names unknown criteria {unknown}; known: {list(OBJECTIVE_CRITERIA)}")
    if not any(w > 0 for w in weights.values()):
        raise ValueError(f"{where} needs a positive weight, got {dict(weights)}")


@dataclass(frozen=True)
class PaperRow:
    """The paper's Table I row of one action, printed beside ours."""

    n: int
    mean_s: float
    mae_s: float
    relative_mae_pct: float


@dataclass(frozen=True)
class ActionModelsScenario:
    """Learn (or reuse) the robot's duration models (and failure models); report Table I."""

    name: str
    kind: Literal["action_models"]
    stages: tuple[str, ...]
    robots: tuple[str, ...] | None = None
    """The robots this scenario runs on (None: any)."""
    actions: tuple[str, ...] | None = None
    """The actions to learn (None: every action of the robot that has a duration model)."""
    failure_models: bool = True
    paper: Mapping[str, Mapping[str, PaperRow]] = field(default_factory=dict)
    """robot -> action -> the paper's Table I row."""


@dataclass(frozen=True)
class ActiveLearningScenario:
    """Learning curves of random and active collection of the same actions, each on the
    action's random test split; the n at which each reaches the paper's relative MAE."""

    name: str
    kind: Literal["active_learning"]
    stages: tuple[str, ...]
    robots: tuple[str, ...] | None = None
    actions: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    """robot -> the actions to compare (a robot not named here: its actions with a ``paper`` row)."""
    episodes: int | None = bounded(Interval(1), None)
    """Training episodes collected per strategy (None: the action's ``n_train``)."""
    curve_step: int = bounded(Interval(1), 25)
    """The learning curves are scored at n = curve_step, 2 curve_step, ..."""
    paper: Mapping[str, Mapping[str, PaperRow]] = field(default_factory=dict)
    """robot -> action -> the paper's Table I row, whose relative MAE is the target."""


@dataclass(frozen=True)
class PddlFiles:
    domain: str
    problem: str
    bindings: str


@dataclass(frozen=True)
class LetterSpace:
    """Where the unit-square letters are drawn: ``pen`` (on the table, by inverse kinematics)
    or ``joint`` (a box in joint space)."""

    kind: Literal["pen", "joint"]
    box: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    link_lengths_m: tuple[float, float] = (0.35, 0.30)
    origin_m: tuple[float, float] = (0.32, -0.12)
    size_m: float = bounded(POSITIVE, 0.24)
    elbow: Literal["up", "down"] = "up"


@dataclass(frozen=True)
class LettersTask:
    """Letters drawn by the arm: a chain of ``reach`` steps through each letter's waypoints."""

    strokes: Mapping[str, tuple[tuple[float, float], ...]]
    space: LetterSpace
    velocity_limits: tuple[float, ...] = bounded(POSITIVE)
    """The free waypoint velocities lie within +- these per joint (rad/s)."""


@dataclass(frozen=True)
class TaskSettings:
    """What is executed: exactly one of a PDDL problem (planned once, instantiated per sampled
    belief), one action's random episodes (drawn from its sampler) or letters."""

    pddl: PddlFiles | None = None
    action: str | None = None
    letters: LettersTask | None = None
    belief_sampler: Mapping[str, Any] | None = None
    """Nested per object: ``robot: {x: {low: -4, high: 4}, v: {value: 0}}``; see ``sampling``."""
    example_belief: Mapping[str, Any] | None = None
    """The belief the ``plan`` stage shows (nested like the sampler: ``robot: {x: 0.0}``)."""
    apply_belief: bool = False
    """Lay the world out from each episode's belief (else the first step's ``reset_to``)."""

    def __post_init__(self) -> None:
        given = [name for name in ("pddl", "action", "letters") if getattr(self, name) is not None]
        if len(given) != 1:
            raise ValueError(f"task needs exactly one of pddl, action or letters, got {given or 'none'}")
        if self.pddl is not None and (self.belief_sampler is None or self.example_belief is None):
            raise ValueError("task.pddl needs task.belief_sampler and task.example_belief")


def subgoal_model_key(assertion: str, skill: str) -> str:
    """The key of the predictors of ``skill``'s steps that start at a subgoal of ``assertion``."""
    return f"{skill}@{assertion}"


@dataclass(frozen=True)
class ModelSettings:
    """The duration model that predicts a skill: another action's model (``approach_ball`` is
    goto_pose towards the ball), with feature-space overrides."""

    action: str
    features: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class CheckSettings:
    """How a failure model guards a step. A point passes where the model is at least
    ``min_success_probability`` sure, also with the parameters moved by ``margins``; with
    ``laplace`` a leaf share s/n counts as (s+1)/(n+2). A mode with ``failures: priced`` adds
    (1 - p) x ``failure_cost_s`` to the refinement objective."""

    model: str
    """The action whose failure model this is (``robot.actions.<model>``)."""
    min_success_probability: float = bounded(PROBABILITY, 0.5)
    laplace: bool = False
    margins: Mapping[str, float] = bounded(NON_NEGATIVE, default_factory=dict)
    failure_cost_s: float = bounded(NON_NEGATIVE, 0.0)


@dataclass(frozen=True)
class AssertionSettings:
    """Subgoal assertion before steps of skill ``before``: when refinement finds no choice for
    such a step that passes its failure checks, a ``subgoal`` is inserted before it; when the
    leg to that subgoal has no passing choice either, up to ``leg_subgoals`` more subgoals
    (``leg_subgoal``) are inserted before the leg. A step that starts at an asserted subgoal
    must also pass ``checks_from_subgoal`` (models learned at such starts), and its duration is
    predicted by ``models_from_subgoal`` where that names its skill. ``starts``: points
    per free parameter of the guarded step (by its parameter name, e.g. ``{phi_g: 16, v_g: 4}``)
    of a grid from which a decision that asserts a subgoal is also made (``modes.Assertion``)."""

    before: str
    subgoal: SubgoalSpec
    leg_subgoal: SubgoalSpec | None = None
    leg_subgoals: int = bounded(NON_NEGATIVE, 1)
    checks_from_subgoal: Mapping[str, CheckSettings] = field(default_factory=dict)
    models_from_subgoal: Mapping[str, ModelSettings] = field(default_factory=dict)
    starts: Mapping[str, int] = bounded(Interval(1), default_factory=dict)

    def __post_init__(self) -> None:
        at_subgoals = {self.before} | ({self.subgoal.skill} if self.leg_subgoal is not None else set())
        stray = sorted(set(self.models_from_subgoal) - at_subgoals)
        if stray:
            raise ValueError(f"models_from_subgoal names {stray}: only steps of {sorted(at_subgoals)} start at a subgoal here")


@dataclass(frozen=True)
class ModeSettings:
    """An execution mode. ``parameters``: ``fixed`` (every free parameter of the task at
    ``value``, clipped into its range; asserted subgoals are still refined), ``greedy`` (each
    action optimised alone), ``refined`` (this action and the next) or ``chain`` (all
    remaining). ``assertion``: the name of an ``assertions`` entry, or None. ``failures``:
    ``hard`` (failure checks mark INVALID choices) or ``priced`` (also add (1 - p) x the
    check's ``failure_cost_s`` to the objective). ``risk_over_greedy_s``: a checked step is
    never run with a choice whose priced failure risk (s) exceeds the greedy choice's by more
    than this (None: unbounded; 0: no riskier than greedy)."""

    parameters: Literal["fixed", "greedy", "refined", "chain"]
    assertion: str | None = None
    failures: Literal["hard", "priced"] = "priced"
    value: float = 0.0
    risk_over_greedy_s: float | None = bounded(NON_NEGATIVE, None)
    objective: Mapping[str, float] | None = bounded(NON_NEGATIVE, None)
    """Weights of the criteria refinement minimises (None: the scenario's ``objective``)."""


@dataclass(frozen=True)
class OracleSettings:
    """Brute force in simulation: a grid of the task's free parameters executed on the first
    ``episodes`` episodes with ``like``'s assertion and checks; the grid point that does best
    on independent noise, executed on the episode's own, bounds what refinement could gain."""

    episodes: int = bounded(NON_NEGATIVE, 0)
    points_per_parameter: int | Mapping[str, int] = bounded(Interval(2), 5)
    """Grid points per free parameter: one number for all, or per parameter name (others: 5)."""
    selection_streams: int = bounded(Interval(1), 2)
    """Independent noise streams on which every grid point is executed to choose the best."""
    like: str = "refined"
    bootstrap_samples: int = bounded(Interval(100), 2000)
    confirm_streams: int = bounded(NON_NEGATIVE, 0)
    """Noise streams beyond the selection streams on which the oracle's choice, the baseline and
    ``like`` run again (0: none): whether the oracle's gain holds on noise it was not chosen on."""


@dataclass(frozen=True)
class OnlineSettings:
    """The robot keeps learning during the evaluation: its episodes run in blocks of
    ``block_episodes``; after each block the steps that ``modes`` executed (None: every
    compared mode) are appended to the training data of the duration model that predicts
    their skill, which is refitted (same learner and features), registered as a new version
    and used by the next block. ``online: true`` is ``online: {enabled: true}``."""

    enabled: bool = False
    block_episodes: int = bounded(Interval(1), 20)
    modes: tuple[str, ...] | None = None


@dataclass(frozen=True)
class OnPolicySettings:
    """Experience for the failure model ``model`` where the modes choose (``pipeline/on_policy``):
    ``rounds`` rounds, each running ``modes`` (None: every mode) on ``episodes`` training
    episodes of their own; every executed step of ``skill`` is a training row as it ran and is
    run ``repeats - 1`` more times with its ``perturbation`` parameters moved by normal noise of
    that standard deviation (those in ``wrap`` are angles, the others stay in the model's sampler
    range). The model is refitted after each round; the evaluation runs with the last."""

    model: str
    skill: str
    rounds: int = bounded(Interval(1), 1)
    episodes: int = bounded(Interval(1, ROUND_SPAN), 1000)
    repeats: int = bounded(Interval(1), 5)
    perturbation: Mapping[str, float] = bounded(NON_NEGATIVE, default_factory=dict)
    wrap: tuple[str, ...] = ()
    modes: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        stray = sorted(set(self.wrap) - set(self.perturbation))
        if stray:
            raise ValueError(f"wrap names {stray}, which perturbation does not move")


@dataclass(frozen=True)
class FigureSettings:
    trajectories: int = bounded(NON_NEGATIVE, 3)
    """Episodes whose executions are drawn (top-down paths, letters in joint space, subgoals)."""
    search_space_parameter: str | None = None
    """A free parameter over which Fig. 9's predicted durations are drawn (first episode)."""


@dataclass(frozen=True)
class ExecutionScenario:
    """Execute ``task`` in each of ``modes`` on the same episodes; compare every mode with
    ``baseline`` (success rates, McNemar, paired and all-episodes improvements)."""

    name: str
    kind: Literal["execution"]
    stages: tuple[str, ...]
    task: TaskSettings
    modes: Mapping[str, ModeSettings]
    baseline: str
    retry_penalty_s: float = bounded(POSITIVE)
    """What a failed episode costs on top of its time until failure (a retry), so that in the
    all-episodes figure no mode looks faster by failing."""
    robots: tuple[str, ...] | None = None
    episodes: int | None = bounded(Interval(1), None)
    """Episodes of a pddl or action task (default 100); a letters task has one per letter."""
    first_episode: int = bounded(NON_NEGATIVE, 0)
    models: Mapping[str, ModelSettings] = field(default_factory=dict)
    checks: Mapping[str, CheckSettings] = field(default_factory=dict)
    """Skill -> the failure check of its steps."""
    assertions: Mapping[str, AssertionSettings] = field(default_factory=dict)
    optimizer_settings: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    """Optimizer name -> constructor arguments applied when the run uses that optimizer."""
    oracle: OracleSettings = field(default_factory=OracleSettings)
    figures: FigureSettings = field(default_factory=FigureSettings)
    paper: Mapping[str, Any] = field(default_factory=dict)
    """The paper's figures for this evaluation, printed beside ours."""
    objective: Mapping[str, float] = bounded(NON_NEGATIVE, default_factory=lambda: dict(DURATION_ONLY))
    """Weights of the criteria refinement minimises, e.g. ``{duration_s: 1.0, energy_j: 0.05}``
    (seconds plus 0.05 s per joule), for every mode without an objective of its own."""
    online: OnlineSettings | bool = field(default_factory=OnlineSettings)
    """Refit the duration models after every block of episodes (``OnlineSettings``); a bool
    is read as ``{enabled: <bool>}``, so ``+scenario.online=true`` switches it on."""
    on_policy: OnPolicySettings | None = None
    """Refit a failure model on rounds of training episodes run in the modes (``OnPolicySettings``)."""

    def __post_init__(self) -> None:
        if isinstance(self.online, bool):
            object.__setattr__(self, "online", OnlineSettings(enabled=self.online))
        unknown = sorted(set(self.online.modes or ()) - set(self.modes))
        if unknown:
            raise ValueError(f"online.modes names {unknown}, not modes of the scenario {list(self.modes)}")
        check_objective("objective", self.objective)
        for name, mode in self.modes.items():
            if mode.objective is not None:
                check_objective(f"modes.{name}.objective", mode.objective)
        if len(self.modes) < 2:
            raise ValueError(f"modes: at least two execution modes are compared, got {list(self.modes)}")
        if self.baseline not in self.modes:
            raise ValueError(f"baseline {self.baseline!r} is not one of the modes {list(self.modes)}")
        for name, mode in self.modes.items():
            if mode.assertion is not None and mode.assertion not in self.assertions:
                raise ValueError(f"modes.{name}.assertion {mode.assertion!r} is not one of the assertions {list(self.assertions)}")
        if self.oracle.episodes and self.oracle.like not in self.modes:
            raise ValueError(f"oracle.like {self.oracle.like!r} is not one of the modes {list(self.modes)}")
        if self.on_policy is not None:
            unknown = sorted(set(self.on_policy.modes or ()) - set(self.modes))
            if unknown:
                raise ValueError(f"on_policy.modes names {unknown}, not modes of the scenario {list(self.modes)}")
            if self.task.letters is not None:
                raise ValueError("on_policy: a letters task has no training episodes to run")
        if self.first_episode + self.n_episodes > ON_POLICY_FIRST_EPISODE:
            raise ValueError(f"first_episode + episodes must stay <= {ON_POLICY_FIRST_EPISODE} (on-policy training episodes start there)")
        if self.task.letters is not None and (self.task.apply_belief or self.episodes is not None or self.first_episode):
            raise ValueError("a letters task has one episode per letter: episodes, first_episode and task.apply_belief do not apply")

    @property
    def n_episodes(self) -> int:
        return self.episodes if self.episodes is not None else DEFAULT_EPISODES

    @property
    def online_settings(self) -> OnlineSettings:
        """``online``, typed (``__post_init__`` has read a bool as ``{enabled: <bool>}``)."""
        assert isinstance(self.online, OnlineSettings)
        return self.online

    def subgoal_models(self) -> dict[str, ModelSettings]:
        """The predictors of steps that start at an asserted subgoal (``models_from_subgoal``),
        by their key (``subgoal_model_key``)."""
        return {subgoal_model_key(name, skill): entry for name, a in self.assertions.items()
                for skill, entry in a.models_from_subgoal.items()}

    def mode_objective(self, mode: str) -> dict[str, float]:
        """The criteria weights of ``mode`` (its own, else the scenario's), zero weights dropped."""
        weights = self.modes[mode].objective
        return {k: float(w) for k, w in (self.objective if weights is None else weights).items() if w > 0}


@dataclass(frozen=True)
class ReportEvaluation:
    """One scenario run once per report seed: ``python -m hri_pipeline robot=<robot>
    scenario=<scenario> seed=<seed> <overrides...>``."""

    robot: str
    scenario: str
    overrides: tuple[str, ...] = ()


@dataclass(frozen=True)
class ReportDivisor:
    """The metric of another evaluation's run of the same seed that a row is divided by."""

    evaluation: str
    metric: str


@dataclass(frozen=True)
class ReportRow:
    """One figure of the report: ``metric`` (an MLflow metric of the evaluation's run) x
    ``scale`` per seed, beside the paper's figure (``paper``: a number, or the name of a param
    of the run such as ``scenario.paper.improvement_pct``). ``better`` says which side of the
    paper's figure meets it; ``n`` and ``p`` name what is shown as the row's n and p."""

    table: str
    label: str
    evaluation: str
    metric: str
    scale: float = 1.0
    unit: str = ""
    paper: float | str | None = None
    better: Literal["higher", "lower", "none"] = "higher"
    """``none``: the paper's figure is shown for comparison, not as a target."""
    n: str | None = None
    """A metric or a param of the run (e.g. ``robot.actions.goto_pose.n_train``)."""
    p: str | None = None
    divide_by: ReportDivisor | None = None
    """Show the metric relative to another evaluation's (e.g. the real-robot proxy's MAE over
    the simulated Pioneer's)."""


@dataclass(frozen=True)
class ReportFigure:
    """A figure of the paper, taken from the first seed's run of ``evaluation`` (or one of its
    nested runs): the artifact ``artifact``."""

    label: str
    evaluation: str
    artifact: str


@dataclass(frozen=True)
class ReportSettings:
    seeds: tuple[int, ...] = bounded(NON_NEGATIVE, (0, 1, 2))
    output_dir: str = "report"
    """Where report.md and its figures are written (also logged as the report run's artifacts)."""
    readme: str | None = None
    """A Markdown file whose section between the report markers is replaced by the report's table."""

    def __post_init__(self) -> None:
        if not self.seeds or len(set(self.seeds)) != len(self.seeds):
            raise ValueError(f"report.seeds must list distinct seeds, got {list(self.seeds)}")


@dataclass(frozen=True)
class ReportScenario:
    """Run every ``evaluations`` entry for every seed of ``report`` (reusing a finished run of
    the same configuration and code), then report ``rows`` and ``figures``."""

    name: str
    kind: Literal["report"]
    stages: tuple[str, ...]
    evaluations: Mapping[str, ReportEvaluation]
    rows: tuple[ReportRow, ...]
    report: ReportSettings = field(default_factory=ReportSettings)
    figures: tuple[ReportFigure, ...] = ()
    robots: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        named = [(f"rows[{i}]", r.evaluation) for i, r in enumerate(self.rows)]
        named += [(f"rows[{i}].divide_by", r.divide_by.evaluation) for i, r in enumerate(self.rows) if r.divide_by]
        named += [(f"figures[{i}]", f.evaluation) for i, f in enumerate(self.figures)]
        for where, evaluation in named:
            if evaluation not in self.evaluations:
                raise ValueError(f"{where}.evaluation {evaluation!r} is not one of the evaluations {list(self.evaluations)}")


SCENARIO_KINDS: dict[str, type] = {
    "action_models": ActionModelsScenario,
    "active_learning": ActiveLearningScenario,
    "execution": ExecutionScenario,
    "report": ReportScenario,
}

Scenario = ActionModelsScenario | ActiveLearningScenario | ExecutionScenario | ReportScenario


def load_scenario(data: Mapping[str, Any]) -> Scenario:
    """The typed scenario of a composed ``scenario`` node."""
    kind = data.get("kind") if isinstance(data, Mapping) else None
    if kind not in SCENARIO_KINDS:
        raise ConfigError(f"scenario.kind={kind!r} is unknown; known kinds: {sorted(SCENARIO_KINDS)}")
    return load(SCENARIO_KINDS[kind], data, "scenario")
