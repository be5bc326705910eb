import numpy as np
import pytest

from hri_pipeline.pipeline.sampling import episode_rng, parse_sampler, sample_parameters

PARAMS = ("x", "v", "x_g")


def test_uniform_fixed_and_like():
    d = parse_sampler({"x": {"low": -1, "high": 1}, "v": {"value": 0.5}, "x_g": {"like": "x"}}, PARAMS)
    values = [sample_parameters(d, np.random.default_rng(i)) for i in range(200)]
    assert all(-1 <= v["x"] <= 1 and -1 <= v["x_g"] <= 1 and v["v"] == 0.5 for v in values)


def test_inverted_bounds_name_the_parameter():
    with pytest.raises(ValueError, match="sampler.x: inverted bounds"):
        parse_sampler({"x": {"low": 1, "high": -1}, "v": {"value": 0}, "x_g": {"value": 0}}, PARAMS)


def test_unknown_and_missing_parameters():
    with pytest.raises(KeyError, match="does not have"):
        parse_sampler({"x": {"value": 0}, "v": {"value": 0}, "x_g": {"value": 0}, "zz": {"value": 0}}, PARAMS)
    with pytest.raises(KeyError, match="no distribution"):
        parse_sampler({"x": {"value": 0}}, PARAMS)


def test_circular_like_is_an_error():
    with pytest.raises(KeyError, match="circular"):
        parse_sampler({"x": {"like": "x_g"}, "v": {"value": 0}, "x_g": {"like": "x"}}, PARAMS)


def test_episode_rng_depends_on_seed_split_and_index_only():
    a = episode_rng(3, "train", 7).uniform(size=4)
    assert np.array_equal(a, episode_rng(3, "train", 7).uniform(size=4))
    assert not np.array_equal(a, episode_rng(3, "test", 7).uniform(size=4))
    assert not np.array_equal(a, episode_rng(3, "train", 8).uniform(size=4))


def test_relative_distributions_are_sampled_after_what_they_depend_on():
    spec = {"cup.x": {"plus": "table.x", "low": -0.1, "high": 0.1}, "table.x": {"low": 5.0, "high": 6.0}}
    d = parse_sampler(spec, ("cup.x", "table.x"))
    for i in range(50):
        v = sample_parameters(d, np.random.default_rng(i))
        assert abs(v["cup.x"] - v["table.x"]) <= 0.1 and 5 <= v["table.x"] <= 6
    with pytest.raises(KeyError, match="circular"):
        parse_sampler({"a": {"plus": "b", "value": 0}, "b": {"plus": "a", "value": 0}}, ("a", "b"))
