"""Errors of the tracking store, raised before any work starts."""

from __future__ import annotations


class TrackingError(Exception):
    """The tracking store cannot be used; the message names the URI."""

    def __init__(self, uri: str, message: str) -> None:
        super().__init__(message)
        self.uri = uri


class TrackingConfigError(TrackingError):
    """The tracking URI itself is wrong (e.g. a sqlite file in a directory that does not exist)."""


class TrackingUnavailableError(TrackingError):
    """The tracking server does not answer."""
