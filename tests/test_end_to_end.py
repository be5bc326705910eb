"""A small end-to-end run of the action_models scenario, and its reuse on a second run."""

import mlflow
import pandas as pd

from hri_pipeline.pipeline.runner import main
from tests.conftest import compose_config


def scenario_table(tmp_path, scenario, artifact):
    """The (first) run of ``scenario`` in the test's MLflow store and a table it logged."""
    client = mlflow.MlflowClient(f"sqlite:///{tmp_path / 'mlflow.db'}")
    run = client.search_runs([client.get_experiment_by_name("hri_pipeline").experiment_id],
                             filter_string=f"tags.scenario = '{scenario}'")[0]
    return run, pd.read_csv(client.download_artifacts(run.info.run_id, artifact, str(tmp_path / scenario)))


def goto_pose_table_one(robot: str, workers: int) -> list[str]:
    """Overrides of a small action_models run: goto_pose's duration model alone, 16 episodes."""
    return [f"robot={robot}", "scenario=action_models", "scenario.actions=[goto_pose]", "scenario.failure_models=false",
            "robot.actions.goto_pose.n_train=16", "collection.chunk_size=8", f"workers={workers}"]


def test_action_models_run_then_reuse(tmp_path, tracking_overrides, capsys):
    overrides = tracking_overrides + goto_pose_table_one("pioneer", workers=2)
    assert main(compose_config(overrides)) == 0
    first = capsys.readouterr().out
    assert "Table I" in first and "goto_pose" in first

    assert main(compose_config(overrides)) == 0
    client = mlflow.MlflowClient(f"sqlite:///{tmp_path / 'mlflow.db'}")
    runs = client.search_runs(
        [client.get_experiment_by_name("hri_pipeline").experiment_id],
        filter_string="tags.scenario = 'action_models'",
        order_by=["attributes.start_time ASC"],
    )
    assert len(runs) == 2
    tables = [
        pd.read_csv(client.download_artifacts(r.info.run_id, "tables/table_I.csv", str(tmp_path / f"t{i}")))
        for i, r in enumerate(runs)
    ]
    assert tables[0]["reused"].tolist() == [False] and tables[1]["reused"].tolist() == [True]
    assert tables[0]["mae_s"].tolist() == tables[1]["mae_s"].tolist()
    assert tables[0]["n"].tolist() == [16]
    # the trained model was registered under the robot-action name, with its rules
    versions = client.search_model_versions("name = 'pioneer-goto_pose-duration'")
    assert len(versions) == 1
    rules = client.download_artifacts(versions[0].run_id, "model_rules.txt", str(tmp_path / "rules"))
    text = open(rules).read()
    assert "IF" in text and "THEN" in text and "[n=" in text


def test_real_robot_proxy_is_labelled_as_a_proxy_beside_the_real_rows(tmp_path, tracking_overrides, capsys):
    assert main(compose_config(tracking_overrides + goto_pose_table_one("pioneer_real", workers=1))) == 0
    out = capsys.readouterr().out
    assert "Table I (pioneer_real, simulated proxy of the real Pioneer (not a real-robot result))" in out
    _, table = scenario_table(tmp_path, "action_models", "tables/table_I.csv")
    assert table["robot"].tolist() == ["pioneer_real"]
    assert table[["paper_n", "paper_mae_s"]].values.tolist() == [[290, 0.32]]  # the paper's real-robot row


def test_collection_stops_once_the_test_error_is_stable(tmp_path, tracking_overrides, capsys):
    overrides = tracking_overrides + [
        "robot=powercube",
        "scenario=action_models",
        "robot.actions.reach.n_train=40",
        "collection.until_stable=true",
        "collection.batch_episodes=8",
        "collection.tolerance=10.0",  # any change counts as stable: stop after patience rounds
        "collection.patience=1",
        "collection.chunk_size=8",
    ]
    assert main(compose_config(overrides)) == 0
    out = capsys.readouterr().out
    row = [line for line in out.splitlines() if line.strip().startswith("powercube")][0]
    assert row.split()[2] == "16"  # two rounds of 8 episodes, not the 40 allowed


def test_b21_reach_model_trains_end_to_end(tmp_path, tracking_overrides, capsys):
    overrides = tracking_overrides + [
        "robot=b21",
        "scenario=action_models",
        "scenario.actions=[reach]",
        "scenario.failure_models=false",
        "robot.actions.reach.n_train=12",
        "collection.chunk_size=6",
    ]
    assert main(compose_config(overrides)) == 0
    row = [line for line in capsys.readouterr().out.splitlines() if line.strip().startswith("b21")][0]
    assert row.split()[1:3] == ["reach", "12"]


SMALL_ASSERTION_MODELS = [
    "robot.actions.approach_ball.n_train=60",
    "robot.actions.approach_ball.n_test=20",
    "robot.actions.goto_pose_near_ball.n_train=40",
    "robot.actions.goto_pose_near_ball.n_test=20",
    "robot.actions.approach_ball_from_subgoal.n_train=40",
    "robot.actions.approach_ball_from_subgoal.n_test=20",
]
"""Small training sets of the failure models subgoal assertion uses in the soccer scenarios."""


def test_ball_approach_with_assertion_runs_end_to_end(tmp_path, tracking_overrides, capsys):
    """Both failure models and goto_pose's duration model train small; asserted approaches
    run a goto_pose_near_ball leg to the refined subgoal first."""
    overrides = tracking_overrides + [
        "robot=pioneer",
        "scenario=soccer_ball_approach",
        "scenario.episodes=8",
        "scenario.figures.trajectories=0",  # no trajectory figures (this once crashed the run)
        *SMALL_ASSERTION_MODELS,
        "robot.actions.goto_pose.n_train=30",
        "collection.chunk_size=20",
        "workers=1",
    ]
    assert main(compose_config(overrides)) == 0
    out = capsys.readouterr().out
    assert "failure model of approach_ball" in out and "failure model of goto_pose_near_ball" in out
    assert "failure model of approach_ball_from_subgoal" in out
    assert "Table III (soccer_ball_approach" in out and "without_assertion -> with_assertion" in out
    run, table = scenario_table(tmp_path, "soccer_ball_approach", "tables/episodes.csv")
    assert run.info.status == "FINISHED"
    figures = [a.path for a in mlflow.MlflowClient(f"sqlite:///{tmp_path / 'mlflow.db'}").list_artifacts(run.info.run_id, "figures")]
    assert not any("trajectories" in f or "asserted_subgoals" in f for f in figures), figures
    assert sorted(table["mode"].unique()) == ["with_assertion", "without_assertion"]
    assert len(table) == 16
    plain = table[table["mode"] == "without_assertion"]
    asserted = table[(table["mode"] == "with_assertion") & (table["subgoals"] > 0)]
    assert (plain["subgoals"] == 0).all() and (plain["n_steps"] == 1).all()  # assertion off: the plain approach
    assert len(asserted) >= 2  # seed 0: 3 of the 8 starts are predicted to fail
    # the leg to the subgoal ran first; the subgoal faces the approach heading (not free)
    assert asserted["step0_goto_pose_near_ball_observed_s"].notna().all()
    assert "free.subgoal0.x" in table.columns and "free.subgoal0.phi" not in table.columns
    done = asserted[asserted["success"]]
    assert (done["n_steps"] == done["subgoals"] + 1).all()  # every subgoal's leg ran, then the approach


def test_soccer_refinement_runs_end_to_end(tmp_path, tracking_overrides, capsys):
    """Plan, train small models, execute greedy and refined on the same episodes, log Table III."""
    overrides = tracking_overrides + [
        "robot=pioneer",
        "scenario=soccer_approach_dribble",
        "scenario.episodes=4",
        "scenario.oracle.episodes=0",
        "~scenario.on_policy",  # the guard as learned from random approaches (tests/pipeline/test_on_policy.py: with it)
        "scenario.figures.trajectories=1",
        "robot.actions.goto_pose.n_train=30",
        "robot.actions.dribble_ball.n_train=30",
        *SMALL_ASSERTION_MODELS,
        "robot.actions.approach_ball_guard.n_train=60",
        "robot.actions.approach_ball_guard.n_test=20",
        "collection.chunk_size=20",
        "workers=1",
    ]
    assert main(compose_config(overrides)) == 0
    out = capsys.readouterr().out
    assert "Causal links" in out and "Table III (soccer_approach_dribble" in out
    run, table = scenario_table(tmp_path, "soccer_approach_dribble", "tables/episodes.csv")
    assert sorted(table["mode"].unique()) == ["greedy", "refined"] and len(table) == 8
    assert table["free.pos2.phi"].between(-3.15, 3.15).all()
    metrics = run.data.metrics
    assert {"compare/refined.improvement", "compare/refined.p_value", "compare/refined.mcnemar_p",
            "compare/refined.all_improvement", "eval/refine_wall_median_s"} <= set(metrics)
    assert metrics["compare/refined.n"] == 4 and 0 < metrics["eval/refine_wall_median_s"]

    # episode 1, picked by hand: the duration models are right about both modes' choices (within
    # 5 %), and refinement's choice is the faster one by more than 10 %; a refinement that
    # chose worse than greedy, or a chain objective that summed the wrong steps, fails here
    episode = table[table["episode"] == 1].set_index("mode")
    assert episode["success"].all()
    assert ((episode["predicted_s"] - episode["duration_s"]).abs() < 0.05 * episode["duration_s"]).all()
    assert episode.loc["refined", "duration_s"] < 0.9 * episode.loc["greedy", "duration_s"]


def small_active_learning(robot: str = "powercube", action: str = "reach") -> list[str]:
    """Overrides of a small active_learning run: 20 episodes per strategy, rounds of 5."""
    return [f"robot={robot}", "scenario=active_learning", "scenario.episodes=20", "scenario.curve_step=5",
            f"robot.actions.{action}.n_train=30", "collection.chunk_size=5", "collection.active.initial_episodes=10",
            "collection.active.batch_episodes=5", "collection.active.pool_size=20", "collection.active.committee_size=3",
            "workers=1"]


def test_active_learning_compares_strategies_on_one_test_set_and_reuses_them(tmp_path, tracking_overrides, capsys):
    overrides = tracking_overrides + small_active_learning()
    assert main(compose_config(overrides)) == 0
    out = capsys.readouterr().out
    assert "Active vs random collection (powercube" in out and "n_random" in out
    run, curves = scenario_table(tmp_path, "active_learning", "tables/reach_learning_curves.csv")
    assert curves["n"].tolist() == [5, 10, 15, 20] * 2 and curves["strategy"].unique().tolist() == ["random", "active"]
    assert curves["mean_duration_s"].nunique() == 1  # both scored on the same (random) test set
    first, second = curves[curves["n"] <= 10].groupby("strategy")["mae_s"].apply(list).values
    assert first == second  # the first 10 (round 0) are the same random episodes
    client = mlflow.MlflowClient(f"sqlite:///{tmp_path / 'mlflow.db'}")
    assert "figures/reach_learning_curves.png" in [a.path for a in client.list_artifacts(run.info.run_id, "figures")]
    summary = pd.read_csv(client.download_artifacts(run.info.run_id, "tables/active_learning.csv", str(tmp_path / "s")))
    assert summary[["action", "target_pct"]].values.tolist() == [["reach", 7.2]]  # the paper's PowerCube row

    assert main(compose_config(overrides)) == 0  # a second run reuses the tracked datasets: same curves
    again = [r for r in client.search_runs([run.info.experiment_id], filter_string="tags.scenario = 'active_learning'")
             if r.info.run_id != run.info.run_id][0]
    pd.testing.assert_frame_equal(curves, pd.read_csv(client.download_artifacts(again.info.run_id, "tables/reach_learning_curves.csv", str(tmp_path / "a"))))


def test_action_models_trains_on_actively_collected_episodes(tmp_path, tracking_overrides, capsys):
    overrides = tracking_overrides + goto_pose_table_one("pioneer", workers=1) + [
        "collection.strategy=active", "collection.active.initial_episodes=8", "collection.active.batch_episodes=4",
        "collection.active.pool_size=12", "collection.active.committee_size=2"]
    assert main(compose_config(overrides)) == 0
    client = mlflow.MlflowClient(f"sqlite:///{tmp_path / 'mlflow.db'}")
    names = {d.dataset.name for r in client.search_runs([client.get_experiment_by_name("hri_pipeline").experiment_id])
             for d in r.inputs.dataset_inputs}
    assert "goto_pose_train_active" in names and "goto_pose_test" in names and "goto_pose_train" not in names
