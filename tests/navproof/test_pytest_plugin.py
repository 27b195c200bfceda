"""The pytest plugin on a sample project: one item per obligation, verdicts mapped to outcomes."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: A user's controller that never moves: it proves its pause rules, never reaches Forward and
#: stalls in the paper's world.
STILL = """format = "navproof-tree"
version = 1
name = "still"
rules = "Pause"
"""

#: The stall of the paper experiment accepted as a known finding of this controller.
ACCEPT = """format_version = 2
[[accept]]
id = "SIM-PAPER-EXPERIMENT"
variant = "still"
sonar = "ray"
failure = "deadlock"
state = "Pause"
deadlock = "stall"
reason = "a parked robot by design"
"""


@pytest.fixture
def sample(pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch) -> pytest.RunResult:
    """The plugin run on a sample project holding a controller and an acceptance file."""
    monkeypatch.setenv("PYTHONPATH", str(ROOT))  # this worktree's navproof, not an installed one
    pytester.makefile(".toml", still=STILL, accept=ACCEPT)
    only = ["SUP-TOTAL", "SUP-PAUSE-ZONE", "SUP-REACH-FORWARD", "IMPL-EQ-3", "SIM-PAPER-EXPERIMENT"]
    args = ["-p", "navproof.pytest_plugin", "--navproof", "still.toml", "--navproof-accept", "accept.toml"]
    return pytester.runpytest_subprocess(*args, "--navproof-only", *only, "-rs", "-v")


@pytest.mark.slow  # starts another pytest
def test_verdicts_map_to_outcomes(sample: pytest.RunResult) -> None:
    """Proofs pass as PROVED, a sample as NOT REFUTED, a refutation fails, an accepted finding is skipped with its reason."""
    assert sample.parseoutcomes() == {"failed": 1, "skipped": 1, "proved": 2, "not_refuted": 1}
    sample.stdout.fnmatch_lines_random(
        [
            "*SUP-TOTAL?still? PROVED*",
            "*SUP-PAUSE-ZONE?still? PROVED*",
            "*IMPL-EQ-3?-? NOT REFUTED*",
            "*SUP-REACH-FORWARD?still? FAILED*",
            "*SKIPPED*accepted risk: a parked robot by design*",
        ]
    )
