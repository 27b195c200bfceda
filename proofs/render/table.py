"""Plain-text renderings of results: the obligation table and the property x variant matrix."""

from __future__ import annotations

import textwrap
from collections.abc import Sequence

from proofs.records import CampaignDetails, FuzzDetails, SymbolicDetails
from proofs.results import Counts, Result
from proofs.run.acceptance import Judgement


def _fit(text: str, width: int) -> str:
    return text if len(text) <= width else text[: width - 1] + "…"


def seed_note(r: Result) -> str:
    """``3/10 seeds`` for a campaign whose verdict depends on the seed, else ""."""
    st = r.details.stability if isinstance(r.details, FuzzDetails) else None
    return "" if st is None or st.stable else f"{st.refuted}/{len(st.runs)} seeds"


def verdict_text(r: Result) -> str:
    """The verdict word; a sampled comparison says so (it is never a proof), and so does a
    campaign verdict that depends on the seed (refuted at only some seeds)."""
    if isinstance(r.details, SymbolicDetails) and r.details.sampling is not None:
        return f"{r.verdict.value} (sampled)"
    seeds = seed_note(r)
    return f"{r.verdict.value} ({seeds})" if seeds else r.verdict.value


def results_table(results: Sequence[Result], witness_width: int = 60) -> str:
    """One line per result: id, variant, role, verdict, seconds, one-line witness or message."""
    rows = [("id", "variant", "role", "verdict", "time", "witness / message")]
    for r in results:
        note = r.witness_line() or r.message
        rows.append(
            (r.id, r.variant or "-", r.role, verdict_text(r), f"{r.seconds:.2f}s", _fit(note.replace("\n", " "), witness_width))
        )
    widths = [max(len(row[i]) for row in rows) for i in range(5)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(row[:5], widths)) + "  " + row[5] for row in rows]
    lines.insert(1, "-" * min(120, len(lines[0])))
    return "\n".join(line.rstrip() for line in lines)


def verdict_matrix(results: Sequence[Result]) -> str:
    """Property x variant table of verdicts, for results that name a variant."""
    present = {r.variant for r in results if r.variant}
    known = [v for v in ("printed", "prose", "corrected") if v in present]
    variants = known + sorted(present - set(known))
    ids: list[str] = []
    for r in results:
        if r.variant and r.id not in ids:
            ids.append(r.id)
    if not ids:
        return ""
    cell = {(r.id, r.variant): verdict_text(r) for r in results if r.variant}
    w0 = max(len(i) for i in ids + ["property"])
    widths = [max(len(v), 11, *(len(cell.get((i, v), "")) for i in ids)) for v in variants]
    lines = ["property".ljust(w0) + "  " + "  ".join(v.ljust(w) for v, w in zip(variants, widths))]
    lines.append("-" * len(lines[0]))
    for i in ids:
        lines.append(i.ljust(w0) + "  " + "  ".join(cell.get((i, v), "-").ljust(w) for v, w in zip(variants, widths)))
    return "\n".join(line.rstrip() for line in lines)


def summary_line(results: Sequence[Result]) -> str:
    """Counts per verdict and how many requirements fail."""
    c = Counts.of(results)
    return f"{c.verdicts_line()}; {c.failing} failing requirement(s)"


def judged_summary_line(results: Sequence[Result], judgement: Judgement) -> str:
    """Counts per verdict, then what fails the run once acceptances are applied."""
    return (
        f"{Counts.of(results).verdicts_line()}; {len(judgement.failing)} failing requirement(s), "
        f"{len(judgement.accepted)} accepted finding(s), {len(judgement.mismatched)} finding(s) of a new class, "
        f"{len(judgement.stale)} stale acceptance(s)"
    )


def closing_lines(judgement: Judgement, width: int = 100) -> list[str]:
    """What ``check`` prints before its verdict: each failing, accepted and stale item, wrapped at
    whole words onto indented lines (a reason is never cut)."""
    mismatch = {id(r): a for r, a in judgement.mismatched}
    items = []
    for r in judgement.failing:
        a = mismatch.get(id(r))
        new = f" [new finding class; {a.where} accepts {a.signature.line()}]" if a is not None else ""
        items.append(f"FAIL  {r.id} ({r.variant or 'paper'}): {r.verdict.value}  {r.witness_line() or r.message}{new}")
    items += [f"ACCEPTED  {r.id} ({r.variant}) {a.signature.line()}: {a.reason}" for r, a in judgement.accepted]
    items += [f"STALE  {a.key} ({a.where}): the finding it accepts is no longer reported" for a, _ in judgement.stale]
    return [
        textwrap.fill(item, width=width, subsequent_indent="    ", break_long_words=False, break_on_hyphens=False)
        for item in items
    ]


def campaign_table(results: Sequence[Result]) -> str:
    """Each Monte-Carlo campaign: its verdict, the outcome rates with 95 % Wilson intervals, the
    worst episodes by least clearance and where its failures were saved."""
    blocks = []
    for r in results:
        d = r.details
        if not isinstance(d, CampaignDetails):
            continue
        lines = [
            f"{r.id} ({r.variant}, {d.sensor} sonar): {verdict_text(r)} in {d.episodes} episodes, "
            f"{d.episodes_per_s:.1f} episodes/s on {d.workers} {d.backend} worker(s), seed {d.seed}",
            f"  {'outcome':<10} {'count':>8} {'rate':>8}  95% Wilson interval",
        ]
        lines += [f"  {x.outcome:<10} {x.count:>8} {x.rate:>8.2%}  [{x.low:.2%}, {x.high:.2%}]" for x in d.rates]
        lines.append(f"  worst episodes by least clearance (episode i redraws with --seed {d.seed}):")
        lines += [
            f"    #{e.index:<7} {e.family:<10} {e.outcome:<9} min_clearance_m={e.min_clearance_m:.4f} "
            f"robustness_m={e.robustness_m:.4f} t={e.time_s:.1f}s"
            for e in d.worst
        ]
        saved = [e.scenario_file for e in d.failures if e.scenario_file]
        if d.failures_total:
            lines.append(f"  failures: {d.failures_total}, {len(saved)} saved (replay with 'navproof replay FILE')")
            lines += [f"    {f}" for f in saved[:10]] + ([f"    ... and {len(saved) - 10} more"] if len(saved) > 10 else [])
        blocks.append("\n".join(lines))
    return "\n\n".join(blocks)
