"""Decide one catalogue property for one configuration (or any tree at its parameters): an Outcome.

``proved`` only ever means z3 answered unsat for every question of the negated claim in every
semantics the property is stated in (or, for reachability, that a witness replayed); a model
that replays is ``refuted`` with its witness; a model that cannot be made to replay is a toolkit
``error``; a timeout or a solver giving up is ``unknown``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import replace

from proofs.obligation import Outcome
from proofs.records import Margin, SmtDetails, SmtWitness
from proofs.results import Verdict
from proofs.smt import margin
from proofs.smt.budget import Budget
from proofs.smt.claims import Encoding, Question, questions, reaches
from proofs.smt.coverage import coverage
from proofs.smt.doubles import DoubleEncoding
from proofs.smt.margin import measure
from proofs.smt.reals import RealEncoding, free_params
from proofs.smt.replay import Witness
from proofs.smt.solve import ABSENT, FOUND, UNKNOWN, UNREALISABLE, Answer, ask, ask_witness
from spec.params import Params
from spec.properties import PARAMETRIC_BOX, Property
from spec.regions import regions
from spec.rules import Tree
from spec.supervisor import quantities

_SEMANTICS_TEXT = {"real": "real arithmetic", "double": "IEEE doubles"}


def encodings(prop: Property, params: Params) -> list[Encoding]:
    """The encodings a property is decided in, real first (it gives rounder witnesses)."""
    out: list[Encoding] = []
    if "real" in prop.semantics:
        out.append(RealEncoding(params))
    if "double" in prop.semantics:
        out.append(DoubleEncoding(params, prop.domain))
    return out


def smt_witness(question: Question, a: Answer, margin: Margin | None = None) -> SmtWitness:
    """The reported witness: the inputs, what the controller does on them, the semantics, and
    (for a refutation) its margin to the nearest threshold."""
    assert a.witness is not None
    return SmtWitness(a.witness.inputs(), question.describe(a.witness), a.semantics, margin=margin)


#: Where a model did not replay: another way to ask the question (margin to keep, budget).
Fallback = Callable[[Question, Answer, float, Budget], Answer]


def _realisable(w: Witness) -> bool:
    """Whether every reading is a sonar range (finite, non-negative), where exact geometry applies."""
    return all(math.isfinite(d) and d >= 0.0 for d in w.ranges) and math.isfinite(w.rho) and w.rho >= 0.0


def _widest(
    qu: Question, a: Answer, encs: Sequence[Encoding], stop: Budget, fallback: Fallback | None = None
) -> tuple[Answer, Margin | None]:
    """The replaying witness of ``qu`` with the widest margin the solver gives within ``stop``:
    rungs of ``margin.LADDER`` above the first witness's margin, widest first. A witness with
    chosen parameters is widened at those parameters (exact, linear and fast; the parameters'
    free encoding would need Eq. 11's nonlinear fallback for every rung)."""
    assert a.witness is not None
    if qu.tree is None or not _realisable(a.witness):
        return a, None
    chosen = a.witness.free_params
    if chosen:
        encs, fallback = [RealEncoding(a.witness.params)], None
    first = measure(qu.tree, a.witness, qu.mirrored)
    best, best_m, floor, absent = a, first, 0.0, not chosen
    for rung in margin.rungs(first[0]):
        if stop.spent:
            absent = False
            break
        until = stop.part(margin.RUNG_S)
        b = ask(qu, encs, until, margin_m=rung)
        if b.status == UNREALISABLE and fallback is not None:
            b = fallback(qu, b, rung, until)
        if b.status == FOUND and b.witness is not None and _realisable(b.witness):
            # The rung's witness with the memory the solver chose for it: measured (and replayed)
            # from the initial memory instead, a latched witness loses both its branch and its margin.
            w = replace(b.witness, free_params=chosen or b.witness.free_params)
            b = Answer(FOUND, w, b.semantics, b.note)
            got = measure(qu.tree, w, qu.mirrored)
            if got[0] > best_m[0]:
                best, best_m, floor = b, got, rung
            absent = False  # a witness was found at this rung: whatever it measured, no unsat here
            break
        absent = absent and b.status == ABSENT
    knife = best_m[0] < margin.KNIFE_EDGE_M
    note = ""
    if knife:
        note = (
            f"no witness keeps {margin.KNIFE_EDGE_M * 1000:g} mm: unsat"
            if absent
            else "no wider witness found in the margin budget"
        )
    return best, Margin(best_m[0], best_m[1], best_m[2], floor, first[0], knife, note)


def _universal(
    prop: Property,
    tree: Tree,
    params: Params,
    budget: Budget,
    encs: Sequence[Encoding] | None = None,
    fallback: Fallback | None = None,
) -> Outcome:
    qs = questions(prop, tree, quantities(regions(params)), len(params.sensors))
    encs = list(encs) if encs is not None else encodings(prop, params)
    unknown: list[str] = []
    found: list[tuple[Question, Answer, Margin | None]] = []
    stop = budget  # the margin search's budget is one for the whole property, from its first witness
    for qu in qs:
        a = ask(qu, encs, budget)
        if a.status == UNREALISABLE and fallback is not None:
            a = fallback(qu, a, 0.0, budget)
        if a.status == FOUND:
            if not found:
                stop = budget.part(margin.BUDGET_S)
            wide, m = _widest(qu, a, encs, stop, fallback)
            found.append((qu, wide, m))
            if m is None or not m.knife_edge:
                break
            continue  # a knife-edge witness is reported only when no other question gives more margin
        if found:
            continue
        if a.status == UNKNOWN:
            unknown.append(f"{qu.label}: {a.note}")
        elif a.status != ABSENT:
            return Outcome(
                Verdict.error,
                message=f"{qu.label}: {a.note}; no witness replays (toolkit bug)",
                details=SmtDetails(
                    questions=len(qs),
                    semantics=tuple(e.semantics for e in encs),
                    unreplayed=a.unreplayed.inputs() if a.unreplayed else None,
                ),
            )
    details = SmtDetails(questions=len(qs), semantics=tuple(e.semantics for e in encs))
    if found:
        qu, a, m = max(found, key=lambda f: -1.0 if f[2] is None else f[2].exact_m)
        msg = f"{qu.label}: violated in {_SEMANTICS_TEXT[a.semantics]}, replayed on the scalar and numpy controller"
        if m is not None and m.knife_edge:
            msg += f"; knife-edge witness (margin {m.exact_m:.3g} m: {m.note})"
        return Outcome(Verdict.refuted, smt_witness(qu, a, m), msg + (f" ({a.note})" if a.note else ""), details)
    if unknown:
        return Outcome(Verdict.unknown, message="; ".join(unknown), details=details)
    sem = " and ".join(_SEMANTICS_TEXT[e.semantics] for e in encs)
    return Outcome(Verdict.proved, message=f"unsat in {sem} ({len(qs)} question(s))", details=details)


def _reach(prop: Property, tree: Tree, params: Params, budget: Budget) -> Outcome:
    assert prop.state is not None
    qu = reaches(tree, prop.state)
    encs = encodings(prop, params)
    a = ask_witness(qu, encs, budget)
    details = SmtDetails(
        questions=1, semantics=tuple(e.semantics for e in encs), unreplayed=a.unreplayed.inputs() if a.unreplayed else None
    )
    if a.status == FOUND:
        return Outcome(Verdict.proved, smt_witness(qu, a), f"reached in {_SEMANTICS_TEXT[a.semantics]}, replayed", details)
    if a.status == ABSENT:
        return Outcome(
            Verdict.refuted,
            SmtWitness(unreachable_state=prop.state.value),
            f"no input reaches {prop.state.value} (unsat in every semantics)",
            details,
        )
    if a.status == UNKNOWN:
        return Outcome(Verdict.unknown, message=a.note, details=details)
    return Outcome(Verdict.error, message=f"{a.note}; no witness replays (toolkit bug)", details=details)


def _parametric(prop: Property, tree: Tree, params: Params, budget: Budget) -> Outcome:
    def fallback(qu: Question, a: Answer, margin_m: float, until: Budget) -> Answer:
        # The relaxed model does not replay: its oP values are not Eq. 11's, or rounding its
        # parameters to doubles moved a threshold. Ask in double semantics at those parameters
        # (bit-exact, so its models replay), then with Eq. 11 exact (nonlinear, slower).
        if a.unreplayed is not None:
            at = a.unreplayed.params
            b = ask(qu, [DoubleEncoding(at)], until, margin_m)
            if b.status == FOUND:
                assert b.witness is not None
                w = replace(b.witness, params=at, free_params=a.unreplayed.free_params)
                return Answer(FOUND, w, "double", "parameters chosen in real arithmetic")
        return ask(qu, [RealEncoding(params, free_params(params, PARAMETRIC_BOX, exact=True))], until, margin_m)

    return _universal(prop, tree, params, budget, [RealEncoding(params, free_params(params, PARAMETRIC_BOX))], fallback)


def decide(prop: Property, tree: Tree, params: Params, budget_s: float) -> Outcome:
    """Decide ``prop`` for ``tree`` (a guarded supervisor tree) at ``params`` within ``budget_s``; the
    details say whether the property only restates a rule (its written label, or z3's)."""
    budget = Budget(budget_s)
    match prop.kind:
        case "reach":
            out = _reach(prop, tree, params, budget)
        case "coverage":
            out = coverage(tree, encodings(prop, params), budget)
        case "parametric":
            out = _parametric(prop, tree, params, budget)
        case _:
            out = _universal(prop, tree, params, budget)
    return _labelled(out, prop, tree, params, budget)


def _labelled(out: Outcome, prop: Property, tree: Tree, params: Params, budget: Budget) -> Outcome:
    """``out`` with its property's label: the written one, or for a proved ``never`` or parametric
    property z3's word on whether it only restates one rule of ``tree`` (``proofs.smt.restatement``):
    what a mutant's refutation by it is worth."""
    from proofs.smt.restatement import label

    details = out.details if isinstance(out.details, SmtDetails) else SmtDetails()
    if prop.label is not None:
        return replace(out, details=replace(details, claim=prop.label.claim, claim_reason=prop.label.reason))
    if out.verdict is not Verdict.proved:
        return out
    got = label(prop, tree, params, budget)
    return replace(out, details=replace(details, claim=got.claim, claim_reason=got.reason, restated=got.restated))
