"""Typed, validated settings: a plain mapping read into frozen dataclasses, checked once.

``load(cls, data, path)`` builds the dataclass ``cls`` from ``data``:

- every key must be a field of ``cls`` (a misspelt or unknown key is an error naming its full
  path and the closest known key);
- every value must have its field's type (``int``, ``float``, ``bool``, ``str``, ``Literal``,
  ``X | None``, ``tuple[X, ...]``, ``Mapping[str, X]``, nested dataclasses, ``Any``);
- a field declared with ``bounded(Interval(...))`` must lie in its interval (a probability is
  in [0, 1]);
- a field without a default must be given.

A dataclass may validate relations between its fields in ``__post_init__`` by raising
``ValueError``; the message is reported with the dataclass's path.
"""

from __future__ import annotations

import collections.abc
import dataclasses
import difflib
import math
import types
import typing
from dataclasses import dataclass
from typing import Any, Literal, Mapping, TypeVar, Union

from hri_pipeline.pipeline.errors import ConfigError

T = TypeVar("T")


@dataclass(frozen=True)
class Interval:
    """A range a number must lie in; ``None`` leaves a side open-ended."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False

    def check(self, path: str, value: float) -> None:
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            raise ConfigError(f"{path} must be {'>' if self.low_open else '>='} {self.low}, got {value!r}")
        if self.high is not None and (value >= self.high if self.high_open else value > self.high):
            raise ConfigError(f"{path} must be {'<' if self.high_open else '<='} {self.high}, got {value!r}")

    def __str__(self) -> str:
        left = "(" if self.low_open else "["
        right = ")" if self.high_open else "]"
        return f"{left}{'-inf' if self.low is None else self.low}, {'inf' if self.high is None else self.high}{right}"


PROBABILITY = Interval(0.0, 1.0)
NON_NEGATIVE = Interval(0.0)
POSITIVE = Interval(0.0, low_open=True)


def bounded(interval: Interval, default: Any = dataclasses.MISSING, default_factory: Any = dataclasses.MISSING) -> Any:
    """A dataclass field whose value (or each element / mapping value) must lie in ``interval``."""
    return dataclasses.field(default=default, default_factory=default_factory, metadata={"interval": interval})


def load(cls: type[T], data: Any, path: str) -> T:
    """``cls`` built from the plain mapping ``data`` (see the module docstring)."""
    return _value(cls, data, path, None)


def _fields(cls: type) -> dict[str, dataclasses.Field]:
    return {f.name: f for f in dataclasses.fields(cls) if f.init}


def _dataclass(cls: type, data: Any, path: str) -> Any:
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path} must be a mapping of settings, got {data!r}")
    fields = _fields(cls)
    hints = typing.get_type_hints(cls)
    for key in data:
        if key not in fields:
            close = difflib.get_close_matches(str(key), list(fields), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ConfigError(f"{path}.{key} is not a setting here{hint} (known: {', '.join(sorted(fields))})")
    values = {}
    for name, f in fields.items():
        where = f"{path}.{name}"
        if name not in data:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise ConfigError(f"{where} is missing")
            continue
        values[name] = _value(hints[name], data[name], where, f.metadata.get("interval"))
    try:
        return cls(**values)
    except (KeyError, ValueError) as error:  # the class's own consistency checks
        raise ConfigError(f"{path}: {error.args[0] if error.args else error}") from error


def _value(kind: Any, data: Any, path: str, interval: Interval | None) -> Any:
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if kind is Any:
        return data
    if dataclasses.is_dataclass(kind):
        return _dataclass(kind, data, path)
    if origin in (Union, types.UnionType):
        if data is None and type(None) in args:
            return None
        options = [a for a in args if a is not type(None)]
        errors = []
        for option in options:
            try:
                return _value(option, data, path, interval)
            except ConfigError as error:
                errors.append(str(error))
        raise ConfigError(errors[0] if len(errors) == 1 else f"{path}: none of the accepted forms fits {data!r} ({'; '.join(errors)})")
    if origin is Literal:
        if data not in args:
            raise ConfigError(f"{path} must be one of {list(args)}, got {data!r}")
        return data
    if origin is tuple:
        if not isinstance(data, (list, tuple)):
            raise ConfigError(f"{path} must be a list, got {data!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_value(args[0], v, f"{path}[{i}]", interval) for i, v in enumerate(data))
        if len(data) != len(args):
            raise ConfigError(f"{path} must be a list of {len(args)} values, got {data!r}")
        return tuple(_value(a, v, f"{path}[{i}]", interval) for i, (a, v) in enumerate(zip(args, data)))
    if origin in (dict, collections.abc.Mapping):
        if not isinstance(data, Mapping):
            raise ConfigError(f"{path} must be a mapping, got {data!r}")
        key_kind, value_kind = args or (str, Any)
        return {_value(key_kind, k, path, None): _value(value_kind, v, f"{path}.{k}", interval) for k, v in data.items()}
    return _scalar(kind, data, path, interval)


def _scalar(kind: Any, data: Any, path: str, interval: Interval | None) -> Any:
    if kind is bool:
        if not isinstance(data, bool):
            raise ConfigError(f"{path} must be true or false, got {data!r}")
        return data
    if kind is int:
        if isinstance(data, bool) or not isinstance(data, int):
            raise ConfigError(f"{path} must be an integer, got {data!r}")
    elif kind is float:
        if isinstance(data, bool) or not isinstance(data, (int, float)):
            raise ConfigError(f"{path} must be a number, got {data!r}")
        if not math.isfinite(data):
            raise ConfigError(f"{path} must be finite, got {data!r}")
        data = float(data)
    elif kind is str:
        if not isinstance(data, str):
            raise ConfigError(f"{path} must be a string, got {data!r}")
        return data
    else:
        raise TypeError(f"settings field {path} has an unsupported type {kind!r}")
    if interval is not None:
        interval.check(path, data)
    return data
