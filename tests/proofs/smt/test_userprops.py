"""User (v, omega) properties (``command`` in a properties file) decided by the command-level backend."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from proofs.records import SmtWitness
from proofs.results import Verdict
from proofs.smt.userprops import _check_command
from spec.configs import CONFIGS
from spec.propfile import PropertyFile

PROPS = """\
format = "navproof-properties"
version = 1

[quantities]
front = { region = [-30, 30] }

[[property]]
id = "USER-NO-FORWARD-NEAR"
statement = "An echo ahead inside the security zone means the command never drives forward."
when = { lt = ["front", { add = ["robot_radius_m", "security_distance_m"] }] }
command = { forbid = ["moves-forward"] }

[[property]]
id = "USER-SLOW-WHEN-FREE"
statement = "A free way ahead keeps the speed at or below 0.1 m/s."
when = { ge = ["front", "op2_m"] }
command = { speed_at_most = 0.1 }
"""

Load = Callable[[str], PropertyFile]


def test_a_broken_speed_bound_is_refuted_with_the_real_command(tmp_path: Path, properties_file: Load) -> None:
    """corrected cruises faster than 0.1 m/s with the way ahead free; the witness reports its real v, not the monitor's."""
    out = _check_command(properties_file(PROPS), "USER-SLOW-WHEN-FREE", CONFIGS["corrected"], 60.0)
    assert out.verdict is Verdict.refuted and isinstance(out.witness, SmtWitness) and out.witness.command is not None
    v = out.witness.command.scalar_v_mps
    assert 0.1 < abs(v) <= CONFIGS["corrected"].params.v_max_mps, v


def test_a_kept_motion_ban_is_proved(tmp_path: Path, properties_file: Load) -> None:
    """An echo ahead in the zone means v <= 0 for every double input of the sonar domain: z3 proves it."""
    out = _check_command(properties_file(PROPS), "USER-NO-FORWARD-NEAR", CONFIGS["corrected"], 120.0)
    assert out.verdict is Verdict.proved, out.message
