"""Killing by honest oracles: a mutant is killed when an obligation of ``prove`` or ``check`` refutes it
where the original was not refuted.

The oracles are the obligations themselves (SMT and symbolic first, then the falsification
campaigns at ``check``'s budget), run on the mutated controller through the pipeline
substitution (``spec.substitution``), so nothing is re-implemented for mutants. The original's
verdicts are computed once per run; each original obligation runs under an identity
substitution that notes whether it consulted the variant's pipeline at all, and one that did
not cannot see any mutant, so it is not rerun. An original refutation that goes away on the
mutant (an accepted finding that would go stale) is reported but never counts as a kill; nor
does an oracle that times out or fails on the mutant.

Only honest oracles kill. A property labelled ``restates`` in its catalogue (``spec.properties``,
``spec.commands``: a near-tautology a tree with the rule satisfies) and the translation validation
(an equality of the generated code with the model of the same source) would count a copy of the
rules as evidence: a refutation by one of them is recorded as ``restated`` and never counts, and
the fast budget does not stop there but asks them last, after every honest oracle.
"""

from __future__ import annotations

import hashlib
import json
import tempfile
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path

from proofs import __version__
from proofs.mutation.equivalence import EQUIVALENT, equivalence
from proofs.mutation.mutant import PipelineMutant
from proofs.mutation.sim import SimMutant
from proofs.obligation import Obligation, Outcome
from proofs.records import MutationDetails, MutationWitness, OracleVerdict
from proofs.render.atomic import write_text_atomic
from proofs.results import MUTATION, Result, RunResults, Verdict
from proofs.run.runner import BudgetOf, Display, run
from proofs.schema import load_results
from spec.commands import BY_ID as COMMAND_PROPERTIES
from spec.params import Params
from spec.pipeline import Pipeline
from spec.properties import BY_ID as SUPERVISOR_PROPERTIES
from spec.substitution import substituted

#: The order oracles are asked in: proofs first, then the closed-loop searches.
_ORDER = {"smt": 0, "symbolic": 1, "fuzz": 2, "sim": 3}


#: Oracles that state equality with the pipeline under test (a mutant applied to the model is
#: applied to the code too, and a kill by them would be a kill by a copy of the rules).
_EQUALITIES = ("IMPL-CONTROLLER-EQUIV-SCALAR", "IMPL-CONTROLLER-EQUIV-NUMPY")


def restates(oracle_id: str) -> bool:
    """Whether an oracle only restates the rules (its catalogue label, or an equality with the pipeline)."""
    if oracle_id in _EQUALITIES:
        return True
    prop = SUPERVISOR_PROPERTIES.get(oracle_id) or COMMAND_PROPERTIES.get(oracle_id)
    return prop is not None and prop.label.claim == "restates"


def key(ob: Obligation | Result) -> str:
    """An oracle's identity in one run: its id and configuration."""
    return f"{ob.id}@{ob.variant}"


@dataclass(frozen=True)
class Baseline:
    """The original's verdict on every oracle, and which oracles read the mutated variant's pipeline."""

    results: dict[str, Result]
    dependent: frozenset[str]

    def oracles(self, obligations: Sequence[Obligation]) -> list[Obligation]:
        """The obligations a mutant can change: honest oracles before restatements, proofs first,
        the quickest first within a kind (on the original), so that a mutant is killed soon."""
        deps = [ob for ob in obligations if key(ob) in self.dependent]
        return sorted(deps, key=lambda ob: (restates(ob.id), _ORDER.get(ob.kind, len(_ORDER)), self.results[key(ob)].seconds))


def _noting(flag: str, original: Pipeline, params: Params, law: str, policy: str) -> Pipeline:
    Path(flag).touch()
    return original


def _tracked(check: Callable[[float], Outcome], variant: str, flag: str, budget_s: float) -> Outcome:
    with substituted(variant, partial(_noting, flag)):
        return check(budget_s)


def baseline(
    obligations: Sequence[Obligation],
    variant: str,
    budget_of: BudgetOf,
    jobs: int,
    display: Display | None = None,
    cache: Path | None = None,
) -> Baseline:
    """Run every obligation on the original ``variant`` once (on ``jobs`` lanes), noting which read
    its pipeline; with ``cache``, a folder, reuse the answer of an earlier run of the same source."""
    path = None if cache is None else cache / f"mutate-baseline-{_digest(obligations, variant, budget_of)}.json"
    if path is not None and path.exists():
        doc = json.loads(path.read_text(encoding="utf-8"))
        cached = load_results(doc["results"]).results
        return Baseline({key(r): r for r in cached}, frozenset(doc["dependent"]))
    with tempfile.TemporaryDirectory(prefix="navproof-mutate-") as tmp:
        flags = [str(Path(tmp) / str(i)) for i in range(len(obligations))]
        tracked = [replace(ob, check=partial(_tracked, ob.check, variant, flag)) for ob, flag in zip(obligations, flags)]
        results = run(tracked, budget_of, jobs, display)
        dependent = frozenset(key(ob) for ob, flag in zip(obligations, flags) if Path(flag).exists())
    decided = all(r.verdict not in (Verdict.unknown, Verdict.error) for r in results)
    if path is not None and decided:  # an undecided original is asked again next time
        path.parent.mkdir(parents=True, exist_ok=True)
        doc = {"dependent": sorted(dependent), "results": RunResults(tuple(results), {}, __version__).to_json()}
        write_text_atomic(path, json.dumps(doc, allow_nan=False))
    return Baseline({key(r): r for r in results}, dependent)


def _digest(obligations: Sequence[Obligation], variant: str, budget_of: BudgetOf) -> str:
    """What the original's verdicts depend on: every source file of the three packages, the
    obligations with their budgets, and the solver and search versions."""
    import hypothesis
    import z3

    h = hashlib.sha256()
    root = Path(__file__).resolve().parents[2]
    for pkg in ("spec", "nav_impl", "proofs"):
        for f in sorted((root / pkg).rglob("*.py")):
            h.update(f.relative_to(root).as_posix().encode() + b"\0" + f.read_bytes())
    h.update(f"{variant}|{z3.get_version_string()}|{hypothesis.__version__}".encode())
    for ob in obligations:
        h.update(f"|{key(ob)}:{budget_of(ob)!r}".encode())
    return h.hexdigest()[:16]


def _evidence(out: Outcome) -> str:
    line = getattr(out.witness, "line", None)
    text = line() if callable(line) else ""
    return " ".join(f"{text} {out.message}".split())[:400]


def _asked(ob: Obligation, budget_s: float) -> Outcome:
    try:
        return ob.check(budget_s)
    except Exception as exc:  # an oracle that breaks on a mutant is undecided there, not a kill
        return Outcome(Verdict.error, message=f"{type(exc).__name__}: {exc} [{traceback.format_exc(limit=2).splitlines()[-1]}]")


def guided(oracles: Sequence[Obligation], witness: MutationWitness | None) -> list[Obligation]:
    """The oracles in the order the equivalence witness suggests (stable otherwise): where the
    mutant picks another state, the supervisor's properties first; where it picks the same state
    with another command, the command-level properties and the equations of the law first."""
    if witness is None:
        return list(oracles)
    first = "SUP-" if witness.original.state != witness.mutant.state else "CMD-"
    rank = {first: 0, "IMPL-": 1} if first == "CMD-" else {first: 0, "CMD-": 1}
    return sorted(oracles, key=lambda ob: (restates(ob.id), next((r for p, r in rank.items() if ob.id.startswith(p)), 2)))


def judge(
    m: PipelineMutant,
    original: Pipeline,
    base: Baseline,
    oracles: Sequence[Obligation],
    budget_of: BudgetOf,
    equivalence_s: float,
    every_oracle: bool,
    budget_s: float,
) -> Outcome:
    """Equivalence first, then the oracles on the mutant (stopping at the first honest kill unless
    ``every_oracle``; a restatement's refutation is recorded, never counted)."""
    eq = equivalence(original, m.mutated, m.params, equivalence_s)
    details = MutationDetails(m.layer, m.part, m.operator, m.path, m.description, eq.status, eq.note)
    if eq.status == EQUIVALENT:
        return Outcome(Verdict.equivalent, message=eq.note, details=details)
    oracles = guided(oracles, eq.witness)
    kills: list[OracleVerdict] = []
    restated: list[OracleVerdict] = []
    stale: list[OracleVerdict] = []
    undecided: list[OracleVerdict] = []
    asked = 0
    with substituted(m.variant, m.apply):
        for ob in oracles:
            before = base.results[key(ob)].verdict
            out = _asked(ob, budget_of(ob))
            asked += 1
            seen = OracleVerdict(ob.id, ob.variant, ob.kind, before, out.verdict, _evidence(out))
            if out.verdict is Verdict.refuted and before is not Verdict.refuted:
                (restated if restates(ob.id) else kills).append(seen)
            elif before is Verdict.refuted and out.verdict in (Verdict.proved, Verdict.not_refuted):
                stale.append(seen)
            elif out.verdict in (Verdict.unknown, Verdict.error) and out.verdict is not before:
                undecided.append(seen)
            if kills and not every_oracle:
                break
    details = replace(
        details,
        kills=tuple(kills),
        restated=tuple(restated),
        stale=tuple(stale),
        undecided=tuple(undecided),
        oracles=asked,
    )
    if kills:
        return Outcome(Verdict.killed, eq.witness, f"killed by {kills[0].id}: {kills[0].evidence}", details)
    why = "no honest oracle refuted it"
    if restated:
        why += f"; only a restatement of the rules refuted it ({', '.join(r.id for r in restated)}), which does not count"
    if stale:
        why += f"; only a stale refutation ({', '.join(s.id for s in stale)}), which does not count"
    if eq.witness is None:
        why += f"; equivalence unknown ({eq.note})"
    return Outcome(Verdict.survived, eq.witness, why, details)


def mutant_obligation(
    m: PipelineMutant,
    original: Pipeline,
    base: Baseline,
    oracles: Sequence[Obligation],
    budget_of: BudgetOf,
    equivalence_s: float,
    every_oracle: bool,
    role: str,
) -> Obligation:
    """The obligation that judges one mutant (kind ``mutation``), for the runner's lanes."""
    check = partial(judge, m, original, base, oracles, budget_of, equivalence_s, every_oracle)
    return Obligation(id=m.id, kind=MUTATION, statement=m.line, role=role, variant=m.variant, check=check, stage=m.layer)


#: A simulator slip is not a controller z3 can compare: its equivalence is left undecided (kept in the score).
_SIM_EQUIVALENCE = "the simulator is not a controller z3 compares; the harness check's disagreement is the witness"


def judge_sim(m: SimMutant, base: Baseline, oracles: Sequence[Obligation], budget_of: BudgetOf, budget_s: float) -> Outcome:
    """The harness's obligations on the mutated simulator: killed by the first one that refutes it
    where the original was not refuted (it stops there: the self-checks come first)."""
    details = MutationDetails("sim", "simulator", m.operator, "", m.description, "unknown", _SIM_EQUIVALENCE)
    kills: list[OracleVerdict] = []
    stale: list[OracleVerdict] = []
    undecided: list[OracleVerdict] = []
    asked = 0
    with m.applied():
        for ob in oracles:
            before = base.results[key(ob)].verdict
            out = _asked(ob, budget_of(ob))
            asked += 1
            seen = OracleVerdict(ob.id, ob.variant, ob.kind, before, out.verdict, _evidence(out))
            if out.verdict is Verdict.refuted and before is not Verdict.refuted:
                kills.append(seen)
                break
            if before is Verdict.refuted and out.verdict is Verdict.not_refuted:
                stale.append(seen)
            elif out.verdict in (Verdict.unknown, Verdict.error) and out.verdict is not before:
                undecided.append(seen)
    details = replace(details, kills=tuple(kills), stale=tuple(stale), undecided=tuple(undecided), oracles=asked)
    if kills:
        return Outcome(Verdict.killed, None, f"killed by {kills[0].id}: {kills[0].evidence}", details)
    return Outcome(Verdict.survived, None, "no obligation of check refuted the mutated simulator", details)


def sim_obligation(
    m: SimMutant, base: Baseline, oracles: Sequence[Obligation], budget_of: BudgetOf, role: str, variant: str
) -> Obligation:
    """The obligation that judges one simulator mutant (kind ``mutation``, layer ``sim``)."""
    check = partial(judge_sim, m, base, oracles, budget_of)
    return Obligation(id=m.id, kind=MUTATION, statement=m.line, role=role, variant=variant, check=check, stage="sim")


def sim_oracles(obligations: Sequence[Obligation]) -> list[Obligation]:
    """The obligations a simulator slip can change: every search of check, the harness's self-checks first."""
    searches = [ob for ob in obligations if ob.kind in ("fuzz", "sim")]
    return sorted(searches, key=lambda ob: ob.stage != "harness")


def budget(equivalence_s: float, oracles: Sequence[Obligation], budget_of: BudgetOf) -> float:
    """The wall time a mutant may take: its equivalence question and every oracle at its budget."""
    return equivalence_s + sum(budget_of(ob) for ob in oracles)


__all__ = [
    "Baseline",
    "baseline",
    "budget",
    "judge",
    "guided",
    "judge_sim",
    "key",
    "mutant_obligation",
    "restates",
    "sim_obligation",
    "sim_oracles",
]
