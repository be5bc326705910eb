"""NormalStream: block draws handed out as per-call draws, the generator rewound on close."""

from __future__ import annotations

import numpy as np
import pytest

from hri_pipeline.sim.normals import NormalStream


@pytest.mark.parametrize("block", [1, 5, 600])
def test_takes_are_the_per_call_draws_and_close_leaves_the_generator_there(block):
    sizes = [6, 4, 6, 6, 2, 6, 13]
    per_call = np.random.default_rng(3)
    expected = [per_call.standard_normal(k).tolist() for k in sizes]
    rng = np.random.default_rng(3)
    with NormalStream(rng, block=block) as normals:
        got = [normals.take(k) for k in sizes]
    assert got == expected
    assert rng.random() == per_call.random()  # the next draw after the loop is unchanged


def test_a_stream_that_hands_out_nothing_leaves_the_generator_untouched():
    rng, untouched = np.random.default_rng(4), np.random.default_rng(4)
    with NormalStream(rng):
        pass
    assert rng.random() == untouched.random()


def test_take_after_close_is_an_error():
    normals = NormalStream(np.random.default_rng(0))
    normals.close()
    with pytest.raises(RuntimeError, match="after close"):
        normals.take(1)


def test_drawing_from_the_generator_while_a_stream_is_open_is_an_error():
    """Its draws would be rewound away by close: refused rather than silently lost."""
    rng = np.random.default_rng(5)
    normals = NormalStream(rng, block=10)
    normals.take(3)
    rng.random()
    with pytest.raises(RuntimeError, match="outside its NormalStream"):
        normals.close()
