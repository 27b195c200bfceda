"""Decide one catalogue property for one configuration (or any tree at its parameters): an Outcome.

``proved`` only ever means z3 answered unsat for every question of the negated claim in every
semantics the property is stated in (or, for reachability, that a witness replayed); a model
that replays is ``refuted`` with its witness; a model that cannot be made to replay is a toolkit
``error``; a timeout or a solver giving up is ``unknown``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

from proofs.obligation import Outcome
from proofs.records import SmtDetails, SmtWitness
from proofs.results import Verdict
from proofs.smt.claims import Encoding, Question, questions, reaches
from proofs.smt.coverage import coverage
from proofs.smt.doubles import DoubleEncoding
from proofs.smt.reals import RealEncoding, free_params
from proofs.smt.replay import Witness
from proofs.smt.solve import ABSENT, FOUND, UNKNOWN, UNREALISABLE, Answer, ask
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


def smt_witness(question: Question, a: Answer) -> SmtWitness:
    """The reported witness: the inputs, what the controller does on them, and the semantics."""
    assert a.witness is not None
    return SmtWitness(a.witness.inputs(), question.describe(a.witness), a.semantics)


Fallback = Callable[[Question, Answer], Answer]


def _universal(
    prop: Property,
    tree: Tree,
    params: Params,
    deadline: float,
    encs: Sequence[Encoding] | None = None,
    fallback: Fallback | None = None,
) -> Outcome:
    qs = questions(prop, tree, quantities(regions(params)), len(params.sensors))
    encs = list(encs) if encs is not None else encodings(prop, params)
    unknown: list[str] = []
    for qu in qs:
        a = ask(qu, encs, deadline)
        if a.status == UNREALISABLE and fallback is not None:
            a = fallback(qu, a)
        if a.status == FOUND:
            msg = f"{qu.label}: violated in {_SEMANTICS_TEXT[a.semantics]}, replayed on the scalar and numpy controller"
            details = SmtDetails(questions=len(qs), semantics=tuple(e.semantics for e in encs))
            return Outcome(Verdict.refuted, smt_witness(qu, a), msg + (f" ({a.note})" if a.note else ""), details)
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
    if unknown:
        return Outcome(Verdict.unknown, message="; ".join(unknown), details=details)
    sem = " and ".join(_SEMANTICS_TEXT[e.semantics] for e in encs)
    return Outcome(Verdict.proved, message=f"unsat in {sem} ({len(qs)} question(s))", details=details)


def _reach(prop: Property, tree: Tree, params: Params, deadline: float) -> Outcome:
    assert prop.state is not None
    qu = reaches(tree, prop.state)
    encs = encodings(prop, params)
    a = ask(qu, encs, deadline)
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


def _parametric(prop: Property, tree: Tree, params: Params, deadline: float) -> Outcome:
    def fallback(qu: Question, a: Answer) -> Answer:
        # The relaxed model does not replay: its oP values are not Eq. 11's, or rounding its
        # parameters to doubles moved a threshold. Ask in double semantics at those parameters
        # (bit-exact, so its models replay), then with Eq. 11 exact (nonlinear, slower).
        if a.unreplayed is not None:
            at = a.unreplayed.params
            b = ask(qu, [DoubleEncoding(at)], deadline)
            if b.status == FOUND:
                assert b.witness is not None
                w = Witness(b.witness.ranges, b.witness.rho, at, a.unreplayed.free_params)
                return Answer(FOUND, w, "double", "parameters chosen in real arithmetic")
        return ask(qu, [RealEncoding(params, free_params(params, PARAMETRIC_BOX, exact=True))], deadline)

    return _universal(prop, tree, params, deadline, [RealEncoding(params, free_params(params, PARAMETRIC_BOX))], fallback)


def decide(prop: Property, tree: Tree, params: Params, budget_s: float) -> Outcome:
    """Decide ``prop`` for ``tree`` (a guarded supervisor tree) at ``params`` within ``budget_s``."""
    deadline = time.monotonic() + budget_s
    match prop.kind:
        case "reach":
            return _reach(prop, tree, params, deadline)
        case "coverage":
            return coverage(tree, encodings(prop, params), deadline)
        case "parametric":
            return _parametric(prop, tree, params, deadline)
    return _universal(prop, tree, params, deadline)
