"""Check a composed configuration before any work starts.

Each rule names a config path (``*`` matches one level), the type it must have and its
allowed range; a violation raises ``ConfigError`` naming the path and the value. The
scenario's settings are checked by their typed structure instead (``scenario_settings``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
import re
from typing import Any, Iterator, Mapping

from omegaconf import DictConfig, OmegaConf

from hri_pipeline.pipeline.active_collection import STRATEGIES
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.reuse import REUSE_POLICIES


@dataclass(frozen=True)
class Rule:
    pattern: str
    kind: type
    minimum: float | None = None
    exclusive_minimum: bool = False
    choices: tuple[str, ...] | None = None

    def matches(self, path: str) -> bool:
        regex = "^" + re.escape(self.pattern).replace(r"\*", "[^.]*") + "$"
        return re.match(regex, path) is not None

    def check(self, path: str, value: Any) -> None:
        if self.choices is not None and value not in self.choices:
            raise ConfigError(f"{path} must be one of {list(self.choices)}, got {value!r}")
        if self.kind is int and (isinstance(value, bool) or not isinstance(value, int)):
            raise ConfigError(f"{path} must be an integer, got {value!r}")
        if self.kind is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigError(f"{path} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ConfigError(f"{path} must be finite, got {value!r}")
        if self.minimum is not None:
            too_small = value <= self.minimum if self.exclusive_minimum else value < self.minimum
            if too_small:
                relation = ">" if self.exclusive_minimum else ">="
                raise ConfigError(f"{path} must be {relation} {self.minimum}, got {value!r}")


RULES = (
    Rule("seed", int, 0),
    Rule("workers", int, 1),
    Rule("executor.workers", int, 1),
    Rule("executor.num_cpus", int, 1),
    Rule("executor.max_retries", int, 0),
    Rule("collection.chunk_size", int, 1),
    Rule("collection.batch_episodes", int, 1),
    Rule("collection.patience", int, 1),
    Rule("collection.tolerance", float, 0, exclusive_minimum=True),
    Rule("collection.reuse", str, choices=REUSE_POLICIES),
    Rule("collection.strategy", str, choices=STRATEGIES),
    Rule("robot.actions.*.n_train", int, 1),
    Rule("robot.actions.*.n_test", int, 1),
    Rule("robot.world.*_mps", float, 0, exclusive_minimum=True),
    Rule("robot.world.*_mps2", float, 0, exclusive_minimum=True),
    Rule("robot.world.*_radps", float, 0, exclusive_minimum=True),
    Rule("robot.world.*_radps2", float, 0, exclusive_minimum=True),
    Rule("robot.world.*_hz", float, 0, exclusive_minimum=True),
    Rule("robot.world.*_radps.*", float, 0, exclusive_minimum=True),
    Rule("robot.world.*_radps2.*", float, 0, exclusive_minimum=True),
    Rule("robot.actions.*.skill.timeout_s", float, 0, exclusive_minimum=True),
)
"""The scenario's own settings are checked by their typed structure (``scenario_settings``)."""


def _leaves(node: Any, prefix: str = "") -> Iterator[tuple[str, Any]]:
    if isinstance(node, Mapping):
        for key, value in node.items():
            yield from _leaves(value, f"{prefix}.{key}" if prefix else str(key))
    else:
        yield prefix, node


def check_config(cfg: DictConfig) -> None:
    """Raise ``ConfigError`` for the first value that breaks a rule or cannot be resolved."""
    try:
        plain = OmegaConf.to_container(cfg, resolve=True)
    except Exception as error:  # an interpolation that does not resolve
        raise ConfigError(f"configuration does not resolve: {error}") from error
    for path, value in _leaves(plain):
        for rule in RULES:
            if rule.matches(path):
                rule.check(path, value)
                break
    stages = plain.get("stages")
    if stages is not None and not isinstance(stages, list):
        raise ConfigError(f"stages must be a list such as [collect,train], got {stages!r}")
