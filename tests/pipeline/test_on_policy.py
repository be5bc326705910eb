"""On-policy experience for a failure model (``scenario.on_policy``): rounds of training episodes
run in the modes, their executed steps and perturbed reruns added to the model's data."""

from __future__ import annotations

import math

import mlflow
import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from hri_pipeline.pipeline.errors import ConfigError
from hri_pipeline.pipeline.on_policy import RoundStore, perturbed, round_episodes
from hri_pipeline.pipeline.runner import main
from hri_pipeline.pipeline.scenario_settings import ON_POLICY_FIRST_EPISODE, OnPolicySettings, load_scenario
from tests.conftest import compose_config

SETTINGS = OnPolicySettings(model="approach_ball_guard", skill="approach_ball", episodes=3,
                            perturbation={"phi_g": 0.5, "v_g": 0.2}, wrap=("phi_g",))


def test_a_perturbation_wraps_angles_clips_the_rest_and_moves_nothing_else():
    params = {"x": 1.0, "phi_g": 3.1, "v_g": 0.29}
    moved = [perturbed(params, SETTINGS, {"v_g": (0.0, 0.3)}, np.random.default_rng(k)) for k in range(200)]
    assert all(m["x"] == 1.0 for m in moved)
    assert all(-math.pi <= m["phi_g"] < math.pi and 0.0 <= m["v_g"] <= 0.3 for m in moved)
    assert any(m["phi_g"] < 0 for m in moved)  # past +pi wraps to the other side
    assert any(m["v_g"] == 0.3 for m in moved) and len({m["phi_g"] for m in moved}) == 200
    assert perturbed(params, SETTINGS, {}, np.random.default_rng(7)) == perturbed(params, SETTINGS, {}, np.random.default_rng(7))


def test_rounds_have_disjoint_ids_beyond_every_evaluation():
    first, second = round_episodes(SETTINGS, 0), round_episodes(SETTINGS, 1)
    assert first[0] == ON_POLICY_FIRST_EPISODE and len(first) == 3 and not set(first) & set(second)


def test_a_stored_chunk_is_read_back_only_intact_and_for_its_episodes(tmp_path):
    store = RoundStore(tmp_path, "m", "key")
    frame = pd.DataFrame({"episode": [5, 5, 6], "success": [True, False, True]})
    store.write(0, [5, 6], frame)
    pd.testing.assert_frame_equal(store.read(0, [5, 6]), frame)
    assert store.read(0, [5, 7]) is None and store.read(1, [5, 6]) is None
    path = tmp_path / "m" / "on_policy" / "key" / "chunk_00000.parquet"
    path.write_bytes(path.read_bytes()[:-10])  # torn
    assert store.read(0, [5, 6]) is None


def scenario_of(overrides):
    return load_scenario(OmegaConf.to_container(compose_config(["robot=pioneer", *overrides]).scenario, resolve=True))


@pytest.mark.parametrize("override, message", [
    ("scenario.on_policy.episdes=3", r"scenario\.on_policy\.episdes is not a setting here; did you mean 'episodes'"),
    ("scenario.on_policy.rounds=0", r"scenario\.on_policy\.rounds must be >= 1"),
    ("scenario.on_policy.perturbation.v_g=-0.1", r"scenario\.on_policy\.perturbation\.v_g must be >= 0"),
    ("scenario.on_policy.wrap=[phi]", r"wrap names \['phi'\], which perturbation does not move"),
    ("scenario.on_policy.modes=[refind]", r"on_policy\.modes names \['refind'\]"),
    ("scenario.first_episode=999999950", r"first_episode \+ episodes must stay <= 1000000000"),
])
def test_a_bad_on_policy_setting_names_the_key(override, message):
    with pytest.raises(ConfigError, match=message):
        scenario_of(["scenario=soccer_approach_dribble", override if "+" in override else "++" + override])


TINY = ["robot=pioneer", "scenario=soccer_approach_dribble", "workers=1", "collection.chunk_size=4",
        "scenario.episodes=2", "scenario.oracle.episodes=0", "scenario.figures.trajectories=0",
        "scenario.on_policy.episodes=6", "scenario.on_policy.rounds=2", "scenario.on_policy.repeats=3",
        *[f"robot.actions.{a}.n_train=40" for a in ("goto_pose", "dribble_ball", "approach_ball", "goto_pose_near_ball",
                                                     "approach_ball_from_subgoal", "approach_ball_guard")],
        *[f"robot.actions.{a}.n_test=20" for a in ("goto_pose_near_ball", "approach_ball_from_subgoal", "approach_ball_guard")]]


def test_the_guard_learns_from_the_modes_approaches_and_a_rerun_resumes(tmp_path, tracking_overrides, capsys):
    """Two rounds of 6 training episodes: every approach both modes executed is a row as it ran,
    with 2 reruns that move only the heading and speed; a second run reads every chunk back."""
    assert main(compose_config(tracking_overrides + TINY)) == 0
    assert "On-policy data for approach_ball_guard" in capsys.readouterr().out
    chunks = sorted((tmp_path / "data" / "approach_ball_guard" / "on_policy").glob("*/chunk_*.parquet"))
    assert len(chunks) == 4  # 2 rounds x 2 chunks of <= 4 episodes
    rows = pd.concat([pd.read_parquet(c) for c in chunks], ignore_index=True)
    ids = set(round_episodes(OnPolicySettings("m", "s", episodes=6), 0)) | set(round_episodes(OnPolicySettings("m", "s", episodes=6), 1))
    assert set(rows["episode"]) <= ids and set(rows["mode"]) == {"greedy", "refined"}
    ran = rows[rows["k"] == 0].set_index(["episode", "mode", "step"])
    assert len(ran) >= 12  # each mode approaches the ball in each episode (maybe again after a subgoal)
    for k in (1, 2):
        rerun = rows[rows["k"] == k].set_index(["episode", "mode", "step"])
        assert set(rerun.index) <= set(ran.index) and len(rerun) >= 0.9 * len(ran)
        same = ran.loc[rerun.index]
        for column in ("x", "y", "phi", "v", "x_g", "y_g"):
            assert np.array_equal(rerun[column].to_numpy(), same[column].to_numpy())
        assert not np.allclose(rerun["phi_g"].to_numpy(), same["phi_g"].to_numpy())
        assert rerun["v_g"].between(0.0, 0.3).all()

    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    client = mlflow.MlflowClient(uri)
    run = client.search_runs([client.get_experiment_by_name("hri_pipeline").experiment_id],
                             filter_string="tags.scenario = 'soccer_approach_dribble'")[0]
    table = pd.read_csv(client.download_artifacts(run.info.run_id, "tables/on_policy_approach_ball_guard.csv", str(tmp_path / "t")))
    assert table["round"].tolist() == [0, 1]
    per_round = sorted(len(pd.concat([pd.read_parquet(c) for c in chunks if c.parent == d])) for d in {c.parent for c in chunks})
    assert sorted(table["executed_steps"] + table["reruns"]) == per_round
    added = (table["executed_steps"] + table["reruns"]).tolist()
    assert table["training_rows"].tolist() == [40 + added[0], 40 + added[0] + added[1]]

    stamps = [c.stat().st_mtime_ns for c in chunks]
    assert main(compose_config(tracking_overrides + TINY)) == 0
    assert [c.stat().st_mtime_ns for c in chunks] == stamps  # read back, not run again
    second = client.search_runs([run.info.experiment_id], filter_string="tags.scenario = 'soccer_approach_dribble'",
                                order_by=["attributes.start_time DESC"])[0]
    assert second.info.run_id != run.info.run_id
    same_seed = [k for k in run.data.metrics if k.startswith("eval/") and "wall" not in k]
    assert same_seed and all(second.data.metrics[k] == run.data.metrics[k] for k in same_seed)
    again = pd.read_csv(client.download_artifacts(second.info.run_id, "tables/on_policy_approach_ball_guard.csv", str(tmp_path / "u")))
    pd.testing.assert_frame_equal(again, table)
