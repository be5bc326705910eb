"""Fingerprints of code: module names -> stable hashes of their sources.

A dataset or a model is only as current as the code that made it. ``fingerprints(modules)``
maps each named module, and every module of the same top-level package it imports (found in
its source, also imports inside functions, followed transitively), to a hash of its source
file's bytes. A data file that a module names by a string constant, as a path relative to the
module's package directory (``assets/powercube/powercube_2dof.urdf`` in ``hri_pipeline.sim.arm``),
counts as its code too: entry ``<package>/<path>``, the file's hash. A module of another package (a library such as scikit-learn) is
recorded by the library's version instead, and ``hri_pipeline``'s own version is always recorded.

The hashes depend on file contents only (line endings folded), never on paths or times, so
the same code gives the same fingerprint in every process and on every machine. Results are
cached per process (``cache_clear`` forgets them, for tests that edit a module).
"""

from __future__ import annotations

import ast
import functools
import hashlib
import importlib
import importlib.metadata
import importlib.util
import os
from pathlib import Path
from typing import Any, Iterable, Mapping

from hydra.utils import get_object

import hri_pipeline

VERSION_ENTRY = "hri_pipeline.__version__"


@functools.lru_cache(maxsize=None)
def source_hash(module: str) -> str:
    """A short sha256 of ``module``'s source file (CRLF read as LF)."""
    return _file_hash(_source_path(module))


def _file_hash(path: Path) -> str:
    """A short sha256 of a file's bytes, CRLF read as LF."""
    return hashlib.sha256(path.read_bytes().replace(b"\r\n", b"\n")).hexdigest()[:16]


def fingerprints(modules: Iterable[str], package: str = "hri_pipeline") -> dict[str, str]:
    """``modules`` of ``package`` and the modules of it they import, transitively -> source
    hash; a module of another package -> ``<package>.__version__`` -> the installed version."""
    out = {VERSION_ENTRY: str(hri_pipeline.__version__)}
    todo = list(modules)
    while todo:
        module = todo.pop()
        top = module.partition(".")[0]
        if top != package:
            out[f"{top}.__version__"] = library_version(top)
        elif module not in out:
            out[module] = source_hash(module)
            todo.extend(m for m in imported_modules(module) if m not in out)
            out.update(data_files(module))
    return dict(sorted(out.items()))


@functools.lru_cache(maxsize=None)
def data_files(module: str) -> dict[str, str]:
    """``<package>/<path>`` -> content hash of each file that ``module``'s source names by a
    string constant, as a path relative to its package's directory (e.g. a robot description
    it loads)."""
    root = _source_path(module).parent
    found = {}
    for node in ast.walk(_syntax_tree(module)):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and "/" in node.value and "\n" not in node.value:
            candidate = root / node.value
            if candidate.is_file() and candidate.suffix != ".py":
                found[f"{_package_of(module)}/{node.value}"] = _file_hash(candidate)
    return found


PACKAGE_FILES = ("*.py", "*.yaml", "*.pddl")
"""What ``package_hash`` covers by default: the sources, the configs and the planning domains."""
CONFIG_FILES = ("*.yaml", "*.pddl")
"""The files a run may read by path besides its composed configuration: scenario and robot
configs, PDDL domains and problems, their bindings."""


@functools.lru_cache(maxsize=None)
def package_hash(package: str = "hri_pipeline", patterns: tuple[str, ...] = PACKAGE_FILES) -> str:
    """A short sha256 over every file of ``package`` matching ``patterns`` (relative paths and
    contents, CRLF read as LF; the package's linked ``conf`` and ``pddl`` included): by default
    every source, config and PDDL file, the version of the package as a whole."""
    root = _source_path(package).parent
    files = sorted({f for pattern in patterns for f in _walk(root, pattern)})
    digest = hashlib.sha256()
    for relative in files:
        digest.update(relative.encode() + b"\0" + (root / relative).read_bytes().replace(b"\r\n", b"\n") + b"\0")
    return digest.hexdigest()[:16]


def _walk(root: Path, pattern: str) -> list[str]:
    """Files matching ``pattern`` under ``root``, following links, as posix paths relative to it."""
    found = []
    for directory, subdirectories, names in os.walk(root, followlinks=True):
        subdirectories[:] = [d for d in subdirectories if d != "__pycache__"]
        found += [(Path(directory) / n).relative_to(root).as_posix() for n in names if Path(n).match(pattern)]
    return found


def target_modules(config: Any) -> list[str]:
    """The modules that define the ``_target_``s in a (nested) config mapping."""
    found: list[str] = []

    def walk(node: Any) -> None:
        if isinstance(node, Mapping):
            if isinstance(node.get("_target_"), str):
                found.append(getattr(get_object(node["_target_"]), "__module__", None) or node["_target_"].rpartition(".")[0])
            for value in node.values():
                walk(value)
        elif isinstance(node, (list, tuple)):
            for value in node:
                walk(value)

    walk(config)
    return sorted(set(found))


def changed_entries(old: Mapping[str, str], new: Mapping[str, str]) -> list[str]:
    """The names whose fingerprint differs (also those in only one of the two)."""
    return sorted(name for name in set(old) | set(new) if old.get(name) != new.get(name))


@functools.lru_cache(maxsize=None)
def imported_modules(module: str) -> tuple[str, ...]:
    """The modules of ``module``'s own top-level package that its source imports."""
    top, package = module.partition(".")[0], _package_of(module)
    names: set[str] = set()
    for node in ast.walk(_syntax_tree(module)):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = importlib.util.resolve_name("." * node.level + (node.module or ""), package) if node.level else node.module or ""
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)  # `from pkg import submodule`
    return tuple(sorted(n for n in names if n.partition(".")[0] == top and _source_path_or_none(n) is not None))


@functools.lru_cache(maxsize=None)
def _syntax_tree(module: str) -> ast.Module:
    """``module``'s parsed source (read once for its imports and its data files)."""
    return ast.parse(_source_path(module).read_bytes(), filename=module)


def _package_of(module: str) -> str:
    """The package ``module`` lies in (itself for a package's ``__init__``)."""
    return module if _source_path(module).name == "__init__.py" else module.rpartition(".")[0]


@functools.lru_cache(maxsize=None)
def library_version(package: str) -> str:
    """The installed version of the library whose top-level package is ``package``."""
    distributions = importlib.metadata.packages_distributions().get(package, [])
    for distribution in distributions:
        try:
            return importlib.metadata.version(distribution)
        except importlib.metadata.PackageNotFoundError:
            continue
    return str(getattr(importlib.import_module(package), "__version__", "unknown"))


def cache_clear() -> None:
    """Forget this process's fingerprints (after a module was edited)."""
    importlib.invalidate_caches()
    for cached in (source_hash, imported_modules, library_version, _source_path_or_none, package_hash, data_files, _syntax_tree):
        cached.cache_clear()


def _source_path(module: str) -> Path:
    path = _source_path_or_none(module)
    if path is None:
        raise LookupError(f"no Python source for module {module!r} to fingerprint")
    return path


@functools.lru_cache(maxsize=None)
def _source_path_or_none(module: str) -> Path | None:
    try:
        spec = importlib.util.find_spec(module)
    except (ImportError, AttributeError, ValueError):  # e.g. `pkg.module.Class`: not a module
        return None
    if spec is None or not spec.origin or not spec.origin.endswith(".py"):
        return None
    return Path(spec.origin)
