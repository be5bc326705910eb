"""Standard normals for a control loop, drawn a block at a time but handed out as if drawn one
call at a time.

A torque loop needs a few standard normals every control tick; one ``rng.standard_normal(k)``
call per tick costs about as much as the tick's physics. ``NormalStream`` draws them in blocks
and hands them out in order: numpy's generators give the same numbers for one call of
``k1 + k2`` as for a call of ``k1`` and then one of ``k2``. ``close()`` leaves the generator
exactly where those per-tick calls would have left it (its state from before the first block,
advanced by the numbers handed out), so whatever draws from it next draws what it always did.
"""

from __future__ import annotations

from types import TracebackType

import numpy as np

BLOCK = 600
"""Normals drawn at a time (about 100 ticks of six)."""


class NormalStream:
    """``take(k)``: the next ``k`` standard normals of ``rng``; use as a context manager (or call
    ``close``) so that ``rng`` ends where ``take``'s per-call equivalents leave it. While it is
    open, only the stream draws from ``rng``."""

    def __init__(self, rng: np.random.Generator, block: int = BLOCK) -> None:
        self._rng = rng
        self._state = rng.bit_generator.state
        self._block = int(block)
        self._after = self._state  # the generator's state after the last block drawn
        self._buffer: list[float] = []
        self._at = 0
        self._end = 0  # len(self._buffer); -1 once closed, so that every take refills, and raises
        self._drawn = 0  # normals drawn from the generator so far

    def take(self, k: int) -> list[float]:
        at = self._at  # the common case in few steps: this runs on every control tick
        end = at + k
        if end > self._end:
            self._refill(k)
            at, end = 0, k
        self._at = end
        return self._buffer[at:end]

    def _refill(self, k: int) -> None:
        """Keep the unused normals and draw the next block (at least ``k``)."""
        if self._end < 0:
            raise RuntimeError("NormalStream.take after close")
        block = max(self._block, k)
        self._buffer = self._buffer[self._at :] + self._rng.standard_normal(block).tolist()
        self._drawn += block
        self._after = self._rng.bit_generator.state
        self._at = 0
        self._end = len(self._buffer)

    def close(self) -> None:
        """Rewind ``rng`` to where drawing only the handed-out normals leaves it. Nothing else
        may draw from ``rng`` while the stream is open (its draws would be undone): that is an
        error."""
        if self._end < 0:
            return
        handed = self._drawn - (self._end - self._at)
        self._end = -1
        if self._rng.bit_generator.state != self._after:
            raise RuntimeError("the generator was drawn from outside its NormalStream while the stream was open")
        self._rng.bit_generator.state = self._state
        if handed:
            self._rng.standard_normal(handed)

    def __enter__(self) -> "NormalStream":
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None, tb: TracebackType | None) -> None:
        self.close()
