"""The typed results of a black-box check, and the report that keeps proof apart from testing.

Each result names how it was decided: ``z3`` (the function run on symbolic doubles: ``proved``
means for every input of the domain), ``hypothesis`` (property-based tests: ``not_refuted`` with
the number of examples, never ``proved``) or ``simulation`` (falsification campaigns in the
reference simulator: ``not_refuted`` with the episodes run). A ``refuted`` result carries the
witness that was replayed on the function before it was reported.

Each result is also a shared ``proofs.results.Result`` of kind ``blackbox`` (``result``), so the
JSON (the results schema, proofs/results.schema.json), JUnit and the report render the same objects.
"""

from __future__ import annotations

from dataclasses import dataclass

from proofs.records import BlackBoxDetails, BlackBoxWitness
from proofs.results import BLACKBOX, Result, RunResults, Verdict

#: How a result was decided, and which kind of evidence that is.
METHODS = {"z3": "proof", "hypothesis": "testing", "simulation": "testing"}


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
    witness: BlackBoxWitness | None = None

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

    def details(self, controller: str) -> BlackBoxDetails:
        """How this result was decided, as the shared record's details."""
        return BlackBoxDetails(self.method, self.evidence, self.examples, controller)

    def result(self, controller: str) -> Result:
        """This result as the shared record (kind ``blackbox``, a requirement of ``controller``)."""
        return Result(
            self.id,
            BLACKBOX,
            controller,
            "requirement",
            self.verdict,
            self.seconds,
            self.statement,
            self.witness,
            self.message,
            self.details(controller),
        )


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

    def run_results(self) -> RunResults:
        """The report as a results document: each result a shared record; what did not apply and
        the notes in its environment, beside the versions that produced the evidence."""
        from proofs import __version__
        from proofs.run.record import environment

        env = {
            **environment(),
            "controller": self.controller,
            "not_applicable": "; ".join(f"{i}: {why}" for i, why in self.not_applicable),
            "notes": "; ".join(self.notes),
        }
        return RunResults(tuple(r.result(self.controller) for r in self.results), {}, __version__, env)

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


__all__ = ["METHODS", "BlackBoxReport", "BlackBoxResult"]
