"""Refining for more than time: objective weights, the weighted cost, energy models learned like
duration models, and the energy saving of a comparison."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.pipeline.collection import collect
from hri_pipeline.pipeline.episodes import CollectionSpec
from hri_pipeline.pipeline.comparison import compare_modes
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.objective import WeightedCost, weighted_predictors
from hri_pipeline.pipeline.scenario_settings import load_scenario
from hri_pipeline.pipeline.training import fit_duration_model, score_duration_model
from tests.conftest import compose_config


def constant(value):
    return lambda columns: np.full(len(columns["x"]), value)


def test_the_weighted_cost_sums_weight_times_prediction_per_criterion():
    by = {"duration_s": {"drive": constant(10.0)}, "energy_j": {"drive": constant(200.0)}}
    cost = weighted_predictors(by, {"duration_s": 1.0, "energy_j": 0.05})["drive"]
    assert isinstance(cost, WeightedCost)
    assert cost({"x": np.zeros(3)}) == pytest.approx([20.0, 20.0, 20.0])
    plain = weighted_predictors(by, {"duration_s": 1.0})["drive"]  # duration only: the duration model itself
    assert plain is by["duration_s"]["drive"]


def scenario(**overrides):
    node = OmegaConf.to_container(compose_config(["robot=b21", "scenario=kitchen_two_cups_energy"]).scenario, resolve=True)
    for key, value in overrides.items():
        node[key] = value
    return node


def test_modes_take_their_own_objective_or_the_scenarios():
    s = load_scenario(scenario())
    assert s.mode_objective("refined") == {"duration_s": 1.0}
    assert s.mode_objective("refined_energy") == {"duration_s": 1.0, "energy_j": 0.5}
    s = load_scenario(scenario(objective={"duration_s": 1.0, "energy_j": 0.0}))
    assert s.mode_objective("refined_energy") == {"duration_s": 1.0}  # a zero weight drops the criterion


@pytest.mark.parametrize("objective,message", [
    ({"duration_s": 1.0, "joules": 0.1}, "unknown criteria \\['joules'\\]"),
    ({"duration_s": 0.0}, "needs a positive weight"),
    ({"duration_s": -1.0}, "must be >= 0"),
])
def test_a_bad_objective_is_an_error_naming_it(objective, message):
    with pytest.raises(ConfigError, match=message):
        load_scenario(scenario(objective=objective))


def test_the_energy_saving_is_paired_over_the_episodes_both_modes_succeeded():
    table = pd.DataFrame({
        "episode": [0, 0, 1, 1, 2, 2], "mode": ["a", "b"] * 3,
        "duration_s": [10.0, 10.5, 12.0, 12.2, 9.0, 30.0], "success": [True, True, True, True, True, False],
        "energy_j": [100.0, 80.0, 200.0, 150.0, 90.0, 5.0],
    })
    c = compare_modes(table, "a", "b", retry_penalty_s=5.0)
    assert c.n_paired == 2 and c.e_baseline_j == pytest.approx(150.0) and c.e_mode_j == pytest.approx(115.0)
    assert c.energy_saving == pytest.approx(1 - np.mean([0.8, 0.75]))  # the failed episode's 5 J do not count


def test_an_energy_model_learned_like_the_duration_model_is_accurate_on_held_out_drives(tmp_path):
    cfg = compose_config(["robot=pioneer"])
    action = OmegaConf.to_container(cfg.robot.actions.goto_pose, resolve=True)
    spec = CollectionSpec("goto_pose", OmegaConf.to_container(cfg.robot.world, resolve=True), action["skill"],
                          action["sampler"], seed=3, chunk_size=25)
    train = collect(spec, "train", 200, tmp_path, LocalExecutor(2), show_progress=False)
    test = collect(spec, "test", 60, tmp_path, LocalExecutor(2), show_progress=False)
    features = instantiate(action["features"], _convert_="all")
    learner = instantiate(OmegaConf.to_container(cfg.learner, resolve=True), _convert_="all")
    model = fit_duration_model(learner, features, train, target="energy_j")
    score = score_duration_model(model, features, test, len(train), target="energy_j")
    spread = float(np.mean(np.abs(test["energy_j"] - train["energy_j"].mean())))
    print(f"energy MAE {score.mae_s:.2f} J of {score.mean_duration_s:.1f} J (mean-predictor {spread:.2f} J)")
    assert score.mae_s < 0.5 * spread  # much better than predicting the mean
    assert score.relative_mae < 0.15
