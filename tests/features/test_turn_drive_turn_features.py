"""Turn-drive-turn features: the dribble plan's nominal time, by hand, against the controller's
own plan, bound to the Pioneer's skill and world, and worth its column on held-out dribbles."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

from hri_pipeline.executors import LocalExecutor
from hri_pipeline.features import PoseFeatures, TurnDriveTurnFeatures
from hri_pipeline.pipeline.collection import collect
from hri_pipeline.pipeline.episodes import CollectionSpec
from hri_pipeline.skills.approach_ball import robot_goal_behind_ball
from hri_pipeline.skills.dribble_ball import DribbleBall
from tests.conftest import compose_config

NAMES = ("x", "y", "phi", "v", "x_g", "y_g", "phi_g", "v_g")


def tasks(*rows: tuple[float, ...]) -> dict[str, np.ndarray]:
    return {name: np.array([row[k] for row in rows], dtype=float) for k, name in enumerate(NAMES)}


def test_nominal_time_of_a_straight_dribble_and_of_its_pivots():
    """3 m straight ahead at 0.8 m/s with 0.5 m/s^2 both ways: 3 / 0.8 + 0.8 / 0.5 = 5.35 s. A
    goal heading turned by pi/2 adds a pivot at 0.3 rad/s ramped at 1.5 rad/s^2: pi/2 / 0.3 +
    0.2 s. A start at 0.4 m/s first brakes (0.8 s) and stops 0.16 m further on."""
    features = TurnDriveTurnFeatures(centre_to_ball_m=0.4, top_speed_mps=0.8, accel_mps2=0.5,
                                     pivot_omega_radps=0.3, pivot_alpha_radps2=1.5)
    nominal = features.nominal_s(tasks(
        (0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0, 2.6, -0.4, -math.pi / 2, 0.0),  # the same centres, arriving turned right
        (0.0, 0.0, 0.0, 0.4, 3.16, 0.0, 0.0, 0.0),
    ))
    assert nominal == pytest.approx([5.35, 5.35 + math.pi / 2 / 0.3 + 0.2, 0.8 + 5.35], abs=1e-9)
    short = features.nominal_s(tasks((0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)))  # 1 m never reaches 0.8 m/s
    assert short == pytest.approx([2.0 * math.sqrt(1.0 / 0.5)])
    X = features.transform(tasks((0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0)))
    assert features.names == PoseFeatures(turn_features=True).names + ("nominal_s",)
    assert X.shape == (1, len(features.names)) and X[0, -1] == pytest.approx(5.35)


def test_nominal_time_is_the_dribble_controllers_own_plan():
    """Over random dribbles the closed form is the duration the controller plans (its speed
    profile is sampled every 10 cm, hence a few ms apart)."""
    skill = DribbleBall(arcs=False, v_max_mps=0.8, a_max_mps2=0.5, pivot_omega_radps=0.3, pivot_alpha_radps2=1.5)
    hold_m = 0.38
    features = TurnDriveTurnFeatures(hold_m, 0.8, 0.5, 0.3, 1.5)
    rng = np.random.default_rng(3)
    rows = [(*rng.uniform(-3, 3, 2), rng.uniform(-np.pi, np.pi), rng.uniform(0, 0.3),
             *rng.uniform(-3, 3, 2), rng.uniform(-np.pi, np.pi), 0.0) for _ in range(200)]
    planned = []
    for x, y, phi, v, x_g, y_g, phi_g, v_g in rows:
        skill.controller.reset(v)
        start = (x - hold_m * math.cos(phi), y - hold_m * math.sin(phi), phi, v)
        planned.append(skill.controller.choose_start(start, robot_goal_behind_ball(x_g, y_g, phi_g, v_g, hold_m)))
    gap_s = features.nominal_s(tasks(*rows)) - np.array(planned)
    assert np.abs(gap_s).max() < 0.05 and abs(gap_s.mean()) < 0.01


def test_the_pioneer_dribble_features_use_the_skill_s_rates_and_the_world_s_hold_distance():
    robot = compose_config(["robot=pioneer"]).robot
    features = instantiate(robot.actions.dribble_ball.features, _convert_="all")
    skill = robot.actions.dribble_ball.skill
    assert (features.top_speed_mps, features.accel_mps2, features.pivot_omega_radps, features.pivot_alpha_radps2) == (
        skill.v_max_mps, skill.a_max_mps2, skill.pivot_omega_radps, skill.pivot_alpha_radps2)
    with instantiate(robot.world) as world:
        assert features.centre_to_ball_m == pytest.approx(world.hold_distance_m, abs=1e-3)


@pytest.mark.parametrize("bad", [{"top_speed_mps": 0.0}, {"pivot_alpha_radps2": -1.0}, {"centre_to_ball_m": -0.1}])
def test_bad_rates_are_refused_by_name(bad):
    rates = dict(centre_to_ball_m=0.38, top_speed_mps=0.8, accel_mps2=0.5, pivot_omega_radps=0.3, pivot_alpha_radps2=1.5)
    with pytest.raises(ValueError, match=next(iter(bad))):
        TurnDriveTurnFeatures(**{**rates, **bad})


def test_the_nominal_time_makes_the_dribble_model_more_accurate_on_held_out_dribbles(tmp_path):
    """pybullet dribbles of the Pioneer's own skill and sampler: the model tree of the run's
    settings, with and without the column, on the same 240 training and 80 held-out dribbles."""
    cfg = compose_config(["robot=pioneer"])
    action = OmegaConf.to_container(cfg.robot.actions.dribble_ball, resolve=True)
    spec = CollectionSpec("dribble_ball", OmegaConf.to_container(cfg.robot.world, resolve=True), action["skill"],
                          action["sampler"], seed=11, chunk_size=40)
    train, test = (collect(spec, part, n, tmp_path, LocalExecutor(2), show_progress=False)
                   for part, n in (("train", 240), ("test", 80)))
    train, test = train[train["success"]], test[test["success"]]
    learner = OmegaConf.to_container(cfg.learner, resolve=True)

    def held_out_mae(features) -> float:
        model = instantiate(learner, _convert_="all").fit(features.transform(train), train["duration_s"].to_numpy())
        return float(np.mean(np.abs(model.predict(features.transform(test)) - test["duration_s"].to_numpy())))

    with_nominal = held_out_mae(instantiate(action["features"], _convert_="all"))
    without = held_out_mae(PoseFeatures(mirror=True, turn_features=True))
    print(f"held-out MAE {without:.3f} s -> {with_nominal:.3f} s (mean {test['duration_s'].mean():.1f} s, n {len(test)})")
    assert len(test) >= 70
    assert with_nominal < 0.8 * without
