"""The controller file format: the shipped trees are the paper's trees, and a malformed file is one line."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from spec.errors import InputError, VersionError
from spec.params import CORRECTED, PAPER, Params
from spec.supervisor import TREES, VARIANTS, variant_tree
from spec.tomlfile import read_toml
from spec.treefile import controller_from_text, load_controller, schema
from tests.spec.fixtures.make_builtin_trees import BUMPER
from tests.spec.treejson import node_json

FIXTURE = json.loads(Path(__file__).with_name("fixtures").joinpath("builtin_trees.json").read_text())
ARRAYS: dict[str, Params] = {"paper": PAPER, "corrected": CORRECTED, "bumper": BUMPER}
SCHEMA_FILE = Path(__file__).resolve().parents[2] / "proofs" / "tree.schema.json"


@pytest.mark.parametrize("at", ARRAYS)
@pytest.mark.parametrize("variant", [v for v in VARIANTS if v in FIXTURE["paper"]])
def test_loaded_tree_equals_the_python_tree_of_main(variant: str, at: str) -> None:
    """Each shipped tree file builds, node for node, the tree the last Python copy built (fixture from 586f31b)."""
    assert node_json(variant_tree(variant, ARRAYS[at])) == FIXTURE[at][variant]


def test_shipped_schema_is_the_derived_one() -> None:
    """proofs/tree.schema.json is what spec.treefile.schema() derives (regenerate it when the format changes)."""
    assert json.loads(SCHEMA_FILE.read_text()) == schema()


@pytest.mark.parametrize("variant", VARIANTS)
def test_shipped_trees_validate_against_the_schema(variant: str) -> None:
    """Every shipped tree file is valid under the published JSON Schema."""
    jsonschema.validate(read_toml(TREES / f"{variant}.toml", "controller", InputError), schema())


def test_json_file_builds_the_same_tree(tmp_path: Path) -> None:
    """A controller written as JSON builds the same tree as its TOML form."""
    path = tmp_path / "corrected.json"
    path.write_text(json.dumps(read_toml(TREES / "corrected.toml", "controller", InputError)))
    assert load_controller(path).tree(PAPER) == variant_tree("corrected", PAPER)


BASE = """format = "navproof-tree"
version = 1
name = "t"
[quantities]
DL = { region = [30, 90] }
DR = { region = [-90, -30] }
[conditions]
close = { lt = ["DL", 1.0] }
"""

MALFORMED = {
    "unknown quantity": (
        '[rules]\nif = { lt = ["Dx", 1] }\nthen = "Pause"\nelse = "Forward"\n',
        "t.toml: rules.if.lt[0]: unknown quantity 'Dx'",
    ),
    "unknown node": (
        '[rules]\nif = { eq = ["DL", 1] }\nthen = "Pause"\nelse = "Forward"\n',
        "t.toml: rules.if.eq: unknown node 'eq'",
    ),
    "expression as condition": (
        '[rules]\nif = "DL"\nthen = "Pause"\nelse = "Forward"\n',
        "t.toml: rules.if: 'DL' is an expression",
    ),
    "condition as expression": (
        '[rules]\nif = { lt = ["close", 1] }\nthen = "Pause"\nelse = "Forward"\n',
        "t.toml: rules.if.lt[0]: 'close' is a condition",
    ),
    "missing leaf": ('[rules]\nif = "close"\nthen = "Pause"\n', "t.toml: rules.else: missing"),
    "unknown leaf": ('[rules]\nif = "close"\nthen = "Stop"\nelse = "Forward"\n', "t.toml: rules.then: unknown leaf 'Stop'"),
    "unreachable leaf": (
        '[rules]\nif = "close"\nthen = "Pause"\n[rules.else]\nif = "close"\nthen = "Forward"\nelse = "Backward"\n',
        "t.toml: rules.else.then: unreachable",
    ),
    "wrong arity": (
        '[rules]\nif = { lt = ["DL"] }\nthen = "Pause"\nelse = "Forward"\n',
        "t.toml: rules.if.lt: expected a list of 2 operands",
    ),
}


@pytest.mark.parametrize("case", MALFORMED)
def test_malformed_tree_is_one_line_naming_the_path(case: str) -> None:
    """A malformed tree raises one InputError line that starts with the file and the path inside it."""
    text, start = MALFORMED[case]
    with pytest.raises(InputError) as info:
        controller_from_text(BASE + text, "t.toml")
    assert "\n" not in str(info.value) and str(info.value).startswith(start), str(info.value)


def test_region_without_sensor_names_the_quantity() -> None:
    """A region no sensor of the array lies in is reported at the quantity's path when the tree is built."""
    c = controller_from_text(
        BASE.replace("[30, 90]", "[100, 120]") + '[rules]\nif = "close"\nthen = "Pause"\nelse = "Forward"\n', "t.toml"
    )
    with pytest.raises(InputError, match=r"^t\.toml: quantities\.DL\.region: no sensor"):
        c.tree(PAPER)


def test_other_version_is_refused() -> None:
    """A file of another format version raises VersionError naming the version."""
    with pytest.raises(VersionError, match="version: 2"):
        controller_from_text(
            BASE.replace("version = 1", "version = 2") + '[rules]\nif = "close"\nthen = "Pause"\nelse = "Forward"\n', "t.toml"
        )


def test_memory_mirror_must_permute_the_values() -> None:
    """A memory mirror that is not a permutation of the slot's values is one InputError naming memory.side.mirror."""
    text = (TREES / "corrected-stateful.toml").read_text().replace("mirror = [1, 0, -1]", "mirror = [1, 1, -1]")
    with pytest.raises(InputError, match=r"^t\.toml: memory\.side\.mirror: "):
        controller_from_text(text, "t.toml").tree(CORRECTED)


def test_memory_mirror_is_read_into_the_memory_node() -> None:
    """corrected-stateful's latched side mirrors to the other side: the Memory node's image of 1 is -1."""
    slot, _ = load_controller(TREES / "corrected-stateful.toml").memory(CORRECTED)
    assert slot.node.image(1.0) == -1.0 and slot.node.image(0.0) == 0.0
