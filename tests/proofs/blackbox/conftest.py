"""Shared black boxes of the black-box tests: the shipped example, copies with one deliberate bug."""

from __future__ import annotations

from pathlib import Path

import pytest

from proofs.blackbox.function import BlackBox, black_box, load_function
from spec.params import CORRECTED

EXAMPLE = Path(__file__).resolve().parents[3] / "navproof" / "examples" / "blackbox_decide.py"

#: One-line bugs planted in a copy of the example: the line as shipped and as broken.
BUGS = {
    # The security-zone stop is gone: the robot drives on with an echo inside R + D_s.
    "no-zone-stop": ("    if Dmin < ZONE:\n", "    if Dmin < 0.0:\n"),
    # The stop on an invalid reading still turns a little: the robot creeps round on a broken sonar.
    "creeping-stop": ("    if not valid:\n        return 0.0, 0.0\n", "    if not valid:\n        return 0.0, 0.05\n"),
}


def bugged(tmp_path: Path, bug: str) -> BlackBox:
    """A copy of the example with ``bug`` planted, loaded from its file."""
    shipped, broken = BUGS[bug]
    text = EXAMPLE.read_text()
    assert text.count(shipped) == 1, bug
    path = tmp_path / f"blackbox_{bug.replace('-', '_')}.py"
    path.write_text(text.replace(shipped, broken))
    return black_box(load_function(f"{path}:decide"), CORRECTED, bug)


@pytest.fixture(scope="module")
def example() -> BlackBox:
    """The shipped example controller."""
    return black_box(load_function(f"{EXAMPLE}:decide"), CORRECTED, "example")
