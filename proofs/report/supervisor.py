"""The supervisor section: each variant's rule tree with per-branch coverage, and the verdict matrix."""

from __future__ import annotations

from collections.abc import Sequence

from proofs.records import NodeCoverage, SmtDetails
from proofs.report.badge import config_name, note, verdict_badge
from proofs.report.document import Badge, Block, Code, Listing, Para, Section, Table, Text
from proofs.report.evidence import Evidence
from proofs.results import Result, Verdict
from proofs.run.acceptance import Judgement
from spec.commands import BY_ID as CMD_BY_ID
from spec.properties import BY_ID as SUP_BY_ID
from spec.rules import Leaf, Tree, leaves, pseudocode, subtree

COVERAGE_ID = "SUP-BRANCH-COVERAGE"
_ORDER = ("printed", "prose", "corrected")


def coverage_of(result: Result | None) -> dict[str, bool]:
    """Tree path -> reachable, from a branch-coverage result's details (empty when there is none)."""
    if result is None or not isinstance(result.details, SmtDetails):
        return {}
    out = {n.path: n.reachable for n in result.details.coverage if n.reachable is not None}
    out.update({p: False for p in result.details.dead_paths})
    return out


def path_info(result: Result | None, path: str) -> NodeCoverage | None:
    """What a coverage result records for ``path`` (reachable, witness, semantics, ...), if anything."""
    if result is None or not isinstance(result.details, SmtDetails):
        return None
    return result.details.node(path)


def _tree_blocks(name: str, tree: Tree, cov_result: Result | None, judgement: Judgement) -> list[Block]:
    cov = coverage_of(cov_result)
    lines = []
    for path, text in pseudocode(tree):
        tone = "neutral" if path not in cov else ("pass" if cov[path] else "fail")
        lines.append((tone, text))
    blocks: list[Block] = []
    if cov_result is None:
        legend: Text = ("No branch-coverage result for this configuration in this run.",)
    else:
        n_dead = sum(not v for v in cov.values())
        legend = (
            "Coverage from ",
            Code(COVERAGE_ID),
            " ",
            verdict_badge(cov_result, judgement),
            f": {sum(cov.values())} node(s) reachable (green bar), {n_dead} dead (red), "
            f"{sum(1 for p, _ in pseudocode(tree) if p not in cov)} line(s) without a coverage answer.",
        )
    blocks.append(Listing(tuple(lines), legend))
    rows = []
    for path, leaf in leaves(tree):
        assert isinstance(subtree(tree, path), Leaf)
        reach = cov.get(path)
        mark = Badge("reachable", "pass") if reach else Badge("dead", "fail") if reach is False else Badge("-", "neutral")
        info = path_info(cov_result, path)
        w = info.witness if info is not None else None
        rows.append(
            (
                (Code(path or "(root)"),),
                (leaf.state.value,),
                (mark,),
                (info.semantics if info is not None else "",),
                (Code(w.line(digits=4, sep=", ")) if w is not None else "",),
            )
        )
    blocks.append(
        Table(
            ("leaf path", "state", "coverage", "semantics", "witness (raw readings and inputs)"),
            tuple(rows),
            caption=f"Leaves of {name}: paths read T/E for the then/else side of each test from the root",
        )
    )
    return blocks


def _matrix(results: Sequence[Result], judgement: Judgement) -> list[Block]:
    present = {r.variant for r in results if r.variant}
    variants = [v for v in _ORDER if v in present] + sorted(present - set(_ORDER))
    ids: list[str] = []
    for r in results:
        if r.id not in ids:
            ids.append(r.id)
    cell = {(r.id, r.variant): r for r in results}
    rows = []
    for i in ids:
        statement = next(r.statement for r in results if r.id == i)
        row: list[Text] = [(Code(i),)]
        for v in variants:
            found = cell.get((i, v))
            row.append((verdict_badge(found, judgement),) if found else ("-",))
        row.append((_claim([r for r in results if r.id == i]),))
        row.append((statement,))
        rows.append(tuple(row))
    blocks: list[Block] = [
        Table(
            ("property", *variants, "claim", "statement"),
            tuple(rows),
            caption="Verdict matrix: supervisor and command-level property x variant (hover a verdict for its "
            "witness); claim says whether a property only restates a rule of the trees (a near-tautology, kept "
            "to guard against a broken guard or leaf) or states a consequence: for the supervisor's never and parametric "
            "properties z3 decides it per tree (restates: every input under a claim's premise reaches one leaf; the "
            "reason, with the leaves, is in results.json), only for proved ones",
        )
    ]
    shown = [r for r in results if r.verdict is not Verdict.proved and (r.witness or r.message)]
    if shown:
        blocks.append(
            Table(
                ("property", "variant", "verdict", "witness / message"),
                tuple(((Code(r.id),), (config_name(r),), (verdict_badge(r, judgement),), (Code(note(r)),)) for r in shown),
                caption="Witnesses: raw sonar readings (Table 1 order) and other inputs, each replayed "
                "through the executable controller, with a refutation's margin to the nearest threshold of the "
                "tree, exact and in doubles (KNIFE-EDGE: below 1 mm, reported only when no wider witness refutes)",
            )
        )
    return blocks


def _claim(results: Sequence[Result]) -> str:
    """What the results of one property say of its claim (z3's label per tree, with its reason in
    results.json, or the catalogue's with its reason), once when every variant agrees, else per variant."""
    said: dict[str, list[str]] = {}
    for r in results:
        d = r.details
        if isinstance(d, SmtDetails) and d.claim:
            written = r.id in CMD_BY_ID or (r.id in SUP_BY_ID and SUP_BY_ID[r.id].label is not None)
            said.setdefault(f"{d.claim}: {d.claim_reason}" if written else d.claim, []).append(config_name(r))
    if len(said) <= 1:
        return next(iter(said), "")
    return "; ".join(f"{text} ({', '.join(names)})" for text, names in said.items())


def supervisor_section(ev: Evidence) -> Section:
    """Rule trees as pseudocode with coverage, then the property x variant matrix."""
    smt = [r for r in ev.run.results if r.kind == "smt"]
    blocks: list[Block] = [
        Para(
            (
                "Each variant's supervisor is one rule tree, wrapped in the fail-safe guard (any invalid raw reading gives "
                "Pause); the controller, the z3 model and this listing are all compiled from it. A line's bar shows "
                "whether z3 found an input that reaches its node.",
            )
        )
    ]
    for name, tree in ev.trees.items():
        cov = next((r for r in smt if r.id == COVERAGE_ID and r.variant == name), None)
        blocks.append(Section(f"tree-{name}", f"Rule tree: {name}", tuple(_tree_blocks(name, tree, cov, ev.judgement))))
    if smt:
        blocks.append(Section("matrix", "Property x variant", tuple(_matrix(smt, ev.judgement))))
    else:
        blocks.append(Section("matrix", "Property x variant", (Para(("No SMT obligation ran in this run.",)),)))
    return Section("supervisor", "Supervisor", tuple(blocks))
