"""Campaigns: a refutation comes with a saved scenario that replays; a failed search is not_refuted."""

from __future__ import annotations

import json
import math
import re
import time
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from nav_impl.fast import run_episode
from nav_impl.sim.episode import Episode
from nav_impl.sim.scenario import load_scenario
from proofs.fuzz import campaign, obligations, paper_obligations
from proofs.fuzz.campaign import PROPERTIES, Property, run_campaign
from proofs.records import FuzzDetails, FuzzWitness, SimDetails
from proofs.results import Result, Verdict
from proofs.run.acceptance import DEFAULT_FILE, load_acceptances
from spec.configs import CONFIGS, select
from spec.errors import InputError

CORRECTED = CONFIGS["corrected"]


def test_thin_poles_refute_no_collision(tmp_path: Path) -> None:
    """With the ray model, thin poles give a collision; the shrunk scenario is saved and replays bit for bit."""
    out = run_campaign(
        "SIM-NO-COLLISION", CORRECTED, "ray", examples=20, seed=0, budget_s=120, save_dir=str(tmp_path), families=("poles",)
    )
    assert out.verdict is Verdict.refuted and isinstance(out.details, FuzzDetails) and out.details.replayed
    assert isinstance(out.witness, FuzzWitness)
    sc = load_scenario(tmp_path / out.witness.scenario)
    ep = sc.run()
    assert sc.expected is not None and ep.outcome == sc.expected.outcome == "collision"
    assert ep.digest() == sc.expected.digest


def test_a_search_that_finds_nothing_is_not_refuted() -> None:
    """A property no episode can fail ends not_refuted with the number of examples tried, never proved."""
    never = Property("SIM-NEVER", "never fails", False, lambda ep, f: False, lambda ep, f, case, params: 0.0)
    out = run_campaign(never, CORRECTED, "ray", examples=4, seed=1, budget_s=60, save_dir=None, families=("clutter",))
    assert out.verdict is Verdict.not_refuted and isinstance(out.details, FuzzDetails)
    assert out.details.examples == 4 and "not a proof" in out.message


def test_counterexample_without_save_dir_is_embedded() -> None:
    """Without a save folder the scenario document travels in the details, and still replays."""
    out = run_campaign(
        "SIM-NO-COLLISION", CORRECTED, "ray", examples=20, seed=0, budget_s=120, save_dir=None, families=("poles",)
    )
    assert out.verdict is Verdict.refuted and isinstance(out.details, FuzzDetails) and out.details.replayed
    assert json.loads(out.details.scenario_json)["expected"]["outcome"] == "collision"


def test_obligations_per_configuration_and_sensor() -> None:
    """Two campaigns per (configuration, sonar model), kind fuzz, roles from the selection."""
    obs = obligations(select("all"), examples=5, seed=0, sensors=["ray", "cone"], save_dir=None)
    assert len(obs) == len(CONFIGS) * 2 * 2 and {o.kind for o in obs} == {"fuzz"}
    assert {o.id for o in obs} == {"SIM-NO-COLLISION-RAY", "SIM-NO-DEADLOCK-RAY", "SIM-NO-COLLISION-CONE", "SIM-NO-DEADLOCK-CONE"}
    ours = {c for c, cfg in CONFIGS.items() if cfg.ours}
    assert {(o.variant, o.role) for o in obs} == {(c, "requirement") for c in ours} | {
        (c, "audit") for c in CONFIGS if c not in ours
    }


@pytest.mark.parametrize("kwargs", [{"examples": 0}, {"seed": -1}, {"sensors": ["lidar"]}])
def test_bad_campaign_arguments(kwargs: dict) -> None:
    """Non-positive examples, a negative seed or an unknown sonar model are input errors."""
    args = {"examples": 5, "seed": 0, "sensors": ["ray"], "save_dir": None, **kwargs}
    with pytest.raises(InputError):
        obligations(select("corrected"), **args)


def test_paper_experiment_details() -> None:
    """The paper run reports time, final pose and clearance beside the paper's numbers, JSON-ready and small."""
    [ob] = paper_obligations(select("corrected"))
    out = ob.check(60.0)
    r = Result(ob.id, ob.kind, ob.variant, ob.role, out.verdict, 0.0, ob.statement, out.witness, out.message, out.details)
    d = r.details
    assert isinstance(d, SimDetails) and d.time_s > 0 and len(d.final_pose) == 3 and d.min_clearance_m >= 0
    assert d.paper_time_s == 72.0 and d.paper_final_pose == (5.466, 3.496, 3.066)
    assert len(d.series.t_s) <= 300 and len(json.dumps(r.to_json()["details"])) < 60_000
    assert r.verdict in (Verdict.refuted, Verdict.not_refuted)


@pytest.mark.slow
@pytest.mark.parametrize("prop", ["SIM-NO-COLLISION", "SIM-NO-DEADLOCK"])
def test_default_campaign_refutes_corrected_with_the_ray_model(prop: str, tmp_path: Path) -> None:
    """The full default campaign (100 examples, every family) refutes corrected under the ray model, replayably."""
    out = run_campaign(prop, CORRECTED, "ray", examples=100, seed=0, budget_s=600, save_dir=str(tmp_path))
    assert out.verdict is Verdict.refuted and isinstance(out.details, FuzzDetails) and out.details.replayed
    assert isinstance(out.witness, FuzzWitness)
    sc = load_scenario(tmp_path / out.witness.scenario)
    assert sc.expected is not None and sc.run().digest() == sc.expected.digest


def test_every_seed_refuting_is_a_stable_verdict() -> None:
    """A property every episode near an obstacle fails is refuted at each seed searched, and the record says stable."""
    always = Property(
        "SIM-ALWAYS", "fails near anything", False, lambda ep, f: math.isfinite(ep.min_clearance_m), lambda ep, f, c, params: 0.0
    )
    out = run_campaign(always, CORRECTED, "ray", examples=3, seed=5, seeds=3, budget_s=120, save_dir=None, families=("clutter",))
    assert out.verdict is Verdict.refuted and isinstance(out.details, FuzzDetails)
    st = out.details.stability
    assert st is not None and st.stable and st.refuted == 3 and st.seeds == (5, 6, 7)
    assert "stable: refuted at 3/3 seeds" in out.message


def test_a_seed_dependent_verdict_says_its_rate() -> None:
    """A refutation at some seeds only is seed-dependent: the record, the table's verdict and the message give the rate."""
    from proofs.records import SeedRun, SeedStability
    from proofs.render.table import verdict_text

    st = SeedStability.of(
        50, tuple(SeedRun(s, Verdict.refuted if s in (0, 4, 7) else Verdict.not_refuted, 50) for s in range(10))
    )
    assert not st.stable and st.rate() == "refuted at 3/10 seeds" and "seed-dependent" in st.line() and "(0, 4, 7)" in st.line()
    out = run_campaign(
        "SIM-NO-COLLISION", CORRECTED, "ray", examples=2, seed=0, budget_s=60, save_dir=None, families=("clutter",)
    )
    assert isinstance(out.details, FuzzDetails)
    details = replace(out.details, stability=st)
    r = Result(
        "SIM-NO-COLLISION-RAY", "fuzz", "corrected", "requirement", out.verdict, 0.0, "s", out.witness, out.message, details
    )
    assert verdict_text(r) == f"{out.verdict.value} (3/10 seeds)"


def test_one_seed_campaign_has_no_stability_record() -> None:
    """A campaign at one seed makes no claim about other seeds."""
    out = run_campaign(
        "SIM-NO-COLLISION", CORRECTED, "ray", examples=2, seed=0, budget_s=60, save_dir=None, families=("clutter",)
    )
    assert isinstance(out.details, FuzzDetails) and out.details.stability is None


def test_no_accepted_reason_claims_a_model_finds_no_collision() -> None:
    """No reason in the shipped accept file claims a sonar model finds no collision (campaigns refute that at some seeds)."""
    root = Path(__file__).resolve().parents[3]
    claim = re.compile(r"\b(no|never an?|without)\s+(collision|contact)", re.IGNORECASE)
    reasons = [a.reason for a in load_acceptances(root / DEFAULT_FILE)]
    assert reasons and not [r for r in reasons if claim.search(r)]


def _wall_touch() -> Property:
    """SIM-NO-COLLISION with the guided arm over the planted wall box only."""
    base = PROPERTIES["SIM-NO-COLLISION"]
    return replace(base, id="SIM-WALL-TOUCH", boxes=("wall end at a front corner",))


def test_the_guided_arm_refutes_where_hypothesis_found_nothing(tmp_path: Path) -> None:
    """At a seed whose one hypothesis example does not collide, the guided arm finds a wall collision; it is saved and replays."""
    out = run_campaign(
        _wall_touch(),
        CORRECTED,
        "ray",
        examples=1,
        seed=2,
        budget_s=120,
        save_dir=str(tmp_path),
        families=("clutter",),
        guided=120,
    )
    assert out.verdict is Verdict.refuted and isinstance(out.details, FuzzDetails) and out.details.replayed
    assert isinstance(out.witness, FuzzWitness) and out.witness.family == "one_wall" and "guided arm" in out.message
    assert out.details.examples > 1
    sc = load_scenario(tmp_path / out.witness.scenario)
    assert sc.expected is not None and sc.run().digest() == sc.expected.digest


def test_the_guided_arm_draws_the_same_points_at_the_same_seed() -> None:
    """Two runs of one campaign at one seed with the guided arm give the same counterexample document."""
    runs = [
        run_campaign(
            _wall_touch(), CORRECTED, "ray", examples=1, seed=2, budget_s=120, save_dir=None, families=("clutter",), guided=120
        )
        for _ in range(2)
    ]
    docs = [r.details.scenario_json for r in runs if isinstance(r.details, FuzzDetails)]
    assert len(docs) == 2 and docs[0] and docs[0] == docs[1]


def test_running_out_of_time_while_shrinking_still_reports_the_counterexample(monkeypatch: pytest.MonkeyPatch) -> None:
    """When the time budget ends during shrinking, the campaign is refuted with its replayed counterexample, not an error."""
    late = [0.0]
    monkeypatch.setattr(campaign, "time", SimpleNamespace(process_time=lambda: time.process_time() + late[0]))

    def late_after_a_collision(*args: Any, **kwargs: Any) -> Episode:
        ep = run_episode(*args, **kwargs)
        if ep.outcome == "collision":
            late[0] = 1e6  # the clock jumps past the budget: every later example is answered from memory
        return ep

    out = run_campaign(
        "SIM-NO-COLLISION",
        CORRECTED,
        "ray",
        examples=20,
        seed=0,
        budget_s=600.0,
        save_dir=None,
        families=("poles",),
        runner=late_after_a_collision,
    )
    assert out.verdict is Verdict.refuted and isinstance(out.details, FuzzDetails) and out.details.replayed, out.message
