"""Ask z3 one question within a budget, in one semantics after another, until a witness replays.

In each semantics: sat gives a model, the encoding turns it into raw readings, and the replay on
the compiled controller decides. A model that does not replay is either refined away (the double
semantics learns the true D_i of the readings it chose, which keeps the encoding sound) or, when
nothing is left to learn (a real-arithmetic model that lands on the other side of a threshold once
rounded to doubles), handed to the next semantics. Only unsat in every semantics means "absent".
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import z3

from proofs.smt.budget import Budget
from proofs.smt.claims import Encoding, Question, Search
from proofs.smt.margin import keeps
from proofs.smt.replay import Witness

#: Refinement rounds in one semantics before giving up on a question (answer ``unknown``).
MAX_ROUNDS = 60
#: Where a witness is the proof: how far (metres) every comparison of its real model is asked to
#: stay from equality, so the readings rounded to doubles take the same branches; and the most
#: time (seconds) that first question may take before the ordinary ``ask``.
CLEAR_M = 1e-9
CLEAR_S = 5.0

FOUND, ABSENT, UNREALISABLE, UNKNOWN = "found", "absent", "unrealisable", "unknown"


@dataclass(frozen=True)
class Answer:
    """The answer to one question: a replaying witness, absent, unrealisable or unknown."""

    status: str
    witness: Witness | None = None
    semantics: str = ""
    note: str = ""
    unreplayed: Witness | None = None  # the last model that did not replay, for a fallback


def _ask_one(question: Question, enc: Encoding, budget: Budget, margin_m: float = 0.0) -> Answer:
    """Ask ``question`` in ``enc``; a model that does not replay and leaves nothing to learn is
    asked again in a z3 context of its own, where the model z3 picks does not depend on what this
    process asked before (a leaf that needs an exact tie between two readings replays only from
    a model whose tie survives rounding, and whether the shared context's model does varied)."""
    a = _ask_in(question, enc, budget, margin_m, None)
    if a.status != UNREALISABLE:
        return a
    again = _ask_in(question, enc, budget, margin_m, z3.Context())
    return again if again.status == FOUND else a


def _ask_in(question: Question, enc: Encoding, budget: Budget, margin_m: float, ctx: z3.Context | None) -> Answer:
    formula = question.formula(enc)  # before the constraints: it may create the mirror point

    def here(e: z3.BoolRef) -> z3.BoolRef:
        return e if ctx is None else e.translate(ctx)

    s = z3.Solver() if ctx is None else z3.Solver(ctx=ctx)
    s.add(*(here(c) for c in enc.constraints()))
    s.add(here(formula))
    if margin_m > 0:
        s.add(here(keeps(enc, question, margin_m)))
    last: Witness | None = None
    search = Search()
    for _ in range(MAX_ROUNDS):
        r = budget.check(s)
        if r is None:
            return Answer(UNKNOWN, semantics=enc.semantics, note=budget.why())
        if r == z3.unsat:
            if search.narrowed:
                return Answer(UNKNOWN, semantics=enc.semantics, note="no replaying witness in the narrowed search")
            return Answer(ABSENT, semantics=enc.semantics)
        if r == z3.unknown:
            return Answer(UNKNOWN, semantics=enc.semantics, note=budget.why(s))
        model = s.model() if ctx is None else s.model().translate(z3.main_ctx())
        w, refine = enc.concretize(model, search)
        if w is not None and question.shows(w):
            return Answer(FOUND, w, enc.semantics)
        last = w or last
        if not refine:
            return Answer(
                UNREALISABLE,
                semantics=enc.semantics,
                unreplayed=last,
                note=f"{enc.semantics} model does not replay on the controller",
            )
        s.add(*(here(c) for c in refine))
    return Answer(UNKNOWN, semantics=enc.semantics, note=f"no replaying witness after {MAX_ROUNDS} refinements")


def ask(question: Question, encodings: Sequence[Encoding], budget: Budget, margin_m: float = 0.0) -> Answer:
    """Ask ``question`` in each encoding in turn (with every comparison of its tree at least
    ``margin_m`` from equality, when positive); the first replaying witness wins."""
    answers: list[Answer] = []
    for enc in encodings:
        a = _ask_one(question, enc, budget, margin_m)
        if a.status == FOUND:
            earlier = [b for b in answers if b.status == UNREALISABLE]
            note = "; ".join(f"{b.note}, witness found in {enc.semantics} semantics" for b in earlier)
            return Answer(FOUND, a.witness, a.semantics, note)
        answers.append(a)
    for status in (UNKNOWN, UNREALISABLE):
        hit = [a for a in answers if a.status == status]
        if hit:
            return Answer(status, semantics=hit[0].semantics, note=hit[0].note, unreplayed=hit[0].unreplayed)
    return Answer(ABSENT, semantics="+".join(e.semantics for e in encodings))


def ask_witness(question: Question, encodings: Sequence[Encoding], budget: Budget) -> Answer:
    """Ask a question whose witness is the proof (reachability, coverage): first, in real
    arithmetic, for a witness that keeps ``CLEAR_M`` from every threshold of the question's tree,
    then as ``ask``. A real model left free sits on a threshold (D^C = oP2 exactly) and rounding
    its readings to doubles moves it across, so it does not replay, and the IEEE search that
    follows is slow for a large array (16 sonars: minutes); the clear model replays at once.
    Only a found witness is taken from the first question: unsat there proves nothing."""
    real = [e for e in encodings if e.semantics == "real"]
    if question.tree is not None and real:
        a = _ask_one(question, real[0], budget.part(CLEAR_S), CLEAR_M)
        if a.status == FOUND:
            return a
    return ask(question, encodings, budget)
