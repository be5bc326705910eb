"""Progress display for long work: items done, rate and time left (tqdm on stderr)."""

from __future__ import annotations

import sys

from tqdm import tqdm


class Progress:
    """A counter with rate and ETA; silent when disabled (tests, CI logs stay readable)."""

    def __init__(self, label: str, total: int, done: int = 0, enabled: bool = True, unit: str = "ep") -> None:
        self._bar = tqdm(
            total=total,
            initial=done,
            desc=label,
            unit=unit,
            disable=not enabled,
            file=sys.stderr,
            dynamic_ncols=True,
            mininterval=0.5,
        )

    def advance(self, n: int, note: str = "") -> None:
        if note:
            self._bar.set_postfix_str(note, refresh=False)
        self._bar.update(n)

    def close(self) -> None:
        self._bar.close()
