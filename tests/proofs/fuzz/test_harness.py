"""The harness's self-checks pass on the shipped simulator and see the ground truth they claim to."""

from __future__ import annotations

import math

from proofs.fuzz.harness import _expected_readings, _unicycle, harness_obligations
from proofs.results import Verdict
from spec.configs import CONFIGS, select

OBS = {ob.id: ob for ob in harness_obligations(select("corrected"))}


def test_harness_checks_run_for_requirement_configurations_only() -> None:
    """The three self-checks run once per requirement configuration (corrected and corrected-stateful in ``all``),
    none for the audits."""
    obs = harness_obligations(select("all"))
    required = {s.config.name for s in select("all") if s.role == "requirement"}
    assert required == {"corrected", "corrected-stateful"}
    assert sorted(ob.id for ob in obs) == sorted(list(OBS) * len(required)) and {ob.variant for ob in obs} == required


def test_the_shipped_simulator_hits_the_pole_at_first_touch() -> None:
    """The known collision is reported at the instant the footprint's front first reaches the pole."""
    assert OBS["HARNESS-SWEPT-CONTACT"].check(60.0).verdict is Verdict.not_refuted


def test_the_shipped_simulator_passes_the_kinematics_check() -> None:
    """Every recorded pose of the room episode is Eq. 2 integrated from the one before."""
    assert OBS["HARNESS-KINEMATICS"].check(60.0).verdict is Verdict.not_refuted


def test_unicycle_integration_matches_a_quarter_circle() -> None:
    """Runge-Kutta of Eq. 2 at v = omega = pi/2 for 1 s ends at (1, 1), a quarter of the unit circle."""
    x, y, th = _unicycle((0.0, 0.0, 0.0), math.pi / 2, math.pi / 2, 1.0)
    assert math.isclose(x, 1.0, abs_tol=1e-9) and math.isclose(y, 1.0, abs_tol=1e-9) and math.isclose(th, math.pi / 2)


def test_expected_readings_come_from_the_mounts() -> None:
    """Facing a wall 1 m ahead of the centre, sensor i reads the distance from its own mount along its axis."""
    from nav_impl.sim.world import Segment, World

    params = CONFIGS["corrected"].params
    got = _expected_readings((0.0, 0.0, 0.0), params, World((Segment(1.0, -50.0, 1.0, 50.0),)))
    for s, d in zip(params.sensors.sonars, got):
        if math.cos(s.delta_rad) > 0.0:
            want = (1.0 - s.x_m) / math.cos(s.delta_rad)
            assert math.isclose(d, min(want, params.range_max_m), abs_tol=1e-12)
