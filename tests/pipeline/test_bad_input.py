"""Bad input gives a clear error naming the file or field, a non-zero exit code, no traceback."""


from hri_pipeline.pipeline.runner import main
from tests.conftest import compose_config

BAD_DOMAIN = """(define (domain soccer)
  (:requirements :strips)
  (:predicates (robot ?p) (ball ?p)
  (:action approachball :parameters (?from ?to)
"""

UNSOLVABLE = """(define (problem nothing-to-do) (:domain soccer)
  (:objects pos1 pos2 pos3)
  (:init (robot pos1))
  (:goal (ball pos3)))
"""


def run(overrides, tracking_overrides):
    return main(compose_config(tracking_overrides + overrides))


def test_malformed_pddl_names_the_file(tmp_path, tracking_overrides, capsys):
    domain = tmp_path / "broken_domain.pddl"
    domain.write_text(BAD_DOMAIN)
    code = run(["scenario=soccer_approach_dribble", "stages=[plan]", f"scenario.task.pddl.domain={domain}"], tracking_overrides)
    assert code == 3
    assert "broken_domain.pddl" in capsys.readouterr().err


def test_unsolvable_goal_has_its_own_exit_code(tmp_path, tracking_overrides, capsys):
    problem = tmp_path / "unsolvable.pddl"
    problem.write_text(UNSOLVABLE)
    code = run(["scenario=soccer_approach_dribble", "stages=[plan]", f"scenario.task.pddl.problem={problem}"], tracking_overrides)
    assert code == 5
    err = capsys.readouterr().err
    assert "unsolvable" in err and "unsolvable.pddl" in err


def test_unknown_action_is_named(tracking_overrides, capsys):
    code = run(["scenario=action_models", "scenario.actions=[kick_ball]"], tracking_overrides)
    assert code == 2
    err = capsys.readouterr().err
    assert "kick_ball" in err and "goto_pose" in err


def test_missing_model_without_train_stage(tracking_overrides, capsys):
    code = run(["robot=powercube", "scenario=letters", "stages=[evaluate]"], tracking_overrides)
    assert code == 4
    assert "powercube-reach-duration" in capsys.readouterr().err


def test_inverted_sampler_bounds_are_named(tracking_overrides, capsys):
    overrides = ["scenario=action_models", "scenario.actions=[goto_pose]", "robot.actions.goto_pose.n_train=4",
                 "robot.actions.goto_pose.sampler.x={low:2.0,high:-2.0}", "stages=[collect]"]
    assert run(overrides, tracking_overrides) == 2
    assert "robot.actions.goto_pose.sampler.x: inverted bounds" in capsys.readouterr().err


def test_stage_that_the_scenario_does_not_have(tracking_overrides, capsys):
    assert run(["scenario=letters", "robot=powercube", "stages=[plan]"], tracking_overrides) == 2
    assert "not stages of scenario 'letters'" in capsys.readouterr().err


def test_unreachable_tracking_server_stops_before_collection(tmp_path, tracking_overrides, capsys):
    overrides = [o for o in tracking_overrides if not o.startswith("tracking.tracking_uri")]
    code = main(compose_config(overrides + ["tracking.tracking_uri=http://127.0.0.1:9", "robot=powercube"]))
    assert code == 6
    assert "tracking server http://127.0.0.1:9 is not reachable" in capsys.readouterr().err
    assert not any((tmp_path / "data").rglob("*.parquet"))


def test_sqlite_store_in_a_missing_directory_is_a_config_error(tmp_path, tracking_overrides, capsys):
    overrides = [o for o in tracking_overrides if not o.startswith("tracking.tracking_uri")]
    code = main(compose_config(overrides + [f"tracking.tracking_uri=sqlite:///{tmp_path}/nonexistent/dir/x.db"]))
    assert code == 2
    assert f"directory {tmp_path}/nonexistent/dir does not exist" in capsys.readouterr().err
    assert not (tmp_path / "nonexistent").exists()


def test_unwritable_data_dir_is_named_before_the_run_starts(tmp_path, tracking_overrides, capsys):
    overrides = [o for o in tracking_overrides if not o.startswith("data_dir")]
    assert main(compose_config(overrides + ["data_dir=/proc/forbidden"])) == 2
    assert "data_dir=/proc/forbidden is not a writable directory" in capsys.readouterr().err
    assert not (tmp_path / "mlflow.db").exists()  # no MLflow run was started
