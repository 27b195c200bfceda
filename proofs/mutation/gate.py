"""The mutation gate: what ``navproof mutate``'s exit code says about a run.

A run passes when every tree or pipeline layer it judged scores at least ``THRESHOLD`` (killed over the mutants not
proved equivalent) and no mutant that a recorded full run killed (``killed.json`` beside this
module, per configuration and layer) is now left unkilled: a survivor, or undecided, since an
unknown is never a pass. The record is what makes a lost kill visible even where the score
stays above the threshold; ``--record-killed`` rewrites it from a full layer's run. Only kills by an
SMT proof are recorded: z3's budget is in its own resource units, so they come out the same on any
machine, where a kill by a search or a sympy check under a CPU-time budget may not.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from proofs.records import MutationDetails
from proofs.render.atomic import write_text_atomic
from proofs.results import Result, Verdict
from spec.errors import InputError

#: The score a layer must reach (issue 13: corrected kills >= 98% of its non-equivalent mutants).
THRESHOLD = 0.98

#: The layers the threshold applies to (the simulator's mutants check the harness and are few:
#: only their recorded kills are gated).
SCORED_LAYERS = ("tree", "pipeline")

#: Where the kills of the last recorded full run of each configuration and layer are kept.
KILLED = Path(__file__).with_name("killed.json")


def _layers(results: Sequence[Result]) -> dict[str, list[Result]]:
    out: dict[str, list[Result]] = {}
    for r in results:
        if isinstance(r.details, MutationDetails):
            out.setdefault(r.details.layer, []).append(r)
    return out


def score(rs: Sequence[Result]) -> float | None:
    """Killed over the mutants not proved equivalent (None when every one is equivalent)."""
    scored = [r for r in rs if r.verdict is not Verdict.equivalent]
    return sum(r.verdict is Verdict.killed for r in scored) / len(scored) if scored else None


@dataclass(frozen=True)
class Gate:
    """The layers under the threshold and the recorded kills lost, of one run."""

    below: tuple[str, ...]
    lost: tuple[str, ...]

    @property
    def exit_code(self) -> int:
        """0 when the run passes the gate, 1 otherwise."""
        return 1 if self.below or self.lost else 0

    def lines(self) -> list[str]:
        """What failed, one line each (none when the gate passes)."""
        out = [f"gate: layer {layer} scores under {THRESHOLD:.0%}" for layer in self.below]
        return out + [f"gate: {mid} was killed in the recorded run and is not killed now" for mid in self.lost]


def _load(path: Path) -> dict[str, dict[str, list[str]]]:
    if not path.exists():
        return {}
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InputError(f"killed={str(path)!r}: cannot read the recorded kills ({exc})") from exc
    return {str(c): {str(layer): list(ids) for layer, ids in layers.items()} for c, layers in doc.items()}


def gate(results: Sequence[Result], config: str, path: Path = KILLED) -> Gate:
    """The gate of a run of ``config``: every judged layer's score against ``THRESHOLD``, and every
    recorded kill of that configuration judged in this run against its verdict now."""
    recorded = _load(path).get(config, {})
    below, lost = [], []
    for layer, rs in _layers(results).items():
        s = score(rs)
        if layer in SCORED_LAYERS and s is not None and s < THRESHOLD:
            below.append(layer)
        now = {r.id: r.verdict for r in rs}
        lost += [mid for mid in recorded.get(layer, ()) if mid in now and now[mid] is not Verdict.killed]
    return Gate(tuple(below), tuple(lost))


def _proved_kill(r: Result) -> bool:
    """Whether ``r`` was killed by an SMT obligation (a kill that does not depend on the machine's speed)."""
    return r.verdict is Verdict.killed and isinstance(r.details, MutationDetails) and r.details.kills[0].kind == "smt"


def record(results: Sequence[Result], config: str, path: Path = KILLED) -> list[str]:
    """Record the kills of each layer of ``results`` judged in full as ``config``'s; the layers recorded."""
    doc = _load(path)
    done = []
    for layer, rs in _layers(results).items():
        total = max(r.details.layer_mutants for r in rs if isinstance(r.details, MutationDetails))
        if len(rs) != total:
            raise InputError(f"record_killed={layer!r}: {len(rs)} of {total} mutants judged; record a full layer only")
        doc.setdefault(config, {})[layer] = sorted(r.id for r in rs if _proved_kill(r))
        done.append(layer)
    write_text_atomic(path, json.dumps(doc, indent=1, sort_keys=True) + "\n")
    return done


__all__ = ["KILLED", "SCORED_LAYERS", "THRESHOLD", "Gate", "gate", "record", "score"]
