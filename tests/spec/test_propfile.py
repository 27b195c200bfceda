"""User-written properties files (spec.propfile): loading, one-line errors, schema, verdicts."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import jsonschema
import pytest

from spec.errors import InputError, VersionError
from spec.propfile import PropertyFile, load_properties, schema

ROOT = Path(__file__).resolve().parents[2]
RING = ROOT / "navproof" / "examples" / "ring360"

GOOD = """\
format = "navproof-properties"
version = 1

[quantities]
front = { region = [-30, 30] }

[[property]]
id = "USER-NO-FORWARD-NEAR"
statement = "An echo ahead inside the security zone means no forward motion."
when = { lt = ["front", { add = ["robot_radius_m", "security_distance_m"] }] }
never = ["Forward"]
"""


Load = Callable[[str], PropertyFile]


@pytest.mark.parametrize(
    ("old", "new", "where"),
    [
        ('"front", {', '"frnt", {', r"property\[0\]\.when\.lt\[0\]: unknown quantity 'frnt'"),
        ('never = ["Forward"]', 'never = ["Ahead"]', r"property\[0\]\.never\[0\]: unknown state 'Ahead'"),
        ('never = ["Forward"]', 'never = ["Forward"]\nreach = "Pause"', r"property\[0\]: expected exactly one of never"),
        ('"USER-NO-FORWARD-NEAR"', '"SUP-TOTAL"', r"property\[0\]\.id: 'SUP-TOTAL' is already a property's id"),
        ('"USER-NO-FORWARD-NEAR"', '"user-x"', r"property\[0\]\.id: expected an upper-case id"),
        ("front = {", "DL = {", r"quantities\.DL: already defined by the controller corrected\.toml"),
        ("when = {", "if = {", r"property\[0\]\.if: unknown key"),
        (
            'never = ["Forward"]',
            'command = { forbid = ["reverse"] }',
            r"property\[0\]\.command\.forbid\[0\]: unknown motion 'reverse'",
        ),
        (
            'never = ["Forward"]',
            "command = { speed_at_most = -1 }",
            r"property\[0\]\.command\.speed_at_most: expected a bound >= 0",
        ),
        (
            'never = ["Forward"]',
            'command = { speed_at_most = "fast" }',
            r"property\[0\]\.command\.speed_at_most: unknown quantity 'fast'",
        ),
        ('never = ["Forward"]', "command = { stop = true }", r"property\[0\]\.command\.stop: unknown key"),
        (
            'never = ["Forward"]',
            'command = { forbid = ["reverses"] }\nsemantics = ["real"]',
            r"property\[0\]\.semantics: a command",
        ),
    ],
)
def test_malformed_file_is_one_line_naming_the_path(properties_file: Load, old: str, new: str, where: str) -> None:
    """Each defect is one InputError line starting with the file and naming the path inside it."""
    assert old in GOOD
    with pytest.raises(InputError, match=rf"^props\.toml: {where}") as err:
        properties_file(GOOD.replace(old, new))
    assert "\n" not in str(err.value)


def test_other_version_is_a_version_error(properties_file: Load) -> None:
    """A file of another format version is refused with a VersionError."""
    with pytest.raises(VersionError, match="version: 2"):
        properties_file(GOOD.replace("version = 1", "version = 2"))


def test_shipped_schema_is_the_generated_one() -> None:
    """proofs/properties.schema.json is what ``python -m spec.propfile`` prints."""
    assert json.loads((ROOT / "proofs" / "properties.schema.json").read_text(encoding="utf-8")) == schema()


def test_schema_accepts_a_command_property_and_refuses_one_without_premise() -> None:
    """The schema takes a command property with its premise and, like the loader, refuses one without."""
    row = {"id": "USER-X", "statement": "s", "when": "c", "command": {"speed_at_most": 0.1, "forbid": ["reverses"]}}
    jsonschema.validate({"format": "navproof-properties", "version": 1, "property": [row]}, schema())
    del row["when"]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"format": "navproof-properties", "version": 1, "property": [row]}, schema())


def test_ring_example_properties_validate_against_the_schema() -> None:
    """The ring example's props.toml is valid under the schema and loads against its tree."""
    import tomllib

    from spec.treefile import load_controller

    data = tomllib.loads((RING / "props.toml").read_text(encoding="utf-8"))
    jsonschema.validate(data, schema())
    assert [p.id for p in load_properties(RING / "props.toml", load_controller(RING / "tree.toml")).properties][
        0
    ] == "RING-REAR-ZONE"


def test_schema_refuses_a_property_with_both_never_and_reach() -> None:
    """The schema, like the loader, refuses a property that is both a never and a reach claim."""
    row = {"id": "USER-X", "statement": "s", "when": "c", "never": ["Forward"], "reach": "Pause"}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"format": "navproof-properties", "version": 1, "property": [row]}, schema())


def test_false_user_property_is_refuted_with_a_replayed_witness(properties_file: Load) -> None:
    """A user claim the corrected tree breaks (never Forward with the goal far) is refuted by z3."""
    from proofs.results import Verdict
    from proofs.smt.userprops import _check
    from spec.configs import CONFIGS

    pf = properties_file(
        GOOD.replace(
            'when = { lt = ["front", { add = ["robot_radius_m", "security_distance_m"] }] }', 'when = { gt = ["rho", 1] }'
        ),
    )
    out = _check(pf, "USER-NO-FORWARD-NEAR", CONFIGS["corrected"], 60.0)
    assert out.verdict is Verdict.refuted and out.witness is not None


def test_true_user_property_is_proved(properties_file: Load) -> None:
    """The file's claim (a front echo in the zone stops forward motion) is proved for corrected."""
    from proofs.results import Verdict
    from proofs.smt.userprops import _check
    from spec.configs import CONFIGS

    out = _check(properties_file(GOOD), "USER-NO-FORWARD-NEAR", CONFIGS["corrected"], 120.0)
    assert out.verdict is Verdict.proved, out.message


def test_prove_runs_the_properties_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``prove --properties`` adds the file's properties as obligations with their ids."""
    from proofs.cli import main

    (tmp_path / "props.toml").write_text(GOOD + '\n[[property]]\nid = "USER-PAUSES"\nstatement = "s"\nreach = "Pause"\n')
    assert main(["prove", "--properties", str(tmp_path / "props.toml"), "--only", "USER-PAUSES"]) == 0
    assert "USER-PAUSES" in capsys.readouterr().out
