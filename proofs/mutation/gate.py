"""The mutation gate: what ``navproof mutate``'s exit code says about a run.

A run passes when no tree or pipeline layer it judged scores (killed over the mutants not proved
equivalent) under its floor, and no mutant that the recorded full run killed is now left
unkilled: a survivor, or undecided, since an unknown is never a pass. The record
(``killed.json`` beside this module, per configuration and layer, rewritten by
``--record-killed`` from a run that judged a whole layer) holds the floor, the recorded score
rounded down to a whole percent (a ratchet: a later record only raises it while kills are
added), and the kills; a layer with no record is held to the issue's target, ``TARGET``. Only
kills by an SMT proof are recorded: z3's budget is in its own resource units, so they come out
the same on any machine, where a kill by a search or a sympy check under a CPU-time budget may
not (the floor's rounding leaves room for those).
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from proofs.records import MutationDetails
from proofs.render.atomic import write_text_atomic
from proofs.results import Result, Verdict
from spec.errors import InputError

#: The score issue 13 asks of a layer (corrected kills >= 98% of its non-equivalent mutants).
TARGET = 0.98

#: The layers held to a score (the simulator's mutants check the harness and are few: only their
#: recorded kills are gated).
SCORED_LAYERS = ("tree", "pipeline")

#: Where the floor and kills of the last recorded full run of each configuration and layer are kept.
KILLED = Path(__file__).with_name("killed.json")


@dataclass(frozen=True)
class Recorded:
    """One layer's record: the floor its score may not fall under, and the mutants it killed by proof."""

    floor: float
    killed: tuple[str, ...]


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
    """The layers under their floor (with it) and the recorded kills lost, of one run."""

    below: tuple[tuple[str, float], ...]
    lost: tuple[str, ...]

    @property
    def exit_code(self) -> int:
        """0 when the run passes the gate, 1 otherwise."""
        return 1 if self.below or self.lost else 0

    def lines(self) -> list[str]:
        """What failed, one line each (none when the gate passes)."""
        out = [f"gate: layer {layer} scores under its floor {floor:.0%}" for layer, floor in self.below]
        return out + [f"gate: {mid} was killed by proof in the recorded run and is not killed now" for mid in self.lost]


def _load(path: Path) -> dict[str, dict[str, Recorded]]:
    if not path.exists():
        return {}
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        return {
            str(c): {str(layer): Recorded(float(r["floor"]), tuple(r["killed"])) for layer, r in layers.items()}
            for c, layers in doc.items()
        }
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputError(f"killed={str(path)!r}: cannot read the recorded kills ({exc})") from exc


def gate(results: Sequence[Result], config: str, path: Path = KILLED) -> Gate:
    """The gate of a run of ``config``: every judged tree or pipeline layer's score against its floor
    (``TARGET`` without a record), and every recorded kill judged in this run against its verdict now."""
    recorded = _load(path).get(config, {})
    below: list[tuple[str, float]] = []
    lost: list[str] = []
    for layer, rs in _layers(results).items():
        rec = recorded.get(layer)
        floor = TARGET if rec is None else rec.floor
        s = score(rs)
        if layer in SCORED_LAYERS and s is not None and s < floor:
            below.append((layer, floor))
        now = {r.id: r.verdict for r in rs}
        lost += [mid for mid in (rec.killed if rec else ()) if mid in now and now[mid] is not Verdict.killed]
    return Gate(tuple(below), tuple(lost))


def _proved_kill(r: Result) -> bool:
    """Whether ``r`` was killed by an SMT obligation (a kill that does not depend on the machine's speed)."""
    return r.verdict is Verdict.killed and isinstance(r.details, MutationDetails) and r.details.kills[0].kind == "smt"


def record(results: Sequence[Result], config: str, path: Path = KILLED) -> list[str]:
    """Record each layer of ``results`` judged in full as ``config``'s (its floor never lowered); the layers recorded."""
    doc = _load(path)
    done = []
    for layer, rs in _layers(results).items():
        total = max(r.details.layer_mutants for r in rs if isinstance(r.details, MutationDetails))
        if len(rs) != total:
            raise InputError(f"record_killed={layer!r}: {len(rs)} of {total} mutants judged; record a full layer only")
        old = doc.get(config, {}).get(layer)
        floor = math.floor(100.0 * (score(rs) or 0.0)) / 100.0
        kept = Recorded(max(floor, old.floor) if old else floor, tuple(sorted(r.id for r in rs if _proved_kill(r))))
        doc.setdefault(config, {})[layer] = kept
        done.append(layer)
    out = {c: {layer: {"floor": r.floor, "killed": list(r.killed)} for layer, r in layers.items()} for c, layers in doc.items()}
    write_text_atomic(path, json.dumps(out, indent=1, sort_keys=True) + "\n")
    return done


__all__ = ["KILLED", "SCORED_LAYERS", "TARGET", "Gate", "Recorded", "gate", "record", "score"]
