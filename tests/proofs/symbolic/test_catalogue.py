"""The symbolic provider: ids, roles and variants, and the prove command over it."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

from proofs.cli import main
from proofs.obligation import Obligation
from proofs.symbolic import obligations
from spec.configs import select

PAPER_AUDITS = {
    "EQ-3",
    "EQ-4",
    "EQ-5",
    "EQ-6",
    "EQ-7",
    "EQ-8",
    "EQ-9",
    "EQ-10",
    "EQ-11",
    "EQ-12",
    "EQ-13",
    "EQ-14",
    "EQ-15",
    "EQ-16-PARTITION",
    "EQ-16-BOUNDS",
    "EQ-16-DIRECTION",
    "EQ-16-CONTINUITY",
    "EQ-16-ARC",
}


def test_every_paper_audit_is_present_once(catalogue: list[Obligation]) -> None:
    """With all three configurations selected, each paper audit (variant None) appears exactly once."""
    counts = Counter(o.id for o in catalogue if o.variant is None and o.id in PAPER_AUDITS)
    assert set(counts) == PAPER_AUDITS and set(counts.values()) == {1}


def test_paper_audits_are_audits_of_no_configuration(catalogue: list[Obligation]) -> None:
    """Printed-equation obligations have role audit and variant None."""
    assert all(o.role == "audit" for o in catalogue if o.variant is None and o.id in PAPER_AUDITS)


def test_configuration_obligations_take_the_selected_role() -> None:
    """Per-configuration obligations carry the configuration's name and the role select() gave it."""
    for selection in ("printed", "prose", "corrected", "all"):
        roles = {s.config.name: s.role for s in select(selection)}
        per = [o for o in obligations(select(selection)) if o.variant is not None]
        assert per and all(o.role == roles[o.variant] for o in per)


def test_each_configuration_gets_the_obligations_of_its_law(catalogue: list[Obligation]) -> None:
    """The eq16 configurations get EQ-16-*, the arc-law configuration ARC-*, all get footprint, step and blind regions."""
    ids = {v: {o.id for o in catalogue if o.variant == v} for v in ("printed", "prose", "corrected")}
    for v in ("printed", "prose"):
        assert {"EQ-16-BOUNDS", "EQ-16-ARC", "GEOM-FOOTPRINT", "STEP-CLEARANCE", "SENSE-BLIND-RAY", "SENSE-BLIND-CONE"} <= ids[v]
        assert not any(i.startswith("ARC-") for i in ids[v])
    assert {
        "ARC-PARTITION",
        "ARC-BOUNDS",
        "ARC-DIRECTION",
        "ARC-CONTINUITY",
        "ARC-ARC",
        "GEOM-FOOTPRINT",
        "STEP-CLEARANCE",
        "SENSE-BLIND-RAY",
        "SENSE-BLIND-CONE",
    } == ids["corrected"]


def test_ids_are_unique_per_configuration(catalogue: list[Obligation]) -> None:
    """No (id, variant) pair repeats."""
    keys = [(o.id, o.variant) for o in catalogue]
    assert len(keys) == len(set(keys))


def test_implementation_agreement_is_a_requirement_on_navproof(catalogue: list[Obligation]) -> None:
    """IMPL-* obligations are requirements of no configuration, kind symbolic."""
    impl = [o for o in catalogue if o.id.startswith("IMPL-")]
    assert len(impl) == 14 and all(o.role == "requirement" and o.variant is None and o.kind == "symbolic" for o in impl)


def test_prove_writes_the_selected_equation_results(tmp_path: Path) -> None:
    """``navproof prove --only EQ-3 --json FILE`` exits 0 and records EQ-3 as proved."""
    out = tmp_path / "out.json"
    assert main(["prove", "--only", "EQ-3", "--json", str(out)]) == 0
    doc = json.loads(out.read_text(encoding="utf-8"))
    assert [(o["id"], o["verdict"], o["role"]) for o in doc["obligations"]] == [("EQ-3", "proved", "audit")]
