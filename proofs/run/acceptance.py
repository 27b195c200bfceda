"""Accepted findings: a project TOML file that accepts named closed-loop findings, with reasons,
and the run's one overall verdict.

A file (``format_version = 2``) holds ``[[accept]]`` tables, each naming a finding's signature::

    format_version = 2

    [[accept]]
    id = "SIM-NO-COLLISION-RAY"  # obligation id, exactly as in results.json
    variant = "corrected"         # configuration the finding belongs to
    sonar = "ray"                 # sonar model of the campaign
    failure = "collision"         # collision, deadlock or timeout
    state = "Forward"             # collision: state at contact; deadlock "stall": the stalled state
    obstacle = "circle"           # collision: type of the obstacle hit
    sector = "gap"                # collision: sonar sector it came through: beam K, gap I-J, outside,
                                  # or beam / gap for every beam / gap of the array
    deadlock = "no_progress"      # deadlock: the rule that fired (stall or no_progress)
    reason = "why the risk is accepted"

An acceptance excuses a refuted requirement only when the finding's signature equals the one it
names: a counterexample of a new class fails the run even when its id is accepted. Only
closed-loop findings (fuzz, sim) can be accepted; naming a proof obligation (SUP-*, any smt or
symbolic one) or an id no obligation of the catalogue has is an input error. An acceptance whose
obligation ran but is no longer refuted is stale and fails the run (except after a search that found
nothing at its budget, which is no evidence the failure is gone: the acceptance is unobserved); one
whose obligation this run did not include (another ``--variant``, a narrower ``--only``) is listed as not applicable.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from proofs.records import (
    AcceptanceRecord,
    CampaignDetails,
    FindingRecord,
    FuzzDetails,
    FuzzWitness,
    Judged,
    Overall,
    OverallVerdict,
    RiskTally,
    Signature,
    SimDetails,
    SimWitness,
)
from proofs.results import Result, Verdict
from spec.configs import configs
from spec.errors import InputError
from spec.tomlfile import read_toml

#: The project file ``navproof check`` reads when ``--accept`` is not given and it exists.
DEFAULT_FILE = "navproof-accept.toml"
FORMAT_VERSION = 2
#: Kinds of obligation whose findings can be accepted: closed-loop searches and simulations.
ACCEPTABLE_KINDS = ("fuzz", "sim", "campaign")
FAILURES = ("collision", "deadlock", "timeout")
DEADLOCK_RULES = ("stall", "no_progress")
#: How a collision's sonar sector is written (nav_impl.sim.contact.sector).
#: An acceptance may name ``gap`` (``beam``) for every gap (beam) of the array.
SECTOR = re.compile(r"beam( \d+)?|gap( \d+-\d+)?|outside")

_REQUIRED = ("id", "variant", "sonar", "failure", "reason")
_KEYS = (*_REQUIRED, "state", "obstacle", "sector", "deadlock")


@dataclass(frozen=True)
class Acceptance:
    """One accepted finding: its signature, and why it is accepted."""

    signature: Signature
    reason: str
    where: str = ""  # "FILE: accept[i]" for messages

    @property
    def id(self) -> str:
        """The obligation id it names."""
        return self.signature.id

    @property
    def variant(self) -> str:
        """The configuration it names."""
        return self.signature.variant

    @property
    def key(self) -> str:
        """Short name for tables: ``ID (variant)``."""
        return f"{self.id} ({self.variant})"

    def covers(self, result: Result) -> bool:
        """Whether ``result`` is an outcome of the obligation this acceptance names."""
        return result.id == self.id and result.variant == self.variant


def signature(result: Result) -> Signature | None:
    """The finding signature of a refuted closed-loop result (None for anything else).

    A collision's class is its state at contact, the obstacle type and the sonar sector of the
    touching point; a simulated scenario's (SimWitness) records deadlocks only.
    """
    w, d = result.witness, result.details
    if result.variant is None or result.verdict is not Verdict.refuted:
        return None
    if isinstance(w, FuzzWitness) and isinstance(d, (FuzzDetails, CampaignDetails)):
        sonar, outcome, state, obstacle, reason, sector = d.sensor, w.outcome, w.state, w.obstacle, w.reason, w.sector
    elif isinstance(w, SimWitness) and isinstance(d, SimDetails):
        m = re.search(r"in state (\w+)", w.reason)
        sonar, outcome, state, obstacle, reason, sector = d.sensor, w.outcome, m.group(1) if m else "", "", w.reason, ""
    else:
        return None
    if outcome == "collision":
        return Signature(result.id, result.variant, sonar, outcome, state=state, obstacle=obstacle.split(":")[-1], sector=sector)
    if outcome == "deadlock":
        rule = "stall" if reason.startswith("stall") else "no_progress"
        return Signature(result.id, result.variant, sonar, outcome, state=state if rule == "stall" else "", deadlock=rule)
    return Signature(result.id, result.variant, sonar, outcome)


@dataclass(frozen=True)
class Judgement:
    """Results judged against acceptances: what fails the run, what is only reported, the verdict."""

    failing: tuple[Result, ...]
    accepted: tuple[tuple[Result, Acceptance], ...]
    stale: tuple[tuple[Acceptance, tuple[Result, ...]], ...]
    not_applicable: tuple[Acceptance, ...]
    mismatched: tuple[tuple[Result, Acceptance], ...]  # refuted, id accepted, finding of a new class
    overall: OverallVerdict
    record: Judged

    @property
    def exit_code(self) -> int:
        """The overall verdict's exit code."""
        return self.overall.exit_code

    def acceptance_for(self, result: Result) -> Acceptance | None:
        """The acceptance that covers ``result``, if any."""
        for r, a in self.accepted:
            if r is result:
                return a
        return None


def judge(results: Sequence[Result], acceptances: Sequence[Acceptance], strict: bool = False) -> Judgement:
    """Apply acceptances (a refuted result whose signature one names no longer fails the run) and
    compute the overall verdict; ``strict`` makes accepted risks fail the run."""
    accepted: list[tuple[Result, Acceptance]] = []
    mismatched: list[tuple[Result, Acceptance]] = []
    stale: list[tuple[Acceptance, tuple[Result, ...]]] = []
    not_applicable: list[Acceptance] = []
    status: dict[int, str] = {}
    for a in acceptances:
        outcomes = tuple(r for r in results if a.covers(r))
        findings = [r for r in outcomes if r.verdict is Verdict.refuted]
        if not outcomes:
            not_applicable.append(a)
            status[id(a)] = "not_applicable"
        elif not findings and all(r.kind in ("fuzz", "campaign") and r.verdict is Verdict.not_refuted for r in outcomes):
            # A search that found nothing at its budget is no evidence the accepted failure is gone.
            status[id(a)] = "unobserved"
        elif not findings:
            stale.append((a, outcomes))
            status[id(a)] = "stale"
        else:
            matched = [r for r in findings if (sig := signature(r)) is not None and a.signature.admits(sig)]
            accepted += [(r, a) for r in matched]
            status[id(a)] = "matched" if matched else "unobserved"
    # A campaign reports one finding; an obligation may accept several classes. A finding no
    # acceptance of its obligation names is of a new class, and those acceptances say so.
    matched_ids = {id(r) for r, _ in accepted}
    for a in acceptances:
        for r in results:
            if a.covers(r) and r.verdict is Verdict.refuted and id(r) not in matched_ids:
                mismatched.append((r, a))
                status[id(a)] = "mismatched"
    excused = {id(r) for r, _ in accepted}
    failing = tuple(r for r in results if r.fails_run and id(r) not in excused)
    overall = _overall(results, failing, accepted, stale, strict)
    findings_ = tuple(
        _finding(r, accepted, mismatched) for r in results if r.role == "requirement" and r.verdict is Verdict.refuted
    )
    record = Judged(
        overall, tuple(AcceptanceRecord(a.signature, a.reason, a.where, status[id(a)]) for a in acceptances), findings_
    )
    return Judgement(failing, tuple(accepted), tuple(stale), tuple(not_applicable), tuple(mismatched), overall, record)


def _finding(
    r: Result, accepted: Sequence[tuple[Result, Acceptance]], mismatched: Sequence[tuple[Result, Acceptance]]
) -> FindingRecord:
    sig = signature(r)
    by = next((a for x, a in accepted if x is r), None)
    if by is not None:
        return FindingRecord(r.id, r.variant or "", sig, by.where)
    other = next((a for x, a in mismatched if x is r), None)
    if other is not None:
        why = f"new class: {sig.line() if sig else '-'} (accepted: {other.signature.line()})"
    elif r.kind not in ACCEPTABLE_KINDS:
        why = f"a {r.kind} obligation cannot be accepted"
    else:
        why = "no acceptance names this obligation"
    return FindingRecord(r.id, r.variant or "", sig, "", why)


def _overall(
    results: Sequence[Result],
    failing: Sequence[Result],
    accepted: Sequence[tuple[Result, Acceptance]],
    stale: Sequence[object],
    strict: bool,
) -> OverallVerdict:
    reqs = [r for r in results if r.role == "requirement"]
    sigs = [s for s in (signature(r) for r, _ in accepted) if s is not None]
    risks = tuple(
        RiskTally(f, sum(s.failure == f for s in sigs), tuple(sorted({s.sonar for s in sigs if s.failure == f})))
        for f in dict.fromkeys(s.failure for s in sigs)
    )
    if not reqs:
        verdict, code = Overall.empty, 1
    elif failing or stale or (strict and accepted):
        verdict, code = Overall.failed, 1
    elif accepted:
        verdict, code = Overall.accepted_risks, 0
    else:
        verdict, code = Overall.passed, 0
    return OverallVerdict(
        verdict=verdict,
        exit_code=code,
        strict=strict,
        requirements=len(reqs),
        proved=sum(r.verdict is Verdict.proved for r in reqs),
        not_refuted=sum(r.verdict is Verdict.not_refuted for r in reqs),
        accepted=len(accepted),
        failing=len(failing),
        stale=len(stale),
        risks=risks,
        seed_dependent=tuple(
            f"{r.id} ({r.variant}) refuted at {r.details.stability.refuted}/{len(r.details.stability.runs)} seeds"
            for r in reqs
            if isinstance(r.details, FuzzDetails) and r.details.stability is not None and not r.details.stability.stable
        ),
    )


def load_acceptances(path: str | Path) -> tuple[Acceptance, ...]:
    """Acceptances from a TOML file; any malformed entry is an InputError naming it."""
    return acceptances_from_dict(read_toml(path, "accept", InputError), str(Path(path)))


def acceptances_from_dict(data: Mapping[str, Any], where: str = "accept") -> tuple[Acceptance, ...]:
    """Acceptances from parsed TOML data (``{"format_version": 2, "accept": [{...}, ...]}``)."""
    from nav_impl.sim.sonar import SONAR_MODELS

    unknown = sorted(set(data) - {"accept", "format_version"})
    if unknown:
        raise InputError(
            f"{where}: {unknown[0]}={data[unknown[0]]!r}: unknown key (expected format_version and [[accept]] tables)"
        )
    version = data.get("format_version")
    if type(version) is not int or version != FORMAT_VERSION:
        raise InputError(
            f"{where}: format_version={version!r}: expected {FORMAT_VERSION} (each entry names its finding's signature)"
        )
    rows = data.get("accept", [])
    if not isinstance(rows, list):
        raise InputError(f"{where}: accept={rows!r}: expected an array of tables ([[accept]])")
    out: list[Acceptance] = []
    for i, row in enumerate(rows):
        name = f"{where}: accept[{i}]"
        if not isinstance(row, dict):
            raise InputError(f"{name}={row!r}: expected a table with keys {', '.join(_REQUIRED)}")
        for key in row:
            if key not in _KEYS:
                raise InputError(f"{name}.{key}={row[key]!r}: unknown key (allowed: {', '.join(_KEYS)})")
        for key in _REQUIRED:
            if key not in row:
                raise InputError(f"{name}.{key}=None: missing key")
        for key, value in row.items():
            if not isinstance(value, str) or not value.strip():
                raise InputError(f"{name}.{key}={value!r}: expected a non-empty string")
        _check_choice(name, row, "variant", tuple(configs()))  # built-ins and registered user controllers
        _check_choice(name, row, "sonar", SONAR_MODELS)
        _check_choice(name, row, "failure", FAILURES)
        failure = row["failure"]
        need = {"collision": ("state", "obstacle", "sector"), "deadlock": ("deadlock",), "timeout": ()}[failure]
        if failure == "deadlock":
            _check_choice(name, row, "deadlock", DEADLOCK_RULES)
            need = ("deadlock", "state") if row["deadlock"] == "stall" else need
        if "sector" in row and not SECTOR.fullmatch(row["sector"]):
            raise InputError(f"{name}.sector={row['sector']!r}: expected 'beam K', 'gap I-J', 'beam', 'gap' or 'outside'")
        for key in ("state", "obstacle", "sector", "deadlock"):
            if key in need and key not in row:
                raise InputError(f"{name}.{key}=None: missing key (a {failure} signature needs {', '.join(need)})")
            if key not in need and key in row:
                raise InputError(
                    f"{name}.{key}={row[key]!r}: not part of a {failure} signature (expected {', '.join(need) or 'none'})"
                )
        sig = Signature(
            row["id"].strip(),
            row["variant"],
            row["sonar"],
            failure,
            row.get("state", ""),
            row.get("obstacle", ""),
            row.get("deadlock", ""),
            row.get("sector", ""),
        )
        a = Acceptance(sig, " ".join(row["reason"].split()), where=name)
        for b in out:
            if a.signature.admits(b.signature) or b.signature.admits(a.signature):
                raise InputError(f"{name}={a.key!r}: this finding is accepted twice (also {b.where.split(': ')[-1]})")
        out.append(a)
    return tuple(out)


def _check_choice(name: str, row: Mapping[str, Any], key: str, allowed: Sequence[str]) -> None:
    if row[key] not in allowed:
        raise InputError(f"{name}.{key}={row[key]!r}: expected one of {', '.join(allowed)}")


def check_catalogue(acceptances: Sequence[Acceptance], kinds: Mapping[str, str]) -> None:
    """Refuse an acceptance that names no obligation of the catalogue (``kinds``: id -> kind) or a
    proof obligation (only closed-loop findings can be accepted)."""
    for a in acceptances:
        kind = kinds.get(a.id)
        if kind is None:
            raise InputError(f"{a.where}.id={a.id!r}: no obligation of the catalogue has this id")
        if kind not in ACCEPTABLE_KINDS:
            raise InputError(
                f"{a.where}.id={a.id!r}: a {kind} property cannot be accepted "
                f"(only closed-loop findings: {', '.join(ACCEPTABLE_KINDS)})"
            )
