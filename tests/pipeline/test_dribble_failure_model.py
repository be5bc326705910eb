"""The dribble's failure model (ball lost, timeout) learned from pybullet dribbles: accurate on
held-out episodes. The scenarios' 60 s timeout is never reached in the dribble's sampler range,
so these dribbles, between points of a 3 m x 3 m square, get a 16 s budget (their median duration): the long ones (far
targets, large turns) time out, and the model must learn which."""

import numpy as np
from hydra.utils import instantiate
from omegaconf import OmegaConf

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.pipeline.collection import collect
from hri_pipeline.pipeline.episodes import CollectionSpec
from tests.conftest import compose_config


def test_dribble_failure_model_is_accurate_on_held_out_dribbles(tmp_path):
    cfg = compose_config(["robot=pioneer", "robot.actions.dribble_ball.skill.timeout_s=16.0"])
    action = OmegaConf.to_container(cfg.robot.actions.dribble_ball, resolve=True)
    sampler = {**action["sampler"], "x": {"low": -1.5, "high": 1.5}, "y": {"low": -1.5, "high": 1.5}}
    spec = CollectionSpec("dribble_ball", OmegaConf.to_container(cfg.robot.world, resolve=True), action["skill"],
                          sampler, seed=5, chunk_size=20)
    train = collect(spec, "train", 160, tmp_path, LocalExecutor(2), show_progress=False)
    test = collect(spec, "test", 60, tmp_path, LocalExecutor(2), show_progress=False)
    features = instantiate(action["features"], _convert_="all")
    model = instantiate(OmegaConf.to_container(cfg.classifier, resolve=True), _convert_="all")
    model.fit(features.transform(train), train["success"].to_numpy(bool))
    observed = test["success"].to_numpy(bool)
    predicted = np.asarray(model.predict(features.transform(test))).astype(bool)
    fail_rate = 1 - observed.mean()
    print(f"held-out fail rate {fail_rate:.2f}, accuracy {np.mean(predicted == observed):.2f}")
    assert 0.25 <= fail_rate <= 0.75, "both outcomes are common in the held-out dribbles"
    assert set(test["failure"][~observed]) <= {"timeout", "ball_lost"}
    assert np.mean(predicted == observed) >= 0.85
