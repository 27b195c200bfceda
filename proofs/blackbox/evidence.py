"""The typed results of a black-box check, and the report that keeps proof apart from testing.

Each result names how it was decided: ``z3`` (the function run on symbolic doubles: ``proved``
means for every input of the domain), ``hypothesis`` (property-based tests: ``not_refuted`` with
the number of examples, never ``proved``) or ``simulation`` (falsification campaigns in the
reference simulator: ``not_refuted`` with the episodes run). A ``refuted`` result carries the
witness that was replayed on the function before it was reported.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from typing import Any

from proofs.results import Verdict

#: How a result was decided, and which kind of evidence that is.
METHODS = {"z3": "proof", "hypothesis": "testing", "simulation": "testing"}


@dataclass(frozen=True)
class Witness:
    """A replayed counterexample: the input (readings, goal, pose) or the episode, and what went wrong."""

    problem: str
    readings: tuple[float, ...] = ()
    goal: tuple[float, ...] = ()
    pose: tuple[float, ...] = ()
    command: tuple[float, ...] = ()
    rho_m: float | None = None
    xi_rad: float | None = None
    episode: dict[str, Any] = field(default_factory=dict)
    replayed: bool = False

    def line(self) -> str:
        """The witness in one line."""
        if self.episode:
            return f"{self.problem}; episode {self.episode}"
        out = f"{self.problem}; readings={list(self.readings)!r} goal={list(self.goal)!r} pose={list(self.pose)!r}"
        return out + (f" -> (v, omega)={list(self.command)!r}" if self.command else "")


@dataclass(frozen=True)
class BlackBoxResult:
    """One property of one black box: its verdict, how it was decided and on how many examples."""

    id: str
    statement: str
    verdict: Verdict
    method: str
    examples: int
    message: str
    seconds: float
    witness: Witness | None = None

    def __post_init__(self) -> None:
        assert self.method in METHODS, self.method
        # Testing can fail to refute, never prove; a proof never merely "not refutes".
        assert not (METHODS[self.method] == "testing" and self.verdict is Verdict.proved), self.id
        assert not (self.verdict is Verdict.refuted and self.witness is None), self.id

    @property
    def evidence(self) -> str:
        """``proof`` or ``testing``."""
        return METHODS[self.method]

    @property
    def passes(self) -> bool:
        """Proved, or tested without a counterexample."""
        return self.verdict in (Verdict.proved, Verdict.not_refuted)


@dataclass(frozen=True)
class BlackBoxReport:
    """Everything one black-box check found, and what it did not check."""

    controller: str
    results: tuple[BlackBoxResult, ...]
    not_applicable: tuple[tuple[str, str], ...]
    notes: tuple[str, ...] = ()

    @property
    def exit_code(self) -> int:
        """0 when every result passes, else 1."""
        return 0 if all(r.passes for r in self.results) else 1

    def by_evidence(self, kind: str) -> tuple[BlackBoxResult, ...]:
        """The results that are ``proof`` or ``testing``."""
        return tuple(r for r in self.results if r.evidence == kind)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready document (non-finite floats as strings)."""
        return _jsonable(
            {
                "controller": self.controller,
                "results": [{**asdict(r), "evidence": r.evidence} for r in self.results],
                "not_applicable": [{"id": i, "reason": why} for i, why in self.not_applicable],
                "notes": list(self.notes),
            }
        )

    def dumps(self) -> str:
        """JSON text of ``to_json``."""
        return json.dumps(self.to_json(), indent=2, allow_nan=False) + "\n"

    def markdown(self) -> str:
        """The report: a proof section and a testing section, never one table for both."""
        lines = [f"# Black-box controller `{self.controller}`", ""]
        overall = "PASS" if self.exit_code == 0 else "FAIL"
        lines += [f"**{overall}**: {_count(self.results)}", ""]
        for kind, title, what in (
            ("proof", "Proof (z3 over every double of the domain)", "Proved: holds for every input of its domain."),
            (
                "testing",
                "Testing (hypothesis property tests, closed-loop simulation)",
                "Not refuted means no counterexample among the examples run: evidence, not a proof.",
            ),
        ):
            rows = self.by_evidence(kind)
            lines += [f"## {title}", "", what, ""]
            if not rows:
                lines += ["(none)", ""]
                continue
            lines += ["| id | verdict | method | examples | message |", "|---|---|---|---|---|"]
            for r in rows:
                msg = r.message + (f" Witness: {r.witness.line()}" if r.witness else "")
                lines.append(f"| {r.id} | {r.verdict.value} | {r.method} | {r.examples} | {msg.replace('|', '/')} |")
            lines.append("")
        if self.not_applicable:
            lines += ["## Not applicable", ""] + [f"- {i}: {why}" for i, why in self.not_applicable] + [""]
        if self.notes:
            lines += ["## Notes", ""] + [f"- {n}" for n in self.notes] + [""]
        return "\n".join(lines)

    def table(self) -> str:
        """A plain-text summary for the terminal."""
        out = []
        for kind in ("proof", "testing"):
            out.append(f"{kind}:")
            rows = self.by_evidence(kind) or ()
            out += [f"  {r.verdict.value:<12} {r.id:<28} {r.method:<10} {r.message}" for r in rows] or ["  (none)"]
        out += [f"not applicable: {i} ({why})" for i, why in self.not_applicable]
        out += [f"note: {n}" for n in self.notes]
        out.append(f"{'PASS' if self.exit_code == 0 else 'FAIL'}: {_count(self.results)}")
        return "\n".join(out)


def _count(results: tuple[BlackBoxResult, ...]) -> str:
    n = {v: sum(r.verdict is v for r in results) for v in Verdict}
    return ", ".join(f"{k} {v.value}" for v, k in n.items() if k) or "no results"


def _jsonable(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return repr(x)
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, Verdict):
        return x.value
    return x


__all__ = ["METHODS", "BlackBoxReport", "BlackBoxResult", "Witness"]
