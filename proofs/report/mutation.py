"""The report's mutation section: the evidence scored on one-slip mutants (``navproof mutate``).

Shown when the results hold mutants (kind ``mutation``): the score per layer (killed over the
mutants not proved equivalent, equivalence-unknown ones kept in) with how many of the layer's
mutants were judged, then every survivor with its
distinguishing witness (each is a property the catalogue lacks), and the equivalent mutants.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from proofs.records import MutationDetails
from proofs.report.document import Block, Bullets, Code, Para, Section, Strong, Table, Text
from proofs.results import MUTATION, Result, Verdict
from proofs.schema import load_results
from spec.errors import InputError


def mutation_results(path: Path) -> tuple[Result, ...]:
    """The mutants of a ``navproof mutate --json`` results file (for ``check --mutation``)."""
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InputError(f"mutation={str(path)!r}: cannot read a results file ({exc})") from exc
    mutants = tuple(r for r in load_results(doc).results if r.kind == MUTATION)
    if not mutants:
        raise InputError(f"mutation={str(path)!r}: no mutant in the file (expected navproof mutate --json results)")
    return mutants


def _layer_row(layer: str, rs: Sequence[Result]) -> tuple[Text, ...]:
    n = {v: sum(r.verdict is v for r in rs) for v in Verdict}
    scored = len(rs) - n[Verdict.equivalent]
    score = f"{n[Verdict.killed]}/{scored} ({100.0 * n[Verdict.killed] / scored:.1f}%)" if scored else "n/a"
    unknown_eq = sum(isinstance(r.details, MutationDetails) and r.details.equivalence == "unknown" for r in rs)
    undecided = n[Verdict.unknown] + n[Verdict.error]
    total = max(r.details.layer_mutants for r in rs if isinstance(r.details, MutationDetails))
    judged = f"{len(rs)}/{total}" if total else f"{len(rs)}/?"
    if total and len(rs) != total:  # a partial run's score is not the layer's
        score = f"{score}, partial"
    cells = (layer, score, judged, str(n[Verdict.killed]), str(n[Verdict.survived]), str(n[Verdict.equivalent]))
    return tuple((c,) for c in (*cells, str(undecided), str(unknown_eq)))


def mutation_section(results: Sequence[Result], source: str | None = None) -> Section | None:
    """The section, or None when the results hold no mutant; ``source`` names the ``navproof mutate``
    results file the mutants come from when they are not this run's."""
    mutants = [r for r in results if r.kind == MUTATION and isinstance(r.details, MutationDetails)]
    if not mutants:
        return None
    layers: dict[str, list[Result]] = {}
    for r in mutants:
        assert isinstance(r.details, MutationDetails)
        layers.setdefault(r.details.layer, []).append(r)
    table = Table(
        ("layer", "score", "judged/total", "killed", "survived", "equivalent", "undecided", "equivalence unknown"),
        tuple(_layer_row(layer, rs) for layer, rs in layers.items()),
        caption="Score = killed / mutants not proved equivalent, over the mutants judged of the layer's total (a partial run's "
        "score is marked so: it is not the layer's); a mutant whose equivalence z3 left unknown is kept in.",
        numeric=(2, 3, 4, 5, 6, 7),
    )
    survivors: list[Text] = [
        (Code(r.id), f" {r.statement}: {r.message}", *((" Witness: ", Code(r.witness_line())) if r.witness is not None else ()))
        for r in mutants
        if r.verdict is Verdict.survived
    ]
    equivalent: list[Text] = [(Code(r.id), f" {r.statement}: {r.message}") for r in mutants if r.verdict is Verdict.equivalent]
    restated = [r for r in mutants if isinstance(r.details, MutationDetails) and r.details.restated and not r.details.kills]
    blocks: list[Block] = [
        *(
            (Para(("These scores are from ", Code(source), ", a ", Code("navproof mutate"), " run, not from this check.")),)
            if source
            else ()
        ),
        Para(
            (
                "Each mutant is one slip in the controller's one source; it is ",
                Strong("killed"),
                " when an obligation the original passes refutes it (a refutation that only goes away never counts, nor one"
                f" by a property that only restates the rules: {len(restated)} survivor(s) were refuted only by such).",
            )
        ),
        table,
        Para(
            (
                Strong(f"Survivors ({len(survivors)})"),
                ": each is a bug the evidence misses, shown by an input on which it differs.",
            )
        ),
        Bullets(tuple(survivors) or (("none",),)),
        Para((Strong(f"Equivalent ({len(equivalent)})"), ": proved to decide like the original on every realisable input.")),
        Bullets(tuple(equivalent) or (("none",),)),
    ]
    return Section("mutation", "Mutation analysis", tuple(blocks))


__all__ = ["mutation_section"]
