"""Every option of every config group composes; bad values fail before any work starts."""

import re
import subprocess
import sys

import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

from hri_pipeline.pipeline.config_checks import check_config
from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.scenario_settings import load_scenario
from hri_pipeline.pipeline.tasks import flatten_belief
from tests.conftest import CONF, compose_config, subprocess_env

GROUPS = ["robot", "scenario", "learner", "classifier", "optimizer", "planner", "tracking", "executor"]


def options(group):
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


@pytest.mark.parametrize("group,option", [(g, o) for g in GROUPS for o in options(g)])
def test_every_group_option_composes_and_passes_checks(group, option):
    cfg = compose_config([f"{group}={option}"])
    check_config(cfg)
    assert cfg[group] is not None
    if group == "scenario":  # every scenario file reads into its typed settings
        assert load_scenario(OmegaConf.to_container(cfg.scenario, resolve=True)).name == option


@pytest.mark.parametrize("option", options("learner") + options("classifier"))
def test_learners_instantiate_as_estimators(option):
    group = "classifier" if option in options("classifier") else "learner"
    estimator = instantiate(compose_config([f"{group}={option}"])[group])
    assert hasattr(estimator, "fit") and hasattr(estimator, "get_params")


@pytest.mark.parametrize("option", options("optimizer"))
def test_optimizers_instantiate(option):
    assert hasattr(instantiate(compose_config([f"optimizer={option}"]).optimizer), "minimize")


SKILL_BOUND_FEATURES = {"turn_drive_turn": "dribble_ball"}
"""Feature spaces that read their rates from the skill beside them, and an action whose skill has them."""


@pytest.mark.parametrize("option", options("features"))
def test_feature_spaces_compose_into_an_action(option):
    action = SKILL_BOUND_FEATURES.get(option, "goto_pose")
    cfg = compose_config([f"features@robot.actions.{action}.features={option}"])
    features = instantiate(cfg.robot.actions[action].features)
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
    ("scenario.checks.approach_ball.failure_cost_s=-30", "scenario.checks.approach_ball.failure_cost_s must be >= 0"),
    ("scenario.checks.approach_ball.min_success_probability=high", "scenario.checks.approach_ball.min_success_probability must be a number"),
    ("scenario.checks.approach_ball.min_success_probability=1.5", "scenario.checks.approach_ball.min_success_probability must be <= 1.0"),
    ("scenario.assertions.approach.leg_subgoals=-1", "scenario.assertions.approach.leg_subgoals must be >= 0"),
    ("+scenario.min_sucess_probability=0.5", "scenario.min_sucess_probability is not a setting here"),
    ("+scenario.checks.approach_ball.min_sucess_probability=0.5", "did you mean 'min_success_probability'"),
    ("scenario.modes.with_assertion.assertion=approch", "assertion 'approch' is not one of the assertions"),
    ("scenario.modes.with_assertion.parameters=lazy", "scenario.modes.with_assertion.parameters must be one of"),
    ("scenario.baseline=greedy", "baseline 'greedy' is not one of the modes"),
    ("+scenario.modes.with_assertion.risk_over_greedy_s=-0.1", "scenario.modes.with_assertion.risk_over_greedy_s must be >= 0"),
    ("scenario.retry_penalty_s=0", "scenario.retry_penalty_s must be > 0.0"),
    ("+scenario.assertions.approach.models_from_subgoal={dribble_ball:{action:dribble_ball}}",
     "models_from_subgoal names ['dribble_ball']: only steps of ['approach_ball'"),
])
def test_bad_scenario_settings_are_named(override, message):
    cfg = compose_config(["robot=pioneer", "scenario=soccer_ball_approach", override])
    with pytest.raises(ConfigError, match=re.escape(message)):
        load_scenario(OmegaConf.to_container(cfg.scenario, resolve=True))


def test_every_range_of_a_belief_sampler_is_one_override_away():
    cfg = compose_config(["robot=b21", "scenario=kitchen_two_cups", "scenario.task.belief_sampler.table_b.y={low:-1.0,high:0.0}"])
    scenario = load_scenario(OmegaConf.to_container(cfg.scenario, resolve=True))
    assert flatten_belief(scenario.task.belief_sampler)["table_b.y"] == {"low": -1.0, "high": 0.0}


@pytest.mark.parametrize("robot,scenario", [("pioneer", "kitchen_two_cups"), ("b21", "soccer_approach_dribble"), ("pioneer", "letters")])
def test_cli_scenario_on_the_wrong_robot_fails_before_work_naming_the_robot_it_needs(tmp_path, robot, scenario):
    needed = {"kitchen_two_cups": "b21", "soccer_approach_dribble": "pioneer", "letters": "powercube"}[scenario]
    result = run_cli(f"robot={robot}", f"scenario={scenario}", f"data_dir={tmp_path / 'data'}", cwd=tmp_path)
    assert result.returncode == 2
    assert f"scenario '{scenario}' needs robot={needed}, got robot={robot}" in result.stderr
    assert not (tmp_path / "data").exists() and not (tmp_path / "mlflow.db").exists()


def test_models_from_subgoal_are_keyed_by_skill_and_assertion():
    cfg = compose_config(["robot=pioneer", "scenario=soccer_approach_dribble",
                          "+scenario.assertions.approach.models_from_subgoal={approach_ball:{action:approach_ball_from_subgoal}}"])
    scenario = load_scenario(OmegaConf.to_container(cfg.scenario, resolve=True))
    (key, entry), = scenario.subgoal_models().items()
    assert key == "approach_ball@approach" and entry.action == "approach_ball_from_subgoal" and not entry.features
    plain = load_scenario(OmegaConf.to_container(compose_config(["robot=pioneer", "scenario=soccer_approach_dribble"]).scenario, resolve=True))
    assert plain.subgoal_models() == {}  # off by default
