"""Experiment tracking (the only package that imports mlflow)."""

from hri_pipeline.tracking.errors import TrackingConfigError, TrackingError, TrackingUnavailableError
from hri_pipeline.tracking.headline import HEADLINE_METRICS, headline_metrics
from hri_pipeline.tracking.tracker import Tracker, resolve_tracking_uri

__all__ = [
    "HEADLINE_METRICS",
    "Tracker",
    "TrackingConfigError",
    "TrackingError",
    "TrackingUnavailableError",
    "headline_metrics",
    "resolve_tracking_uri",
]
