"""The kitchen plans executed in simulation with the configured B21: every cup of the
two-cup plan ends upright on its delivery spot, also where table a stands right behind table b
(every drive between them goes around b)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from hydra.utils import instantiate

from hri_pipeline.pipeline.execution import execute_plan
from hri_pipeline.pipeline.modes import Mode
from hri_pipeline.pipeline.tasks import flatten_belief
from hri_pipeline.planning import instantiate as instantiate_plan
from hri_pipeline.planning import load_bindings, plan_problem
from tests.conftest import REPO, compose_config

KITCHEN = REPO / "pddl" / "kitchen"


@pytest.fixture(scope="module")
def b21():
    cfg = compose_config(["robot=b21"]).robot
    world = instantiate(cfg.world, _convert_="all")
    skills = {name: instantiate(cfg.actions[name].skill, _convert_="all") for name in ("navigate", "pick_up", "put_down")}
    yield world, skills
    world.close()


def _stand(belief: dict, table: str, items: list[str]) -> dict[str, float]:
    """In front of the table, 0.75 m back from the middle of the items, facing +y."""
    x = float(np.mean([belief[f"{i}.x"] for i in items]))
    return {"x": x, "y": belief[f"{table}.y"] - 0.75, "phi": 0.5 * math.pi}


def _shifted(belief: dict, table: str, items: list[str], x: float, y: float) -> dict:
    """The belief with ``table`` and the items on it moved to put the table at (x, y)."""
    dx, dy = x - belief[f"{table}.x"], y - belief[f"{table}.y"]
    moved = {f"{n}.{a}": belief[f"{n}.{a}"] + d for n in [table, *items] for a, d in (("x", dx), ("y", dy))}
    return {**belief, **moved}


EXAMPLE = {k: float(v) for k, v in flatten_belief(yaml.safe_load((REPO / "scenarios" / "kitchen_two_cups.yaml").read_text())["task"]["example_belief"]).items()}
BEHIND = _shifted(_shifted(EXAMPLE, "table_a", ["cup1", "cup2"], 0.0, 1.9), "table_b", ["spot_b1", "spot_b2"], 0.2, -0.35)


@pytest.mark.parametrize("belief", [EXAMPLE, BEHIND], ids=["side_by_side", "a_behind_b"])
def test_two_cup_plan_delivers_both_cups(b21, belief):
    world, skills = b21
    planned = plan_problem(KITCHEN / "domain.pddl", KITCHEN / "two_cups.pddl")
    parameters = {name: tuple(skill.parameter_names) for name, skill in skills.items()}
    plan = instantiate_plan(planned, load_bindings(KITCHEN / "bindings.yaml"), belief, parameters)
    stands = {f"base_{t}{i}": _stand(belief, f"table_{t}", [item]) for t, items in (("a", ["cup1", "cup2"]), ("b", ["spot_b1", "spot_b2"]))
              for i, item in enumerate(items, start=1)}
    values = {name: stands[name.split(".")[0]][name.split(".")[1]] for name in plan.free_names}
    zero = {name: (lambda columns: np.zeros(len(next(iter(columns.values()))))) for name in skills}

    outcome = execute_plan(world, skills, plan, Mode("stands", "fixed"), zero, None, np.random.default_rng(3),
                           np.random.default_rng(4), pinned=values, belief=belief)

    assert [s.skill for s in outcome.steps] == ["navigate", "pick_up", "navigate", "put_down"] * 2
    assert outcome.success, [(s.skill, s.failure) for s in outcome.steps]
    assert world.held_cup is None
    for cup, spot in (("cup1", "spot_b1"), ("cup2", "spot_b2")):
        bottom = world.cup_bottom(cup)
        assert math.hypot(bottom[0] - belief[f"{spot}.x"], bottom[1] - belief[f"{spot}.y"]) < 0.03, cup
        assert bottom[2] == pytest.approx(world.table_top_height_m, abs=0.01)
        assert world.cup_tilt_rad(cup) < 0.05
