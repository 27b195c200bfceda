"""The run section: versions, budget, seeds, run time, and every obligation in one table."""

from __future__ import annotations

from collections.abc import Mapping

from proofs.records import FuzzDetails
from proofs.render.progress import clock
from proofs.report.badge import config_name, note, verdict_badge
from proofs.report.document import Block, Code, Link, Para, Section, Table
from proofs.report.evidence import Evidence
from proofs.report.publish import ENTRIES
from proofs.results import KINDS, Result

_VERSIONS = ("python", "z3", "sympy", "hypothesis", "numpy", "platform")


def seeds_of(results: tuple[Result, ...]) -> list[tuple[str, str, object]]:
    """(obligation, configuration, seed) for every result that records the seed it used."""
    return [(r.id, config_name(r), r.details.seed) for r in results if isinstance(r.details, FuzzDetails)]


def _versions(ev: Evidence) -> Table:
    env: Mapping[str, object] = ev.run.environment
    rows = [((Code("navproof"),), (ev.run.navproof_version,))]
    rows += [((Code(k),), (str(env[k]),)) for k in _VERSIONS if k in env]
    rows += [((Code(k),), (str(v),)) for k, v in env.items() if k not in _VERSIONS]
    return Table(("component", "version"), tuple(rows), caption="Versions that produced this evidence")


def _budget(ev: Evidence) -> Table:
    b = ev.budget
    rows = (
        ("budget", b.name),
        ("time limit per symbolic / SMT obligation", f"{b.proof_timeout_s:g} s"),
        ("time limit per falsification campaign / simulation", f"{b.search_timeout_s:g} s"),
        ("examples per falsification campaign and seed", str(b.examples)),
        ("falsification seed", str(b.seed)),
        ("seeds per campaign (verdict stability)", f"{b.seeds} ({b.seed}-{b.seed + b.seeds - 1})"),
        ("episodes per Monte-Carlo campaign", str(b.episodes)),
        ("sonar models searched", ", ".join(b.sensors)),
        ("worker lanes", str(b.jobs)),
        ("configurations", ev.selection),
        ("accepted findings file", ev.accept_file or "none"),
    )
    return Table(
        ("setting", "value"),
        tuple(((k,), (Code(v) if k == "falsification seed" else v,)) for k, v in rows),
        caption="Budget and inputs",
    )


def _timing(ev: Evidence) -> Table:
    results = ev.run.results
    rows = [(("wall time of the run",), (clock(ev.wall_seconds) + f" ({ev.wall_seconds:.1f} s)",))]
    rows.append((("started",), (ev.started_utc,)))
    for k in KINDS:
        rs = [r for r in results if r.kind == k]
        if rs:
            rows.append(((f"{k}: {len(rs)} obligation(s), summed",), (f"{sum(r.seconds for r in rs):.1f} s",)))
    slow = sorted(results, key=lambda r: -r.seconds)[:5]
    for r in slow:
        rows.append(((f"slowest: {r.id} ({config_name(r)})",), (f"{r.seconds:.1f} s",)))
    return Table(("what", "time"), tuple(rows), caption="Run time", numeric=(1,))


def provenance_section(ev: Evidence) -> Section:
    """How the evidence was produced, and the full list of obligations."""
    seeds = seeds_of(ev.run.results)
    blocks: list[Block] = [
        Para(
            (
                "Reproduce with ",
                Code(ev.command),
                ".",
            )
        ),
        _versions(ev),
        _budget(ev),
        _timing(ev),
    ]
    if seeds:
        by_seed: dict[str, list[str]] = {}
        for i, c, s in seeds:
            by_seed.setdefault(str(s), []).append(f"{i} ({c})")
        blocks.append(
            Table(
                ("seed", "results that record it"),
                tuple(((Code(s),), (f"{len(ids)}: " + ", ".join(ids),)) for s, ids in by_seed.items()),
                caption="Seeds recorded by the results",
            )
        )
    files = [Link(name, name) for name in ENTRIES if name not in ("scenarios", "report.html")]
    blocks.append(
        Para(
            (
                "Files beside this report: ",
                *[p for i, f in enumerate(files) for p in ((", ", f) if i else (f,))],
                "; counterexample scenarios in ",
                Code(ev.scenario_dir + "/"),
                ".",
            )
        )
    )
    rows = tuple(
        (
            (Code(r.id),),
            (r.kind,),
            (config_name(r),),
            (r.role,),
            (verdict_badge(r, ev.judgement),),
            (f"{r.seconds:.2f}",),
            (Code(note(r)[:160]) if note(r) else "",),
        )
        for r in ev.run.results
    )
    blocks.append(
        Section(
            "all-obligations",
            "Every obligation",
            (Table(("id", "kind", "configuration", "role", "verdict", "seconds", "witness / message"), rows, numeric=(5,)),),
        )
    )
    return Section("run", "Run", tuple(blocks))
