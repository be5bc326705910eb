"""Which process a run belongs to, so a later run can tell a crashed run from a live one.

A run is tagged with its host, process id and the process's start time; on the same host a
run whose process no longer exists (or whose pid now belongs to a newer process) is stale:
it was killed (SIGKILL, power loss) before MLflow could mark it finished.
"""

from __future__ import annotations

import os
import socket
from typing import Mapping

import psutil

HOST_TAG = "hri.host"
PID_TAG = "hri.pid"
STARTED_TAG = "hri.process_started"


def process_tags() -> dict[str, str]:
    """Tags naming this process."""
    return {
        HOST_TAG: socket.gethostname(),
        PID_TAG: str(os.getpid()),
        STARTED_TAG: f"{psutil.Process().create_time():.2f}",
    }


def is_dead_here(tags: Mapping[str, str]) -> bool:
    """True if ``tags`` name a process of this host that has ended."""
    if tags.get(HOST_TAG) != socket.gethostname() or PID_TAG not in tags:
        return False
    try:
        started = psutil.Process(int(tags[PID_TAG])).create_time()
    except (psutil.NoSuchProcess, ValueError):
        return True
    return abs(started - float(tags.get(STARTED_TAG, started))) > 1.0
