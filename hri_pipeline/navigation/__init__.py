"""Navigation among known furniture: collision-free paths for a round base (numpy and numba only; no
other hri_pipeline package is imported here, so skills and feature spaces can share it)."""

from hri_pipeline.navigation.planner import LayoutError, PathPlanner, Paths

__all__ = ["LayoutError", "PathPlanner", "Paths"]
