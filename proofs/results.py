"""Verdicts and results: frozen objects that every output (table, JSON, JUnit, report) renders.

``proved`` only ever comes from a solver answering unsat (or a symbolic identity simplifying to
zero); ``not_refuted`` is what a search or a sample that found nothing reports, and is never
shown as proved. Each result carries its kind's typed witness and details (``proofs.records``);
``proofs.schema`` writes and reads them as results.json.
"""

from __future__ import annotations

import enum
import json
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from proofs.records import Details, Judged, Witness


class Verdict(enum.StrEnum):
    """What an obligation's check concluded."""

    proved = "proved"
    refuted = "refuted"
    not_refuted = "not_refuted"
    unknown = "unknown"
    error = "error"
    # Mutation analysis (``navproof mutate``): what the evidence made of one mutant.
    killed = "killed"
    survived = "survived"
    equivalent = "equivalent"


#: The kinds of obligation a check runs.
KINDS = ("symbolic", "smt", "fuzz", "sim", "campaign")
#: Kinds decided by running episodes: they can fail to refute, never prove.
SEARCH_KINDS = ("fuzz", "sim", "campaign")
#: A mutant's result: how the obligations above judged one mutated controller.
MUTATION = "mutation"
#: A black-box controller's property (``navproof blackbox``): proved by z3 or tested (details.evidence).
BLACKBOX = "blackbox"
#: Every kind a result may have.
RESULT_KINDS = (*KINDS, MUTATION, BLACKBOX)
#: The verdicts of a mutant, and those only a mutant has.
MUTATION_VERDICTS = (Verdict.killed, Verdict.survived, Verdict.equivalent, Verdict.unknown, Verdict.error)
_MUTANT_ONLY = (Verdict.killed, Verdict.survived, Verdict.equivalent)
ROLES = ("requirement", "audit")


@dataclass(frozen=True)
class Result:
    """The outcome of one obligation for one configuration."""

    id: str
    kind: str
    variant: str | None
    role: str
    verdict: Verdict
    seconds: float
    statement: str
    witness: Witness | None = None
    message: str = ""
    details: Details | None = None

    def __post_init__(self) -> None:
        # Imported here: proofs.records types its steps with this module's Verdict.
        from proofs.records import DETAILS, WITNESSES

        assert self.kind in RESULT_KINDS, self.kind
        assert self.role in ROLES, self.role
        assert isinstance(self.verdict, Verdict), self.verdict
        assert self.details is None or isinstance(self.details, DETAILS[self.kind]), (self.id, type(self.details))
        assert self.witness is None or isinstance(self.witness, WITNESSES[self.kind]), (self.id, type(self.witness))
        # Falsification can fail to refute, never prove; z3 proofs never merely "not refute".
        assert not (self.kind in SEARCH_KINDS and self.verdict is Verdict.proved), self.id
        assert not (self.kind == "smt" and self.verdict is Verdict.not_refuted), self.id
        evidence = getattr(self.details, "evidence", "") if self.kind == BLACKBOX else ""
        assert not (evidence == "testing" and self.verdict is Verdict.proved), self.id
        assert not (self.verdict is Verdict.refuted and self.witness is None), self.id
        # A mutant is killed, survives or is equivalent; an obligation never is.
        assert (self.verdict in MUTATION_VERDICTS) if self.kind == MUTATION else (self.verdict not in _MUTANT_ONLY), self.id

    @property
    def passes(self) -> bool:
        """Whether this result lets a run succeed: proved, or (a search or a sample) not refuted; for
        a mutant, killed or equivalent (a survivor is a bug the evidence misses)."""
        return self.verdict in (Verdict.proved, Verdict.not_refuted, Verdict.killed, Verdict.equivalent)

    @property
    def fails_run(self) -> bool:
        """A requirement that does not pass fails the run; audits never do."""
        return self.role == "requirement" and not self.passes

    def witness_line(self) -> str:
        """The witness in one short line for tables."""
        return self.witness.line() if self.witness is not None else ""

    def to_json(self) -> dict[str, Any]:
        """The JSON object of one obligation (``proofs.schema.result_json``)."""
        from proofs.schema import result_json

        return result_json(self)


@dataclass(frozen=True)
class RunResults:
    """All results of one run, with the context a report needs."""

    results: tuple[Result, ...]
    params: Mapping[str, Any]
    navproof_version: str
    environment: Mapping[str, Any] = field(default_factory=dict)
    judged: Judged | None = None  # check's overall verdict, acceptances and findings

    @property
    def exit_code(self) -> int:
        """The overall verdict's when the run was judged; else 0 when no requirement fails, 1
        otherwise (2 is the CLI's, for usage errors)."""
        if self.judged is not None:
            return self.judged.overall.exit_code
        return 1 if any(r.fails_run for r in self.results) else 0

    def to_json(self) -> dict[str, Any]:
        """The results document (its JSON Schema ships as proofs/results.schema.json)."""
        from proofs.schema import run_json

        return run_json(self)

    def dumps(self) -> str:
        """JSON text of ``to_json``."""
        return json.dumps(self.to_json(), indent=2, allow_nan=False) + "\n"

    @staticmethod
    def from_json(obj: Any) -> RunResults:
        """Inverse of ``to_json``: the document is validated against the shipped schema, then decoded."""
        from proofs.schema import load_results

        return load_results(obj)


@dataclass(frozen=True)
class Counts:
    """How many results have each verdict, and how many requirements fail."""

    total: int
    per_verdict: tuple[tuple[Verdict, int], ...]
    failing: int

    @staticmethod
    def of(results: Iterable[Result]) -> Counts:
        """The counts of ``results``."""
        rs = list(results)
        return Counts(len(rs), tuple((v, sum(r.verdict is v for r in rs)) for v in Verdict), sum(r.fails_run for r in rs))

    def verdicts_line(self) -> str:
        """``N obligations: a proved, b refuted, ...`` (only the verdicts that occur)."""
        return f"{self.total} obligations: " + ", ".join(f"{n} {v.value}" for v, n in self.per_verdict if n)


def _jsonable(x: Any) -> Any:
    """JSON-safe copy of free-form data (parameters, versions, CLI output): non-finite floats
    become strings ("nan", "inf", "-inf"), enums their values, numpy scalars plain numbers."""
    if isinstance(x, float):
        return x if math.isfinite(x) else repr(x)
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, enum.Enum):
        return x.value
    if x is None or isinstance(x, (str, int, bool)):
        return x
    if hasattr(x, "item"):  # numpy scalars
        return _jsonable(x.item())
    return str(x)
