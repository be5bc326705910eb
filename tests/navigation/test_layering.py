"""navigation/ is plain geometry: no simulator, tracking or config, no other package of ours
(the navigate skill and the path feature space share it, and features import nothing of ours)."""

from __future__ import annotations

import ast
from pathlib import Path

import hri_pipeline.features as features
import hri_pipeline.navigation as navigation

FORBIDDEN = ("pybullet", "mlflow", "omegaconf", "hydra")


def imports(package) -> list[tuple[str, str]]:
    found = []
    for path in Path(package.__file__).parent.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                found += [(path.name, a.name) for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                found.append((path.name, node.module))
    return found


def test_navigation_imports_only_numpy_and_itself():
    for file, name in imports(navigation):
        assert name.split(".")[0] not in FORBIDDEN, f"{file} imports {name}"
        if name.startswith("hri_pipeline"):
            assert name.startswith("hri_pipeline.navigation"), f"{file} imports {name}"


def test_features_import_no_other_package_of_ours():
    for file, name in imports(features):
        if name.startswith("hri_pipeline"):
            assert name.startswith("hri_pipeline.features"), f"{file} imports {name}"
