"""SENSE-BLIND: the blind gaps between neighbouring beams, on the paper's table and on altered arrays."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from nav_impl.sim.scenario import load_scenario
from nav_impl.sim.sonar import SonarModel, scan, sonar_model
from nav_impl.sim.world import Circle, World
from proofs.records import BlindGap, SymbolicDetails
from proofs.results import Verdict
from proofs.symbolic.blind import check_blind, requirements
from spec.configs import select
from spec.params import Params
from spec.sensors import SensorArray, Sonar

SEED1 = Path(__file__).parents[2] / "scenarios" / "sim-no-collision-corrected-cone-seed1.json"
PARAMS = select("corrected")[0].config.params


def _gaps(params: Params, model: SonarModel) -> tuple[Verdict, tuple[BlindGap, ...]]:
    out = check_blind(30.0, params=params, model=model)
    assert isinstance(out.details, SymbolicDetails)
    return out.verdict, out.details.blind


def _front(gaps: tuple[BlindGap, ...]) -> BlindGap:
    """The gap whose bisector points dead ahead."""
    return next(g for g in gaps if abs(g.direction[1]) < 1e-9 and g.direction[0] > 0)


def _hidden_at(gap: BlindGap, range_m: float) -> float:
    return next(p.radius_m for p in gap.points if p.range_m == range_m)


def _cone(aperture_deg: float) -> SonarModel:
    return sonar_model("cone", aperture_rad=math.radians(aperture_deg))


def test_both_beam_models_are_proved_at_the_paper_table() -> None:
    """SENSE-BLIND-RAY and SENSE-BLIND-CONE are proved at corrected's (Table 1) parameters."""
    obs = requirements(select("corrected")[0])
    assert {o.id for o in obs} == {"SENSE-BLIND-RAY", "SENSE-BLIND-CONE"}
    assert all(o.check(30.0).verdict is Verdict.proved for o in obs)


def test_cone_front_gap_closes_and_side_gaps_open() -> None:
    """With 25 deg cones the gaps of the front beams close ahead; the two 40 deg side gaps stay open."""
    _, gaps = _gaps(PARAMS, sonar_model("cone"))
    kinds = {(g.left, g.right): g.kind for g in gaps}
    assert kinds[(0, 1)] == kinds[(6, 7)] == "opening"
    assert all(kinds[(k, k + 1)] == "closing" for k in range(1, 6))


def test_seed1_pole_lies_in_the_proved_dead_ahead_gap() -> None:
    """The seed-1 cone collision's pole is closer than the range to which the front gap hides its radius."""
    sc = load_scenario(SEED1)
    (pole,) = sc.world.obstacles
    _, gaps = _gaps(sc.params, sc.sonar)
    reach = next(x for x in _front(gaps).reaches if x.radius_m == pole.radius_m)
    assert pole.y_m == 0.0 and pole.x_m - sc.start[0] < reach.hidden_to_m and reach.unseen_in_zone


def test_seed1_collision_reads_nothing_on_any_tick() -> None:
    """Every reading of every tick of the seed-1 collision is range_max: no controller could tell it from an empty world."""
    ep = load_scenario(SEED1).run()
    assert ep.outcome == "collision" and np.all(ep.readings == PARAMS.range_max_m)


def test_hidden_circle_is_missed_by_scan_and_a_larger_one_is_read() -> None:
    """At a tabulated front point scan misses the largest hidden circle shrunk by 1 % and reads it grown by 1 %."""
    model = sonar_model("cone")
    p = next(p for p in _front(_gaps(PARAMS, model)[1]).points if p.range_m == 0.3)
    worlds = [World((Circle(p.x_m, p.y_m, p.radius_m * f),)) for f in (0.99, 1.01)]
    read = [float(np.min(scan(w, (0.0, 0.0, 0.0), PARAMS, model, None))) for w in worlds]
    assert read[0] == PARAMS.range_max_m and read[1] < PARAMS.range_max_m


def test_wider_aperture_shrinks_the_front_gap() -> None:
    """A 30 deg cone hides a smaller circle dead ahead at 0.3 m and closes the front gap nearer than 25 deg."""
    base, wide = _front(_gaps(PARAMS, _cone(25))[1]), _front(_gaps(PARAMS, _cone(30))[1])
    assert _hidden_at(wide, 0.3) < _hidden_at(base, 0.3) and wide.closes_m < base.closes_m


def test_narrower_aperture_opens_the_front_gap() -> None:
    """A 15 deg cone (narrower than the 20 deg between the front axes) leaves the front gap open to range_max."""
    narrow = _front(_gaps(PARAMS, _cone(15))[1])
    assert narrow.kind == "opening" and math.isinf(narrow.closes_m)
    assert _hidden_at(narrow, 0.3) > _hidden_at(_front(_gaps(PARAMS, _cone(25))[1]), 0.3)


def test_one_more_sonar_dead_ahead_shrinks_the_front_blind_region() -> None:
    """A ninth sonar on the axis splits the front gap into two that close nearer and never hide the seed-1 pole's radius."""
    s = PARAMS.sensors.sonars
    extra = Sonar(x_m=0.17, y_m=0.0, height_m=0.215, delta_rad=0.0)
    nine = dataclasses.replace(PARAMS, sensors=SensorArray((*s[:4], extra, *s[4:])))
    verdict, gaps = _gaps(nine, sonar_model("cone"))
    beside = [g for g in gaps if g.left in (3, 4)]  # the two gaps either side of the new sonar
    base = _front(_gaps(PARAMS, sonar_model("cone"))[1])
    assert verdict is Verdict.proved and len(beside) == 2
    assert all(g.closes_m < base.closes_m for g in beside)
    pole = [x.hidden_to_m for g in (base, *beside) for x in g.reaches if x.radius_m == 0.016]
    assert pole[0] > 0.375 and all(math.isnan(h) for h in pole[1:])


def test_a_beam_that_reads_nothing_near_refutes_the_derivation() -> None:
    """When the replay disagrees with the geometry (a 4.9 m minimum range loses every near echo) the verdict is refuted."""
    verdict, _ = _gaps(PARAMS, sonar_model("cone", min_range_m=4.9))
    assert verdict is Verdict.refuted
