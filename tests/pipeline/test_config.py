"""Every option of every config group composes; bad values fail before any work starts."""

import subprocess
import sys

import pytest
from hydra.utils import instantiate

from hri_pipeline.pipeline.config_checks import check_config
from hri_pipeline.pipeline.errors import ConfigError
from tests.conftest import CONF, compose_config, subprocess_env

GROUPS = ["robot", "scenario", "learner", "classifier", "optimizer", "planner", "tracking", "executor"]


def options(group):
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


@pytest.mark.parametrize("group,option", [(g, o) for g in GROUPS for o in options(g)])
def test_every_group_option_composes_and_passes_checks(group, option):
    cfg = compose_config([f"{group}={option}"])
    check_config(cfg)
    assert cfg[group] is not None


@pytest.mark.parametrize("option", options("learner") + options("classifier"))
def test_learners_instantiate_as_estimators(option):
    group = "classifier" if option in options("classifier") else "learner"
    estimator = instantiate(compose_config([f"{group}={option}"])[group])
    assert hasattr(estimator, "fit") and hasattr(estimator, "get_params")


@pytest.mark.parametrize("option", options("optimizer"))
def test_optimizers_instantiate(option):
    assert hasattr(instantiate(compose_config([f"optimizer={option}"]).optimizer), "minimize")


@pytest.mark.parametrize("option", options("features"))
def test_feature_spaces_compose_into_an_action(option):
    cfg = compose_config([f"features@robot.actions.goto_pose.features={option}"])
    features = instantiate(cfg.robot.actions.goto_pose.features)
    assert len(features.names) >= 1


@pytest.mark.parametrize(
    "override,message",
    [
        ("robot.actions.goto_pose.n_train=-5", "robot.actions.goto_pose.n_train must be >= 1"),
        ("robot.world.v_max_mps=0", "robot.world.v_max_mps must be > 0"),
        ("robot.world.v_max_mps=fast", "robot.world.v_max_mps must be a number"),
        ("workers=0", "workers must be >= 1"),
        ("seed=1.5", "seed must be an integer"),
    ],
)
def test_bad_values_are_named(override, message):
    with pytest.raises(ConfigError, match=message.replace(".", r"\.")):
        check_config(compose_config([override]))


def run_cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "hri_pipeline", *args], cwd=cwd, capture_output=True, text=True, timeout=120,
                          env=subprocess_env())


def test_cli_rejects_out_of_range_value_before_work(tmp_path):
    result = run_cli("robot.world.v_max_mps=-1", f"data_dir={tmp_path / 'data'}", cwd=tmp_path)
    assert result.returncode == 2
    assert "robot.world.v_max_mps must be > 0" in result.stderr
    assert not (tmp_path / "data").exists() and not (tmp_path / "mlflow.db").exists()


def test_cli_unknown_option_lists_choices(tmp_path):
    result = run_cli("robot=hovercraft", cwd=tmp_path)
    assert result.returncode == 2  # a configuration error, as the README promises
    assert "Available options" in result.stderr and "pioneer" in result.stderr


def test_an_action_may_name_its_own_failure_classifier():
    from hri_pipeline.pipeline.context_builder import action_specs

    specs = action_specs(compose_config(["robot=pioneer"]))
    assert specs["goto_pose_near_ball"].classifier["_target_"] == "sklearn.ensemble.RandomForestClassifier"
    assert specs["approach_ball"].classifier is None  # the run's classifier: the paper's decision tree


@pytest.mark.parametrize("override,message", [
    ("scenario.first_episode=-1", "scenario.first_episode must be >= 0"),
    ("scenario.failure_cost_s=-30", "scenario.failure_cost_s must be >= 0"),
    ("scenario.subgoal.min_success_probability=high", "scenario.subgoal.min_success_probability must be a number"),
    ("scenario.leg_subgoal.max_extra=-1", "scenario.leg_subgoal.max_extra must be >= 0"),
])
def test_bad_assertion_settings_are_named(override, message):
    with pytest.raises(ConfigError, match=message.replace(".", r"\.")):
        check_config(compose_config(["robot=pioneer", "scenario=soccer_ball_approach", override]))
