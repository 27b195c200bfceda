"""The journal of a mutation run: each judged mutant kept as it finishes, so that a stopped run resumes.

A full layer takes from minutes (the tree) to hours (the pipeline, whose command-level oracles
are slow); a run stopped half way would otherwise lose every verdict. Each decided mutant
(killed, survived or equivalent) is appended, one results document a line, to a file in the cache
folder whose name is a digest of everything its verdicts depend on: the source of the three
packages (the mutation analysis's own included), the configuration's inputs, the oracles with
their budgets and the mutation options. A run with the same digest takes those verdicts and
judges only the rest; an undecided mutant is judged again. A line cut short by a stop is skipped.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from pathlib import Path

from proofs import __version__
from proofs.obligation import Obligation
from proofs.results import Result, RunResults, Verdict
from proofs.run.runner import Display
from proofs.schema import load_results
from spec.errors import NavproofError

#: Verdicts worth keeping: a decided judgement (an unknown or error is asked again).
_KEPT = (Verdict.killed, Verdict.survived, Verdict.equivalent)


def digest(*parts: str) -> str:
    """A digest of the mutation analysis's sources and ``parts`` (the baseline's digest, the options)."""
    h = hashlib.sha256()
    for f in sorted(Path(__file__).resolve().parent.glob("*.py")):
        h.update(f.name.encode() + b"\0" + f.read_bytes())
    for p in parts:
        h.update(b"|" + p.encode())
    return h.hexdigest()[:16]


class Journal:
    """One run's journal file: what it already holds, and a display that appends as mutants finish."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def done(self) -> dict[str, Result]:
        """The decided mutants of earlier runs with this digest, by id."""
        if not self.path.exists():
            return {}
        out: dict[str, Result] = {}
        for line in self.path.read_text(encoding="utf-8").splitlines():
            try:
                (r,) = load_results(json.loads(line)).results
            except (ValueError, NavproofError):
                continue  # a line a stop cut short
            if r.verdict in _KEPT:
                out[r.id] = r
        return out

    def keep(self, result: Result) -> None:
        """Append one decided result."""
        if result.verdict not in _KEPT:
            return
        self.path.parent.mkdir(parents=True, exist_ok=True)
        line = json.dumps(RunResults((result,), {}, __version__).to_json(), allow_nan=False)
        with self.path.open("a", encoding="utf-8") as f:
            f.write(line + "\n")

    def display(self, inner: Display) -> Display:
        """``inner``, and every finished mutant kept."""
        return _Keeping(self, inner)


class _Keeping:
    """A display that forwards to another and keeps each finished result in the journal."""

    def __init__(self, journal: Journal, inner: Display) -> None:
        self.journal, self.inner = journal, inner

    def started(self, ob: Obligation) -> None:
        self.inner.started(ob)

    def advanced(self, ob: Obligation, done: int, total: int) -> None:
        self.inner.advanced(ob, done, total)

    def finished(self, ob: Obligation, result: Result) -> None:
        self.journal.keep(result)
        self.inner.finished(ob, result)

    def tick(self) -> None:
        self.inner.tick()


def resumed(obligations: Sequence[Obligation], journal: Journal) -> tuple[list[Obligation], dict[str, Result]]:
    """The obligations still to judge, and the journal's results for the others."""
    done = journal.done()
    return [ob for ob in obligations if ob.id not in done], {ob.id: done[ob.id] for ob in obligations if ob.id in done}


__all__ = ["Journal", "digest", "resumed"]
