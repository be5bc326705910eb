"""Predictive knowledge: learners for action models (M5 model tree, decision trees, baselines).

scikit-learn compatible; no simulator, tracking or config imports here.
"""

from .checks import check_predictions
from .compiled_trees import CompiledTrees
from .model_tree import M5ModelTree
from .rules import rules_text

__all__ = ["CompiledTrees", "M5ModelTree", "check_predictions", "rules_text"]
