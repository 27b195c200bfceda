"""Closed-loop falsification of a black box in the reference simulator."""

from __future__ import annotations

import json

from nav_impl.sim.episode import run_episode
from nav_impl.sim.kinematics import Pose
from nav_impl.sim.sonar import sonar_model
from nav_impl.sim.world import Circle, World
from proofs.blackbox.adapter import BlackBoxController
from proofs.blackbox.falsify import falsify_property
from proofs.blackbox.function import black_box
from proofs.fuzz.campaign import FUZZ_LIMITS
from proofs.results import Verdict
from spec.params import CORRECTED


def straight(readings: tuple[float, ...], goal: tuple[float, float], pose: Pose) -> tuple[float, float]:
    """Full speed ahead, whatever the sonar says."""
    return 0.3, 0.0


def test_function_sees_the_simulators_pose() -> None:
    """The pose the function is given each tick is the episode's recorded pose, bit for bit."""

    def arcing(readings: tuple[float, ...], goal: tuple[float, float], pose: Pose) -> tuple[float, float]:
        return 0.2, 0.3

    adapter = BlackBoxController(black_box(arcing, CORRECTED), (0.0, 0.0, 0.1), (3.0, 1.0))
    world = World((Circle(-3.0, -3.0, 0.2),))
    ep = run_episode(adapter, world, (0.0, 0.0, 0.1), (3.0, 1.0), sonar_model("ray"), limits=FUZZ_LIMITS)  # type: ignore[arg-type]
    assert ep.ticks > 10 and [tuple(p) for p in ep.poses[: ep.ticks]] == adapter.seen


def test_blind_driver_is_refuted_with_a_replayed_collision() -> None:
    """A function that ignores its sonar collides in some generated world, and the episode replays."""
    r = falsify_property(black_box(straight, CORRECTED, "straight"), "SIM-NO-COLLISION", examples=20)
    assert r.verdict is Verdict.refuted and r.witness is not None and r.witness.replayed
    assert json.loads(r.witness.episode)["outcome"] == "collision"


def test_exception_inside_an_episode_is_a_finding() -> None:
    """A function that raises once an obstacle is near is refuted with the input that raised."""

    def nervous(readings: tuple[float, ...], goal: tuple[float, float], pose: Pose) -> tuple[float, float]:
        if min(readings) < 1.0:
            raise RuntimeError("too close")
        return 0.3, 0.0

    r = falsify_property(black_box(nervous, CORRECTED, "nervous"), "SIM-NO-COLLISION", examples=20)
    assert r.verdict is Verdict.refuted and r.witness is not None and "RuntimeError" in r.witness.problem
    assert min(r.witness.readings) < 1.0


def test_search_that_finds_nothing_is_not_refuted_with_its_count() -> None:
    """A campaign without a counterexample says not_refuted and how many episodes it ran."""

    def still(readings: tuple[float, ...], goal: tuple[float, float], pose: Pose) -> tuple[float, float]:
        return 0.0, 0.0

    r = falsify_property(black_box(still, CORRECTED, "still"), "SIM-NO-COLLISION", examples=5)
    assert r.verdict is Verdict.not_refuted and r.examples == 5 and "reference simulator" in r.message
