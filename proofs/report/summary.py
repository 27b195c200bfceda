"""The summary section: overall verdict, counts, failing requirements, residual risks, coverage."""

from __future__ import annotations

from collections.abc import Sequence

from proofs.records import FindingRecord, Overall
from proofs.report.badge import config_name, note, verdict_badge
from proofs.report.document import Badge, Block, Bullets, Code, Inline, Link, Note, Para, Section, Strong, Table, Text
from proofs.report.evidence import Evidence
from proofs.report.ledger import not_applicable
from proofs.results import BLACKBOX, KINDS, Result, Verdict

#: What a verdict of each kind establishes (static prose; the counts beside it are data).
KIND_MEANING = {
    "symbolic": "sympy derivations of the paper's equations from the geometry and kinematics, compared "
    "with the printed forms; proved means the identity holds for every value of its symbols "
    "(within the stated assumptions). The implementation checks (IMPL-*) prove the compiled pipeline's "
    "own expressions equal to the equations where the code is a pipeline stage, and compare nav_impl "
    "with them on sampled points: proved needs both; not_refuted (sampled) means no disagreement on the "
    "sample and no proof, as the message says why.",
    "smt": "z3 over every input of the rule tree (raw sonar readings and goal distance); proved means no "
    "input violates the property, refuted comes with a realisable sonar vector that replays "
    "through the executable controller.",
    "fuzz": "hypothesis searches of closed-loop episodes in the kinematic simulator with sonar physics; "
    "not_refuted means no counterexample among the examples tried, which is evidence, not a proof.",
    "sim": "simulated runs of fixed scenarios such as the paper's experiment; they show one trajectory, not all of them.",
    BLACKBOX: "a user's Python controller (check --blackbox): each result is proof (z3 over the function's source) "
    "or testing (hypothesis, closed-loop simulation), as the black-box section says per result; a tested "
    "not_refuted is no counterexample found, not a proof.",
    "campaign": "Monte-Carlo campaigns: independent episodes in random worlds of the same families, with outcome rates "
    "and 95 % Wilson intervals; a rate bounds how often a failure occurs in these worlds, it proves nothing.",
}

KIND_TITLES = {
    "symbolic": "symbolic (sympy)",
    "smt": "SMT (z3)",
    "fuzz": "falsification (hypothesis)",
    "sim": "simulation",
    "campaign": "Monte-Carlo campaigns",
    BLACKBOX: "black box (proof or testing)",
}

#: The kinds the summary counts: a check's, and a black box's (mutants have their own section).
_SUMMARY_KINDS = (*KINDS, BLACKBOX)

#: What no obligation of navproof addresses, whatever its verdicts (static prose).
OUT_OF_SCOPE = (
    "moving obstacles and people: every world is static during an episode",
    "wheel slip, motor limits beyond |v| <= v_max and |omega| <= omega_max, latency and dropped "
    "control ticks: the robot follows its commanded arc exactly",
    "sonar crosstalk and multipath beyond the modelled dropouts, noise and specular misses",
    "localisation error: the goal bearing and distance are exact",
    "the implementation on the real robot: the evidence is about navproof's executable model",
)


def _counts_table(results: Sequence[Result]) -> Table:
    kinds = [k for k in _SUMMARY_KINDS if any(r.kind == k for r in results)]
    verdicts = [v for v in Verdict if any(r.verdict is v for r in results)]
    rows: list[tuple[Text, ...]] = []
    for k in kinds:
        rs = [r for r in results if r.kind == k]
        rows.append(
            (
                (KIND_TITLES[k],),
                *((str(sum(r.verdict is v for r in rs)),) for v in verdicts),
                (str(len(rs)),),
                (str(sum(r.role == "requirement" for r in rs)),),
            )
        )
    total: tuple[Text, ...] = (
        (Strong("all"),),
        *((Strong(str(sum(r.verdict is v for r in results))),) for v in verdicts),
        (Strong(str(len(results))),),
        (Strong(str(sum(r.role == "requirement" for r in results))),),
    )
    rows.append(total)
    n = len(verdicts)
    return Table(
        ("kind", *(v.value for v in verdicts), "total", "requirements"),
        tuple(rows),
        caption="Obligations per kind and verdict",
        numeric=tuple(range(1, n + 3)),
    )


def _result_rows(results: Sequence[Result], ev: Evidence) -> tuple[tuple[Text, ...], ...]:
    return tuple(
        ((Code(r.id),), (config_name(r),), (verdict_badge(r, ev.judgement),), (r.statement,), (Code(note(r)) if note(r) else "",))
        for r in results
    )


def _overall(ev: Evidence) -> Note:
    o = ev.judgement.overall
    roles = ev.run.params
    required = [n for n, p in roles.items() if isinstance(p, dict) and p.get("role") == "requirement"]
    audited = [n for n, p in roles.items() if isinstance(p, dict) and p.get("role") == "audit"]
    config: Text = (" (required configuration: ", Strong(", ".join(required) or "-"), ").")
    evidence = (
        f" {o.proved} proved and {o.not_refuted} only not_refuted: searched or sampled, no counterexample found, not proved."
    )
    tone = {Overall.passed: "pass", Overall.accepted_risks: "warn", Overall.failed: "fail", Overall.empty: "warn"}[o.verdict]
    head: Text
    if o.verdict is Overall.empty:
        head = (Badge(o.verdict.value, tone), " This run selected no requirement, so nothing was held to one (exit 1).")
    elif o.verdict is Overall.passed:
        head = (Badge(o.verdict.value, tone), f" None of the {o.requirements} requirements is refuted", *config, evidence)
    elif o.verdict is Overall.accepted_risks:
        head = (
            Badge(o.verdict.value, tone),
            " ",
            Strong(f"{o.accepted} of {o.requirements} requirements are refuted"),
            f" and accepted as residual risks, not passes: {o.risk_line()} (sonar models in brackets)",
            *config,
            evidence,
            " See ",
            Link("Residual risks", "#residual-risks"),
            ".",
        )
    else:
        why = [f"{o.failing} of {o.requirements} requirements fail"] if o.failing else []
        why += [f"{o.stale} acceptance(s) are stale"] if o.stale else []
        if o.strict and o.accepted and not why:
            why.append(f"{o.accepted} accepted risk(s) fail under --strict ({o.risk_line()})")
        head = (Badge(o.verdict.value, tone), " " + " and ".join(why), *config)
    if o.seed_dependent:
        head = (
            *head,
            " ",
            Strong("Seed-dependent:"),
            f" {', '.join(o.seed_dependent)}; the verdict shown is over every seed searched.",
        )
    tail: Text = (
        (
            f" The paper's configurations ({', '.join(audited)}) are audited beside them: their findings "
            "are reported but do not decide the run.",
        )
        if audited
        else ()
    )
    return Note(head + tail, tone)


def _residual(ev: Evidence) -> list[Block]:
    j = ev.judgement
    results = ev.run.results
    blocks: list[Block] = []
    if j.accepted:
        blocks.append(
            Table(
                ("obligation", "configuration", "verdict", "finding signature", "reason accepted", "witness"),
                tuple(
                    (
                        (Code(r.id),),
                        (config_name(r),),
                        (verdict_badge(r, j),),
                        (Code(a.signature.line()),),
                        (a.reason,),
                        (Code(note(r)),),
                    )
                    for r, a in j.accepted
                ),
                caption=f"Accepted findings (from {ev.accept_file})",
            )
        )
    if j.mismatched:
        blocks.append(
            Table(
                ("obligation", "configuration", "finding signature", "accepted signature", "where"),
                tuple(
                    (
                        (Code(r.id),),
                        (config_name(r),),
                        (Code(f.signature.line() if f.signature else "-"),),
                        (Code(a.signature.line()),),
                        (a.where,),
                    )
                    for (r, a), f in zip(j.mismatched, [_finding_of(ev, r) for r, _ in j.mismatched])
                ),
                caption="Findings of a new class: their id is accepted, their signature is not (fails the run)",
            )
        )
    if j.stale:
        blocks.append(
            Table(
                ("acceptance", "where", "current verdicts"),
                tuple(((Code(a.key),), (a.where,), (", ".join(r.verdict.value for r in rs),)) for a, rs in j.stale),
                caption="Stale acceptances: the finding they accept is no longer reported (fails the run)",
            )
        )
    if j.not_applicable:
        blocks.append(
            Para(("Acceptances for obligations this run did not include: ", *_join([Code(a.key) for a in j.not_applicable]), "."))
        )
    audits = [r for r in results if r.role == "audit" and r.verdict is Verdict.refuted]
    if audits:
        blocks.append(
            Para(
                (
                    f"{len(audits)} refuted audit(s) of the paper's configurations and equations: see ",
                    Link("Equations and errata", "#equations"),
                    " and ",
                    Link("Supervisor", "#supervisor"),
                    ".",
                )
            )
        )
    searched = [r for r in results if r.verdict is Verdict.not_refuted and r.kind != "symbolic"]
    if searched:
        blocks.append(
            Para(
                (
                    f"{len(searched)} falsification result(s) are not_refuted: no counterexample was found "
                    "in the examples tried, which bounds nothing beyond them (see ",
                    Link("Assumption ledger", "#ledger"),
                    ").",
                )
            )
        )
    sampled = [r for r in results if r.verdict is Verdict.not_refuted and r.kind == "symbolic"]
    if sampled:
        blocks.append(
            Para(
                (
                    f"{len(sampled)} implementation check(s) are not_refuted (sampled): nav_impl agrees with the "
                    "equations on every sampled point (counts and spans in ",
                    Link("Equations and errata", "#sampled"),
                    "), which is not a proof that it agrees everywhere.",
                )
            )
        )
    open_ = [r for r in results if r.verdict in (Verdict.unknown, Verdict.error)]
    if open_:
        blocks.append(
            Table(
                ("obligation", "configuration", "verdict", "statement", "message"),
                _result_rows(open_, ev),
                caption="Undecided obligations (unknown or error)",
            )
        )
    if not blocks:
        blocks.append(Para(("No accepted findings, audit findings or undecided obligations.",)))
    return blocks


def _finding_of(ev: Evidence, r: Result) -> FindingRecord:
    return next(f for f in ev.judgement.record.findings if (f.id, f.variant) == (r.id, r.variant or ""))


def _join(items: Sequence[Code]) -> list[Inline]:
    out: list[Inline] = []
    for i, x in enumerate(items):
        if i:
            out.append(", ")
        out.append(x)
    return out


def _coverage(ev: Evidence) -> list[Block]:
    results = ev.run.results
    covered: list[Text] = []
    for k in _SUMMARY_KINDS:
        rs = [r for r in results if r.kind == k]
        if rs:
            configs = sorted({config_name(r) for r in rs})
            covered.append(
                (Strong(f"{KIND_TITLES[k]}: {len(rs)} obligation(s)"), f" over {', '.join(configs)}. ", KIND_MEANING[k])
            )
    missing: list[Text] = [
        (f"No {KIND_TITLES[k]} obligation ran in this run.",) for k in KINDS if not any(r.kind == k for r in results)
    ]
    if ev.only:
        missing.append(
            (
                "Only obligations matching ",
                *_join([Code(p) for p in ev.only]),
                " ran (--only).",
            )
        )
    for name, skipped in not_applicable(ev.run.params).items():
        missing.extend((Code(pid), f" does not apply to {name}: {why}.") for pid, why in skipped.items())
    missing.extend((f"Not modelled: {s}.",) for s in OUT_OF_SCOPE)
    return [
        Para(("What the evidence covers:",)),
        Bullets(tuple(covered) or (("nothing: no obligation ran",),)),
        Para(("What it does not cover:",)),
        Bullets(tuple(missing)),
    ]


def summary_section(ev: Evidence, chart: Block | None = None) -> Section:
    """The first section a reader sees."""
    results = ev.run.results
    blocks: list[Block] = [_overall(ev), _counts_table(results)]
    if chart is not None:
        blocks.append(chart)
    failing = ev.judgement.failing
    if failing:
        blocks.append(
            Table(
                ("obligation", "configuration", "verdict", "statement", "witness / message"),
                _result_rows(failing, ev),
                caption="Failing requirements",
            )
        )
    blocks.append(Section("residual-risks", "Residual risks", tuple(_residual(ev))))
    blocks.append(Section("coverage", "What the evidence does and does not cover", tuple(_coverage(ev))))
    return Section("summary", "Summary", tuple(blocks))
