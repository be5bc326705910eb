"""Whether a run reuses a tracked dataset or model: ``collection.reuse`` and the code it knows.

A tracked entry has two identities: its configuration (``config_key``) and the fingerprints of
the code that made it (``code``, see ``code_fingerprint``); its ``key`` covers both.

- ``auto``: reuse only an entry whose configuration and code match. When the configuration
  matches but the code does not, the run says which modules changed and makes it anew.
- ``never``: always collect and train anew (chunks on disk too).
- ``any``: reuse the newest entry with the same configuration, whatever its code, with a
  warning naming the modules whose code differs.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from typing import Callable, Mapping, TypeVar

from hri_pipeline.pipeline.code_fingerprint import changed_entries
from hri_pipeline.pipeline.episodes import content_key

REUSE_POLICIES = ("auto", "never", "any")

T = TypeVar("T")


@dataclass(frozen=True)
class Identity:
    """What a dataset or model is made of: its configuration's hash and its code's fingerprints."""

    config_key: str
    code: Mapping[str, str] = field(default_factory=dict)

    @property
    def key(self) -> str:
        return content_key({"config": self.config_key, "code": dict(self.code)})


def reuse_tracked(
    policy: str,
    label: str,
    identity: Identity,
    find: Callable[..., T | None],
    recorded_code: Callable[[str], Mapping[str, str] | None],
    anew: str,
) -> tuple[T | None, Identity]:
    """The tracked entry ``policy`` allows to reuse (else None) and the identity of what the
    run uses: the entry's own (with ``any``, its recorded code) or ``identity``. Says why on
    stderr when it does not reuse an entry of the same configuration.

    ``find(key=...)`` / ``find(config_key=...)`` look an entry up; ``recorded_code(config_key)``
    gives the code fingerprints of the newest entry with that configuration (None: no entry).
    ``label`` names the entry (``dataset goto_pose_train``), ``anew`` what happens instead
    (``collecting anew``)."""
    if policy not in REUSE_POLICIES:
        raise ValueError(f"collection.reuse must be one of {list(REUSE_POLICIES)}, got {policy!r}")
    if policy == "never":
        if recorded_code(identity.config_key) is not None:
            _say(f"{label}: collection.reuse=never, {anew}")
        return None, identity
    if policy == "any":
        found = find(config_key=identity.config_key)
        if found is None:
            return None, identity
        recorded = recorded_code(identity.config_key) or {}
        if recorded != identity.code:
            _say(f"warning: {label}: reusing it although its code differs ({_changes(recorded, identity)}), as collection.reuse=any")
        return found, Identity(identity.config_key, recorded)
    found = find(key=identity.key)
    if found is None:
        recorded = recorded_code(identity.config_key)
        if recorded is not None:
            _say(f"{label}: code changed ({_changes(recorded, identity)}), {anew}")
    return found, identity


def _changes(recorded: Mapping[str, str], identity: Identity) -> str:
    return ", ".join(changed_entries(recorded, identity.code)) if recorded else "no code fingerprint recorded"


def _say(message: str) -> None:
    print(message, file=sys.stderr)
