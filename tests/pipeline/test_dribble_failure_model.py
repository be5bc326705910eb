"""The dribble's failure model (ball lost, timeout) learned from pybullet dribbles: accurate on
held-out episodes. The scenarios' 60 s timeout is never reached in the dribble's sampler range,
so these episodes get a 12 s budget: the long dribbles (far targets, large turns) time out and
the model must learn which."""

import numpy as np
from hydra.utils import instantiate
from omegaconf import OmegaConf

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.pipeline.collection import CollectionSpec, collect
from tests.conftest import compose_config


def test_dribble_failure_model_is_accurate_on_held_out_dribbles(tmp_path):
    cfg = compose_config(["robot=pioneer", "robot.actions.dribble_ball.skill.timeout_s=12.0"])
    action = OmegaConf.to_container(cfg.robot.actions.dribble_ball, resolve=True)
    spec = CollectionSpec("dribble_ball", OmegaConf.to_container(cfg.robot.world, resolve=True), action["skill"],
                          action["sampler"], seed=5, chunk_size=20)
    train = collect(spec, "train", 100, tmp_path, LocalExecutor(2), show_progress=False)
    test = collect(spec, "test", 50, tmp_path, LocalExecutor(2), show_progress=False)
    features = instantiate(action["features"], _convert_="all")
    model = instantiate(OmegaConf.to_container(cfg.classifier, resolve=True), _convert_="all")
    model.fit(features.transform(train), train["success"].to_numpy(bool))
    observed = test["success"].to_numpy(bool)
    predicted = np.asarray(model.predict(features.transform(test))).astype(bool)
    majority = max(observed.mean(), 1 - observed.mean())
    assert 0.2 < 1 - observed.mean() < 0.8, "both outcomes occur in the held-out dribbles"
    assert set(test["failure"][~observed]) <= {"timeout", "ball_lost"}
    assert np.mean(predicted == observed) >= max(0.85, majority + 0.1)
