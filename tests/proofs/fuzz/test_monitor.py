"""Closed-loop falsification of user properties: every control period of the campaign's episodes monitored."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from nav_impl.sim.scenario import load_scenario
from proofs.fuzz.monitor import _check, _monitor, obligations, violations
from proofs.records import FuzzDetails, FuzzWitness
from proofs.results import Verdict
from spec.configs import CONFIGS, select
from spec.propfile import PropertyFile

PROPS = """\
format = "navproof-properties"
version = 1

[quantities]
front = { region = [-30, 30] }

[[property]]
id = "USER-NEVER-FORWARD-FAR"
statement = "With the goal more than 1 m away the robot never drives forward (false: it does at once)."
when = { gt = ["rho", 1] }
never = ["Forward"]

[[property]]
id = "USER-NO-FORWARD-NEAR"
statement = "An echo ahead inside the security zone means the command never drives forward."
when = { lt = ["front", { add = ["robot_radius_m", "security_distance_m"] }] }
command = { forbid = ["moves-forward"] }

[[property]]
id = "USER-PAUSES"
statement = "Some input makes the robot pause."
reach = "Pause"
"""

Load = Callable[[str], PropertyFile]


def test_a_run_time_violation_is_refuted_with_a_replaying_scenario(tmp_path: Path, properties_file: Load) -> None:
    """A never claim the robot breaks while driving is refuted; the saved scenario replays and its ticks are flagged."""
    pf = properties_file(PROPS)
    out = _check(pf, "USER-NEVER-FORWARD-FAR", CONFIGS["corrected"], "ray", 5, 0, str(tmp_path), 120.0)
    assert out.verdict is Verdict.refuted and isinstance(out.details, FuzzDetails) and out.details.replayed
    assert isinstance(out.witness, FuzzWitness)
    sc = load_scenario(tmp_path / out.witness.scenario)
    (p,) = [q for q in pf.properties if q.id == "USER-NEVER-FORWARD-FAR"]
    assert violations(_monitor(pf, p, CONFIGS["corrected"]), sc.run(), sc.goal).any()


def test_a_kept_property_is_not_refuted_with_the_episode_count(tmp_path: Path, properties_file: Load) -> None:
    """A command property corrected keeps on every tick is not_refuted, with the episodes it ran."""
    out = _check(properties_file(PROPS), "USER-NO-FORWARD-NEAR", CONFIGS["corrected"], "ray", 5, 0, None, 120.0)
    assert out.verdict is Verdict.not_refuted and isinstance(out.details, FuzzDetails) and out.details.examples == 5


def test_only_run_time_properties_get_campaigns(tmp_path: Path, properties_file: Load) -> None:
    """never and command properties get one campaign per sonar model; a reach property gets none."""
    obs = obligations(select("corrected"), properties_file(PROPS), examples=5, seed=0, sensors=("ray", "cone"), save_dir=None)
    assert sorted(o.id for o in obs) == [
        "USER-NEVER-FORWARD-FAR-SIM-CONE",
        "USER-NEVER-FORWARD-FAR-SIM-RAY",
        "USER-NO-FORWARD-NEAR-SIM-CONE",
        "USER-NO-FORWARD-NEAR-SIM-RAY",
    ]


def test_a_stateful_controller_gets_monitored_campaigns(properties_file: Load) -> None:
    """A stateful controller's never and command properties get campaigns like a memoryless one's."""
    obs = obligations(select("corrected-stateful"), properties_file(PROPS), examples=5, seed=0, sensors=("ray",), save_dir=None)
    assert sorted(o.id for o in obs) == ["USER-NEVER-FORWARD-FAR-SIM-RAY", "USER-NO-FORWARD-NEAR-SIM-RAY"]


TURNS = """\
format = "navproof-properties"
version = 1

[[property]]
id = "USER-NEVER-LEFT"
statement = "The robot never turns left (false: a probe of what the monitor sees)."
when = { ge = ["rho", 0] }
never = ["TurnLeft"]
"""


def test_a_stateful_monitor_decides_from_the_controllers_memory(properties_file: Load) -> None:
    """On a stateful episode the never-TurnLeft monitor flags exactly the ticks the controller turned left."""
    from proofs.fuzz.paper import _under, world_named

    config = CONFIGS["corrected-stateful"]
    # A generated paper world where the latch decides: from the initial memory, a tick-by-tick
    # evaluation would turn otherwise than the controller did on some 60 of its ticks.
    sc = _under(world_named("paper-s0-w1").scenario, config, config.params.v_max_mps)
    ep = sc.run()
    pf = properties_file(TURNS)
    (p,) = pf.properties
    expected = [s == "TurnLeft" for s in ep.states[: ep.ticks]]
    assert any(expected) and violations(_monitor(pf, p, config), ep, sc.goal).tolist() == expected
