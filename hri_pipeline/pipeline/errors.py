"""Pipeline errors and the process exit codes they map to."""

from __future__ import annotations


class PipelineError(Exception):
    """A problem the user can fix; reported without a traceback."""

    exit_code = 1


class ConfigError(PipelineError):
    """A configuration value has the wrong type or is out of range."""

    exit_code = 2


class MissingModelError(PipelineError):
    """A stage needs an action model that is neither tracked nor allowed to be trained."""

    exit_code = 4


class TrackingStoreError(PipelineError):
    """The tracking server does not answer (the message names its URI)."""

    exit_code = 6
