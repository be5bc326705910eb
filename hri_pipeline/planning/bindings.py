"""The binding spec: how symbolic plans get continuous meaning (declared in YAML, paper Sec. III).

Format (a plain mapping; ``?`` in front of parameter names is optional, but in YAML *flow*
mappings ``{?from: ...}`` the ``?`` is eaten by YAML, so use block style or leave it out)::

    defaults:                    # range of an attribute no rule binds or constrains
      phi: [-pi, pi]
    actions:                     # PDDL action -> skill parameters fed by each PDDL parameter
      approachball:
        skill: approach_ball     # optional; default: the skill with the same normalised name
        parameters:
          ?from: {x: x, y: y, phi: phi, v: v}        # attribute of the object -> skill parameter
          ?to:   {x: x_g, y: y_g, phi: phi_g, v: v_g}
        context:                 # optional: skill parameters bound to belief expressions in
          ball_x: ball.x         #   every step of the action (what it must know of the world)
    bind:                        # predicate holding in the initial state (link from step 0)
      robot:                     #   -> attributes of an argument := belief expressions
        ?p: {x: robot.x, y: robot.y, phi: robot.phi, v: robot.v}
    constrain:                   # predicate on any causal link -> attribute ranges
      atball:
        ?p: {v: [0, 0.3], phi: [-pi, pi]}
    ignore: [handempty]          # predicates whose links carry no continuous meaning

Values are expressions: numbers, ``pi``, belief fields (``robot.x``), ``+ - * /`` and
parentheses; ``{t}`` is replaced by the object the predicate parameter ``?t`` names, so
``"{t}.x - 0.5"`` reads ``table_a.x - 0.5`` for ``(near base_a table_a)``.
"""

from __future__ import annotations

import ast
import math
import operator
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from hri_pipeline.planning.errors import BindingSpecError, MissingBeliefFieldError

_FIELD = re.compile(r"[A-Za-z_]\w*(?:-[A-Za-z_]\w*)*(?:\.[A-Za-z_]\w*(?:-[A-Za-z_]\w*)*)+")
_TEMPLATE = re.compile(r"\{\??([A-Za-z_][\w-]*)\}")
_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}


@dataclass(frozen=True)
class Expr:
    """A small arithmetic expression over belief fields, with ``{param}`` templates."""

    text: str

    def __post_init__(self) -> None:
        if not isinstance(self.text, str) or not self.text.strip():
            raise BindingSpecError(f"empty expression {self.text!r}")
        probe = _TEMPLATE.sub(lambda m: f"x_{m.group(1).replace('-', '_')}", self.text)
        self._tree(probe)  # syntax check now, evaluation later

    @staticmethod
    def _tree(text: str) -> tuple[ast.expr, dict[str, str]]:
        aliases: dict[str, str] = {}  # field -> python name

        def alias(m: re.Match) -> str:
            return aliases.setdefault(m.group(0), f"__f{len(aliases)}")

        try:
            tree = ast.parse(_FIELD.sub(alias, text), mode="eval").body
        except SyntaxError as exc:
            raise BindingSpecError(f"bad expression {text!r}: {exc.msg}") from None
        fields = {name: field for field, name in aliases.items()}
        for node in ast.walk(tree):
            ok = isinstance(node, (ast.BinOp, ast.UnaryOp, ast.Constant, ast.Name, ast.Load, *_OPS, ast.USub, ast.UAdd))
            if not ok or (isinstance(node, ast.Constant) and not isinstance(node.value, (int, float))):
                raise BindingSpecError(f"bad expression {text!r}: only numbers, pi, fields and + - * /")
            if isinstance(node, ast.Name) and node.id != "pi" and node.id not in fields:
                raise BindingSpecError(f"bad expression {text!r}: {node.id!r} is not a belief field (a.b)")
        return tree, fields

    def fields(self, objects: Mapping[str, str]) -> tuple[str, ...]:
        """The belief fields the expression reads, templates filled from ``objects``."""
        return tuple(self._tree(self.fill(objects))[1].values())

    def fill(self, objects: Mapping[str, str]) -> str:
        def sub(m: re.Match) -> str:
            if m.group(1) not in objects:
                raise BindingSpecError(f"expression {self.text!r}: no predicate parameter ?{m.group(1)}")
            return objects[m.group(1)]

        return _TEMPLATE.sub(sub, self.text)

    def evaluate(self, objects: Mapping[str, str], belief: Mapping[str, float], context: str) -> float:
        """The value for one predicate instance (``objects``: parameter -> object) and belief."""
        tree, fields = self._tree(self.fill(objects))

        def ev(node: ast.expr) -> float:
            if isinstance(node, ast.Constant):
                return float(node.value)
            if isinstance(node, ast.Name):
                if node.id == "pi":
                    return math.pi
                field = fields[node.id]
                value = belief.get(field)
                if value is None or not math.isfinite(float(value)):
                    raise MissingBeliefFieldError(field, context, tuple(belief))
                return float(value)
            if isinstance(node, ast.UnaryOp):
                return -ev(node.operand) if isinstance(node.op, ast.USub) else ev(node.operand)
            return _OPS[type(node.op)](ev(node.left), ev(node.right))

        return ev(tree)

    def __str__(self) -> str:
        return self.text


def _expr(value: Any, where: str) -> Expr:
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise BindingSpecError(f"{where}: expected a number or expression, got {value!r}")
    return Expr(str(value))


@dataclass(frozen=True)
class Range:
    """``[low, high]`` as two expressions."""

    low: Expr
    high: Expr

    @classmethod
    def parse(cls, value: Any, where: str) -> "Range":
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            raise BindingSpecError(f"{where}: a range is [low, high], got {value!r}")
        return cls(_expr(value[0], where), _expr(value[1], where))


@dataclass(frozen=True)
class ActionBinding:
    """Which skill a PDDL action runs, which skill parameters each PDDL parameter feeds, and
    which are bound to belief expressions in every step (``context``: e.g. the positions of the
    tables a drive must go around)."""

    action: str
    skill: str | None
    parameters: tuple[tuple[str, tuple[tuple[str, str], ...]], ...]  # pddl param -> (attr, skill param)
    context: tuple[tuple[str, Expr], ...] = ()  # skill param -> belief expression

    def __post_init__(self) -> None:
        seen: dict[str, str] = {}
        feeds = [(sp, f"?{param}.{attr}") for param, attrs in self.parameters for attr, sp in attrs]
        for skill_param, source in feeds + [(sp, f"context {expr}") for sp, expr in self.context]:
            if skill_param in seen:
                raise BindingSpecError(
                    f"action {self.action}: skill parameter {skill_param!r} fed by both {seen[skill_param]} and {source}"
                )
            seen[skill_param] = source

    def source_of(self, skill_param: str) -> tuple[str, str] | None:
        """``(pddl parameter, attribute)`` feeding ``skill_param``, or ``None``."""
        for param, attrs in self.parameters:
            for attr, sp in attrs:
                if sp == skill_param:
                    return param, attr
        return None

    def context_of(self, skill_param: str) -> Expr | None:
        """The belief expression bound to ``skill_param`` by ``context``, or ``None``."""
        return dict(self.context).get(skill_param)

    @property
    def skill_parameters(self) -> tuple[str, ...]:
        return tuple(sp for _, attrs in self.parameters for _, sp in attrs) + tuple(sp for sp, _ in self.context)


@dataclass(frozen=True)
class PredicateRule:
    """Attributes of one predicate argument: bound to expressions or constrained to ranges."""

    predicate: str
    argument: str  # predicate parameter name, without '?'
    attribute: str
    value: Expr | Range

    @property
    def binds(self) -> bool:
        return isinstance(self.value, Expr)

    def describe(self) -> str:
        kind = "=" if self.binds else "in"
        shown = self.value if self.binds else f"[{self.value.low}, {self.value.high}]"
        return f"({self.predicate} ?{self.argument}).{self.attribute} {kind} {shown}"


@dataclass(frozen=True)
class BindingSpec:
    """A parsed binding spec; see the module docstring for the YAML format."""

    defaults: tuple[tuple[str, Range], ...] = ()
    actions: tuple[ActionBinding, ...] = ()
    bind: tuple[PredicateRule, ...] = ()
    constrain: tuple[PredicateRule, ...] = ()
    ignore: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        names = [a.action for a in self.actions]
        if len(set(names)) != len(names):
            raise BindingSpecError(f"actions bound twice: {sorted({n for n in names if names.count(n) > 1})}")
        if any(not r.binds for r in self.bind) or any(r.binds for r in self.constrain):
            raise BindingSpecError("bind rules take values, constrain rules take [low, high] ranges")

    def action(self, name: str) -> ActionBinding | None:
        for a in self.actions:
            if a.action == name:
                return a
        return None

    def default(self, attribute: str) -> Range | None:
        return dict(self.defaults).get(attribute)

    def rules(self, predicate: str) -> tuple[tuple[PredicateRule, ...], tuple[PredicateRule, ...]]:
        """``(bind rules, constrain rules)`` of a predicate."""
        return (
            tuple(r for r in self.bind if r.predicate == predicate),
            tuple(r for r in self.constrain if r.predicate == predicate),
        )

    def covers(self, predicate: str) -> bool:
        """Whether the spec says anything (rules or ``ignore``) about ``predicate``."""
        return predicate in self.ignore or any(r.predicate == predicate for r in self.bind + self.constrain)


def _mapping(value: Any, where: str) -> Mapping:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise BindingSpecError(f"{where}: expected a mapping, got {type(value).__name__}")
    return value


def _param(name: Any, where: str) -> str:
    if not isinstance(name, str) or not name.lstrip("?"):
        raise BindingSpecError(f"{where}: bad parameter name {name!r}")
    return name.lstrip("?")


def _rules(section: Mapping, kind: str) -> tuple[PredicateRule, ...]:
    rules = []
    for pred, args in _mapping(section, kind).items():
        for arg, attrs in _mapping(args, f"{kind}.{pred}").items():
            where = f"{kind}.{pred}.{arg}"
            for attr, value in _mapping(attrs, where).items():
                parsed = _expr(value, f"{where}.{attr}") if kind == "bind" else Range.parse(value, f"{where}.{attr}")
                rules.append(PredicateRule(str(pred), _param(arg, where), str(attr), parsed))
    return tuple(rules)


def parse_bindings(spec: Mapping[str, Any]) -> BindingSpec:
    """Build a ``BindingSpec`` from a plain mapping (e.g. loaded YAML); ``BindingSpecError`` if bad."""
    spec = _mapping(spec, "binding spec")
    unknown = set(spec) - {"defaults", "actions", "bind", "constrain", "ignore"}
    if unknown:
        raise BindingSpecError(f"binding spec: unknown sections {sorted(unknown)}")
    defaults = tuple(
        (str(attr), Range.parse(rng, f"defaults.{attr}")) for attr, rng in _mapping(spec.get("defaults"), "defaults").items()
    )
    actions = []
    for name, body in _mapping(spec.get("actions"), "actions").items():
        body = _mapping(body, f"actions.{name}")
        extra = set(body) - {"skill", "parameters", "context"}
        if extra:
            raise BindingSpecError(f"actions.{name}: unknown keys {sorted(extra)}")
        params = tuple(
            (
                _param(p, f"actions.{name}"),
                tuple((str(a), str(sp)) for a, sp in _mapping(attrs, f"actions.{name}.{p}").items()),
            )
            for p, attrs in _mapping(body.get("parameters"), f"actions.{name}.parameters").items()
        )
        context = tuple(
            (str(sp), _expr(value, f"actions.{name}.context.{sp}"))
            for sp, value in _mapping(body.get("context"), f"actions.{name}.context").items()
        )
        skill = body.get("skill")
        if skill is not None and not isinstance(skill, str):
            raise BindingSpecError(f"actions.{name}.skill must be a string")
        actions.append(ActionBinding(str(name), skill, params, context))
    ignore = spec.get("ignore") or []
    if not isinstance(ignore, (list, tuple)):
        raise BindingSpecError("ignore must be a list of predicate names")
    return BindingSpec(
        defaults, tuple(actions), _rules(spec.get("bind"), "bind"), _rules(spec.get("constrain"), "constrain"),
        frozenset(map(str, ignore)),
    )


def load_bindings(path: str | Path) -> BindingSpec:
    """Read a binding spec from a YAML file."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise BindingSpecError(f"{path}: cannot load binding spec: {exc}") from exc
    try:
        return parse_bindings(data)
    except BindingSpecError as exc:
        raise BindingSpecError(f"{path}: {exc}") from exc
