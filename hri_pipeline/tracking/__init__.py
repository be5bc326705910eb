"""Experiment tracking (the only package that imports mlflow)."""

from hri_pipeline.tracking.tracker import Tracker, resolve_tracking_uri

__all__ = ["Tracker", "resolve_tracking_uri"]
