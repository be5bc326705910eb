"""Causal links (paper Fig. 7) on the soccer problem, hand-made plans and the vendored IPC domains."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

from hri_pipeline.planning import (
    CausalLink,
    InvalidPlanError,
    PlanResult,
    derive_causal_links,
    format_causal_links,
    format_plan,
    plan_problem,
)
from hri_pipeline.planning.plan import Atom, Literal, PlanStep

IPC = Path(__file__).parent / "fixtures" / "ipc"
MANIFEST = tomllib.loads((IPC / "domains.toml").read_text())
IPC_DOMAINS = sorted(MANIFEST["domains"])
CLASSICAL = sorted(d for d, e in MANIFEST["domains"].items() if e["kind"] == "classical")
KINDS = {"classical": "classical", "fond-determinised": "fond-det"}


def test_soccer_links_print_like_vhpop(soccer_plan: PlanResult):
    links = derive_causal_links(soccer_plan)
    assert format_causal_links(links).splitlines() == [
        "0 -> (robot pos1) -> 1",
        "0 -> (ball pos2) -> 1",
        "1 -> (atball pos2) -> 2",
        "0 -> (target pos3) -> 2",
        "2 -> (ball pos3) -> goal",
    ]
    assert (1, 2) in links.orderings and links.precedes(1, 2) and not links.precedes(2, 1)
    assert links.provider(2, Literal(Atom("atball", ("pos2",)))) == 1
    assert "Causal links:" in format_plan(soccer_plan, links)


def _plan(steps, init, goal) -> PlanResult:
    return PlanResult("SOLVED_SATISFICING", "hand", 0.0, tuple(steps), frozenset(init), tuple(goal))


P, Q, R = Atom("p"), Atom("q"), Atom("r")


def test_latest_provider_and_threat_ordering():
    # 1 adds p; 2 deletes p (threat); 3 re-adds p; 4 needs p and not q -> provider 3; q from init
    steps = [
        PlanStep(1, "a", (), (), (), frozenset({P})),
        PlanStep(2, "b", (), (), (Literal(P),), frozenset({R}), frozenset({P})),
        PlanStep(3, "c", (), (), (Literal(R),), frozenset({P})),
        PlanStep(4, "d", (), (), (Literal(P), Literal(Q, False))),
    ]
    links = derive_causal_links(_plan(steps, set(), [Literal(R)]))
    assert links.into(4) == (CausalLink(3, Literal(P), 4), CausalLink(0, Literal(Q, False), 4))
    assert links.provider(2, Literal(P)) == 1
    assert (2, 3) in links.orderings  # step 2 threatens 3 -> p -> 4: demoted before 3
    assert links.out_of(2) == (CausalLink(2, Literal(R), 3), CausalLink(2, Literal(R), 5))


def test_unsatisfied_precondition_is_invalid():
    steps = [PlanStep(1, "a", (), (), (Literal(P),))]
    with pytest.raises(InvalidPlanError, match=r"step 1 \(a\): precondition \(p\)"):
        derive_causal_links(_plan(steps, set(), []))
    with pytest.raises(InvalidPlanError, match="goal"):
        derive_causal_links(_plan([], set(), [Literal(Q)]))


def test_causal_link_is_checked():
    with pytest.raises(ValueError, match="precede"):
        CausalLink(2, Literal(P), 1)
    with pytest.raises(ValueError):
        CausalLink(0, P, 1)  # type: ignore[arg-type]


def _check_links(plan: PlanResult) -> None:
    """Every condition has exactly one provider that precedes it, with no deleter in between."""
    links = derive_causal_links(plan)
    consumers = [(s.index, s.preconditions) for s in plan.steps] + [(plan.goal_step, plan.goal)]
    for index, conditions in consumers:
        for lit in conditions:
            providers = [l for l in links.links if l.consumer == index and l.literal == lit]
            assert len(providers) == 1, (index, str(lit))
            link = providers[0]
            assert link.provider < index and links.precedes(link.provider, index)
            if link.provider == 0:
                assert lit.holds_in(plan.initial_state)
            else:
                assert plan.steps[link.provider - 1].makes_true(lit)
            between = plan.steps[link.provider : index - 1]
            assert not any(s.makes_false(lit) for s in between), (str(link), [str(s) for s in between])
            assert not any(s.makes_true(lit) for s in between)  # the latest provider
    for link in links.links:  # threats are ordered outside their link
        for step in plan.steps:
            if step.index not in (link.provider, link.consumer) and step.makes_false(link.literal):
                assert links.precedes(step.index, link.provider) or links.precedes(link.consumer, step.index)


def _param(domain: str):
    entry = MANIFEST["domains"][domain]
    marks = [pytest.mark.slow(reason=entry["slow"])] if "slow" in entry else []
    return pytest.param(domain, marks=marks, id=f"{KINDS[entry['kind']]}-{domain}")


@pytest.mark.parametrize("domain", [_param(d) for d in IPC_DOMAINS])
def test_ipc_domain(domain: str):
    entry = MANIFEST["domains"][domain]
    planner = entry.get("planner", "pyperplan")
    plan = plan_problem(IPC / domain / "domain.pddl", IPC / domain / entry["problem"], planner=planner)
    assert plan.validated and plan.steps and plan.planner == planner
    _check_links(plan)


def _requirements(text: str) -> set[str]:
    text = re.sub(r";[^\n]*", "", text).lower()
    return {r for m in re.finditer(r"\(:requirements([^)]*)\)", text) for r in m.group(1).split()}


def test_manifest_matches_fixtures():
    dirs = sorted(p.name for p in IPC.iterdir() if (p / "domain.pddl").exists())
    assert dirs == IPC_DOMAINS
    for name, entry in MANIFEST["domains"].items():
        assert entry["kind"] in KINDS, name
        assert (IPC / name / entry["problem"]).exists(), name
        assert (IPC / MANIFEST["sources"][entry["source"]]["licence"]).exists(), name


def test_at_least_ten_classical_domains():
    assert len(CLASSICAL) >= 10, CLASSICAL
    assert (IPC / "README.md").exists()
    for name in CLASSICAL:  # classical as shipped: no oneof, no FOND requirement, not determinised
        text = (IPC / name / "domain.pddl").read_text().lower()
        assert "oneof" not in re.sub(r";[^\n]*", "", text), name
        assert ":non-deterministic" not in _requirements(text), name
        assert "determinis" not in text, name
        assert name in (IPC / "README.md").read_text(), name


def test_kitchen_links(kitchen_plan: PlanResult):
    _check_links(kitchen_plan)
