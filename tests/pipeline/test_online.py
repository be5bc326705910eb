"""Online learning (``scenario.online``): episodes in blocks, the executed steps appended to the
duration models' data, each refit registered as a new model version."""

from __future__ import annotations

import mlflow
import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.execution import FAILURE_NO_VALID_CHOICE, ChainOutcome, StepRecord
from hri_pipeline.pipeline.online import (
    ONLINE_TAG, OnlineModel, SkillFeatures, appended, block_split, executed_steps, step_errors,
)
from hri_pipeline.pipeline.runner import main
from hri_pipeline.pipeline.scenario_settings import OnlineSettings, load_scenario
from hri_pipeline.tracking import Tracker
from tests.conftest import compose_config

TINY_ONLINE = """\
name: tiny_online
kind: execution
robots: [pioneer]
stages: [train, evaluate]
task: {action: goto_pose}
episodes: 6
modes:
  fixed: {parameters: fixed}
  greedy: {parameters: greedy}
baseline: fixed
retry_penalty_s: 10.0
online: {enabled: true, block_episodes: 2}
figures: {trajectories: 1}
"""


class Scaled:
    """A one-feature space: ``x`` times ``factor``."""

    names = ("d",)
    required_parameters = ("x",)

    def __init__(self, factor: float) -> None:
        self.factor = factor

    def transform(self, columns):
        return np.asarray(columns["x"], dtype=float)[:, None] * self.factor


def step(k: int, skill: str, observed_s: float, success: bool = True, failure: str = "") -> StepRecord:
    return StepRecord(k, skill, 0.0, observed_s, success, failure, 0.0, {"x": float(k + 1)})


def outcome(mode: str, *steps: StepRecord) -> ChainOutcome:
    return ChainOutcome(mode, tuple(steps), {}, tuple(None for _ in steps))


def test_blocks_are_consecutive_and_only_the_last_may_be_smaller():
    assert block_split(list(range(7)), 3) == [[0, 1, 2], [3, 4, 5], [6]]
    assert block_split(list(range(4)), 2) == [[0, 1], [2, 3]]
    assert block_split(list(range(2)), 20) == [[0, 1]]
    with pytest.raises(ValueError):
        block_split([1], 0)


def test_executed_steps_are_those_the_learning_modes_ran():
    results = [
        (0, "greedy", outcome("greedy", step(0, "approach_ball", 4.0), step(1, "dribble_ball", 9.0, False, "ball_lost"))),
        (0, "refined", outcome("refined", step(0, "approach_ball", 3.0), step(1, "dribble_ball", 0.0, False, FAILURE_NO_VALID_CHOICE))),
        (1, "fixed", outcome("fixed", step(0, "approach_ball", 5.0))),
    ]
    steps = executed_steps(results, ["greedy", "refined"], block=3)
    # the step without a valid choice never ran; the fixed mode does not learn here
    assert steps[["episode", "mode", "skill", "duration_s", "success"]].values.tolist() == [
        [0, "greedy", "approach_ball", 4.0, True], [0, "greedy", "dribble_ball", 9.0, False],
        [0, "refined", "approach_ball", 3.0, True]]
    assert (steps["block"] == 3).all() and steps["x"].tolist() == [1.0, 2.0, 1.0]
    assert len(executed_steps([], ["greedy"], 0)) == 0


def test_the_appended_dataset_grows_by_the_executed_steps_of_the_models_skills():
    features = SkillFeatures({"goto_pose": Scaled(1.0), "approach_ball": Scaled(1.0)})
    base = pd.DataFrame({"x": [1.0, 2.0, 3.0], "duration_s": [1.0, 2.0, 3.0], "success": True, "block": -1, "skill": "goto_pose"})
    model = OnlineModel("goto_pose", "pioneer-goto_pose-duration", "1", None, features, base)
    steps = executed_steps([(0, "refined", outcome("refined", step(0, "approach_ball", 4.0), step(1, "dribble_ball", 9.0)))],
                           ["refined"], block=0)
    data = appended(model, steps)
    assert len(data) == len(base) + 1  # the approach; the dribble is another model's
    assert data["skill"].tolist() == ["goto_pose"] * 3 + ["approach_ball"]
    assert appended(model, executed_steps([], ["refined"], 1)) is base


def test_each_row_is_featurised_as_its_skill_is_predicted():
    features = SkillFeatures({"goto_pose": Scaled(1.0), "approach_ball": Scaled(10.0)})
    rows = pd.DataFrame({"x": [1.0, 2.0, 3.0], "skill": ["goto_pose", "approach_ball", "goto_pose"]})
    assert features.transform(rows)[:, 0].tolist() == [1.0, 20.0, 3.0]
    with pytest.raises(KeyError, match="dribble_ball"):
        features.transform(pd.DataFrame({"x": [1.0], "skill": ["dribble_ball"]}))

    class Other(Scaled):
        names = ("e",)

    with pytest.raises(ValueError, match="different features"):
        SkillFeatures({"goto_pose": Scaled(1.0), "approach_ball": Other(1.0)})


def test_step_errors_are_per_skill_over_successful_steps_for_current_and_initial_models():
    steps = executed_steps([(0, "m", outcome("m", step(0, "a", 2.0), step(1, "b", 5.0))),
                            (1, "m", outcome("m", step(0, "a", 4.0), step(1, "b", 1.0, False, "lost")))], ["m"], 0)
    current = {"a": lambda c: np.full(len(c["x"]), 3.0), "b": lambda c: np.full(len(c["x"]), 5.5)}
    initial = {"a": lambda c: np.zeros(len(c["x"])), "b": lambda c: np.zeros(len(c["x"]))}
    errors = step_errors(steps, current, initial)
    assert (errors["a"].n, errors["a"].mae_s, errors["a"].initial_mae_s, errors["a"].mean_s) == (2, 1.0, 3.0, 3.0)
    assert (errors["b"].n, errors["b"].mae_s, errors["b"].initial_mae_s) == (1, 0.5, 5.0)  # the lost dribble has no duration


def scenario_of(overrides):
    return load_scenario(OmegaConf.to_container(compose_config(["robot=pioneer", *overrides]).scenario, resolve=True))


def test_online_is_off_by_default_and_switched_on_from_the_command_line():
    assert scenario_of(["scenario=soccer_approach_dribble"]).online_settings == OnlineSettings(enabled=False)
    assert scenario_of(["scenario=soccer_approach_dribble", "+scenario.online=true"]).online_settings.enabled
    on = scenario_of(["scenario=soccer_approach_dribble", "+scenario.online.enabled=true", "+scenario.online.block_episodes=10"])
    assert on.online_settings == OnlineSettings(enabled=True, block_episodes=10)
    online = scenario_of(["scenario=soccer_approach_dribble_online"])
    assert online.online_settings == OnlineSettings(enabled=True, block_episodes=20) and online.n_episodes == 100
    assert online.oracle.episodes == 0 and online.modes == scenario_of(["scenario=soccer_approach_dribble"]).modes


@pytest.mark.parametrize("override, message", [
    ("+scenario.online.enabeld=true", r"scenario\.online\.enabeld is not a setting here; did you mean 'enabled'"),
    ("+scenario.online.block_episodes=0", r"scenario\.online\.block_episodes must be >= 1"),
    ("+scenario.online.modes=[greedy,refind]", r"online\.modes names \['refind'\]"),
    ("+scenario.online=often", r"scenario\.online must be true or false"),
])
def test_a_bad_online_setting_names_the_key(override, message):
    with pytest.raises(ConfigError, match=message):
        scenario_of(["scenario=soccer_approach_dribble", override])


def test_the_online_refit_registers_a_new_version_per_block(tmp_path, tracking_overrides, capsys):
    """goto_pose's random drives in 3 blocks of 2 episodes: after each, a new version of
    goto_pose's duration model, trained on 4 more steps (2 episodes x 2 modes)."""
    (tmp_path / "conf" / "scenario").mkdir(parents=True)
    (tmp_path / "conf" / "scenario" / "tiny_online.yaml").write_text(TINY_ONLINE)
    overrides = tracking_overrides + ["robot=pioneer", "scenario=tiny_online", f"hydra.searchpath=[file://{tmp_path / 'conf'}]",
                                      "robot.actions.goto_pose.n_train=16", "collection.chunk_size=8", "workers=1"]
    assert main(compose_config(overrides)) == 0
    assert "Online learning (tiny_online, simulated, 3 blocks of 2 episodes" in capsys.readouterr().out

    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    client = mlflow.MlflowClient(uri)
    name = "pioneer-goto_pose-duration"
    versions = {int(v.version): v for v in client.search_model_versions(f"name = '{name}'")}
    assert sorted(versions) == [1, 2, 3, 4]  # trained, then refitted after each of the 3 blocks
    assert [versions[v].tags[ONLINE_TAG] for v in (2, 3, 4)] == [f"{name}/1", f"{name}/2", f"{name}/3"]
    assert ONLINE_TAG not in versions[1].tags
    # an ordinary run never mistakes a refit for the model of its configuration
    first = versions[1].tags
    tracker = Tracker(uri, "hri_pipeline", str(tmp_path / "mlartifacts"))
    assert tracker.find_model(name, key=first["hri.model_key"])[1] == "1"
    assert tracker.find_model(name, config_key=first["hri.model_config_key"])[1] == "1"

    run = client.search_runs([client.get_experiment_by_name("hri_pipeline").experiment_id],
                             filter_string="tags.scenario = 'tiny_online'")[0]
    blocks = pd.read_csv(client.download_artifacts(run.info.run_id, "tables/online_blocks.csv", str(tmp_path / "t")))
    assert blocks["block"].tolist() == [0, 1, 2] and blocks["episodes"].tolist() == ["0-1", "2-3", "4-5"]
    assert blocks["n_train_after.goto_pose"].tolist() == [20, 24, 28]
    assert blocks["version.goto_pose"].tolist() == [1, 2, 3]  # each block ran with the previous block's refit
    assert (blocks["mae_s.goto_pose"].iloc[0] == blocks["initial_mae_s.goto_pose"].iloc[0])
    assert [m.step for m in client.get_metric_history(run.info.run_id, "online/mae_s.goto_pose")] == [0, 1, 2]
    assert "figures/online_error.png" in [a.path for a in client.list_artifacts(run.info.run_id, "figures")]
    refits = client.search_runs([run.info.experiment_id], filter_string="tags.online_block = '2'")
    assert len(refits) == 1 and refits[0].data.metrics["online/n_added"] == 4  # this block's steps
