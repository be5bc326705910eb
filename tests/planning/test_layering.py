"""planning/ stays free of the simulator, tracking, config and the other packages."""

from __future__ import annotations

import ast
from pathlib import Path

import hri_pipeline.planning as planning

FORBIDDEN = ("pybullet", "mlflow", "omegaconf", "hydra")


def test_planning_imports_only_allowed_modules():
    for path in Path(planning.__file__).parent.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            for name in names:
                assert name.split(".")[0] not in FORBIDDEN, f"{path.name} imports {name}"
                if name.startswith("hri_pipeline"):
                    assert name.startswith("hri_pipeline.planning"), f"{path.name} imports {name}"
