"""Killing by honest oracles: a mutant is killed when an obligation of ``prove`` or ``check`` refutes it
where the original was not refuted.

The oracles are the obligations themselves (SMT and symbolic first, then the falsification
campaigns at ``check``'s budget), run on the mutated controller through the pipeline
substitution (``spec.substitution``), so nothing is re-implemented for mutants. The original's
verdicts are computed once per source (cached); each original obligation runs under an identity
substitution that notes which parts of the variant's pipeline it reads (``proofs.mutation.reads``),
and a mutant is judged only by the obligations that read a part it changes: the others cannot
see it, so they are not rerun. An original refutation that goes away on the
mutant (an accepted finding that would go stale) is reported but never counts as a kill; nor
does an oracle that times out or fails on the mutant.

Only honest oracles kill. A supervisor property's question that one rule of the original tree
decides (z3's label, ``proofs.smt.restatement``: a near-tautology a tree with that rule satisfies),
a property labelled ``restates`` in its catalogue (``spec.commands``) and the translation validation
(an equality of the generated code with the model of the same source) would count a copy of the
rules as evidence: a refutation by one of them is recorded as ``restated`` and never counts, and
the fast budget does not stop there but asks them last, after every honest oracle.
"""

from __future__ import annotations

import hashlib
import json
import math
import tempfile
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path

from proofs import __version__
from proofs.mutation.equivalence import EQUIVALENT, equivalence
from proofs.mutation.mutant import PipelineMutant
from proofs.mutation.reads import changed_parts, parts_read, tracking
from proofs.mutation.sim import SimMutant
from proofs.obligation import Obligation, Outcome
from proofs.records import MutationDetails, MutationWitness, OracleVerdict, SmtDetails, SmtWitness
from proofs.render.atomic import write_text_atomic
from proofs.results import MUTATION, Result, RunResults, Verdict
from proofs.run.runner import BudgetOf, Display, run
from proofs.schema import load_results
from proofs.smt.replay import Witness, holds
from spec.commands import BY_ID as COMMAND_PROPERTIES
from spec.params import Params
from spec.pipeline import Pipeline
from spec.properties import BY_ID as SUPERVISOR_PROPERTIES
from spec.regions import regions
from spec.rules import State
from spec.substitution import substituted
from spec.supervisor import quantities

#: The order oracles are asked in: proofs first, then the closed-loop searches.
_ORDER = {"smt": 0, "symbolic": 1, "fuzz": 2, "sim": 3}


#: Oracles that state equality with the pipeline under test (a mutant applied to the model is
#: applied to the code too, and a kill by them would be a kill by a copy of the rules).
_EQUALITIES = ("IMPL-CONTROLLER-EQUIV-SCALAR", "IMPL-CONTROLLER-EQUIV-NUMPY")


def _labelled_restates(oracle_id: str) -> bool:
    """Whether an oracle states equality with the pipeline, or its catalogue label (written, for the
    kinds z3 does not label) says it restates a rule."""
    if oracle_id in _EQUALITIES:
        return True
    prop = SUPERVISOR_PROPERTIES.get(oracle_id) or COMMAND_PROPERTIES.get(oracle_id)
    return prop is not None and prop.label is not None and prop.label.claim == "restates"


def _question(out: Outcome) -> str:
    """The question a supervisor property's refutation answered, as ``proofs.smt.restatement`` keys it."""
    w = out.witness
    b = w.behaviour if isinstance(w, SmtWitness) else None
    if b is None:
        return ""
    return f"{b.property}/{b.claim}" if b.property else b.claim


def key(ob: Obligation | Result) -> str:
    """An oracle's identity in one run: its id and configuration."""
    return f"{ob.id}@{ob.variant}"


@dataclass(frozen=True)
class Baseline:
    """The original's verdict on every oracle, and which parts of the variant's pipeline each reads."""

    results: dict[str, Result]
    reads: dict[str, frozenset[str]]
    digest: str = ""  # of what the verdicts depend on (``_digest``)

    def restates(self, ob: Obligation) -> bool:
        """Whether ``ob`` only restates the rules: an equality, a written ``restates`` label, or z3's
        label of it on the original tree (``proofs.smt.restatement``)."""
        details = self.results[key(ob)].details
        return _labelled_restates(ob.id) or (isinstance(details, SmtDetails) and details.claim == "restates")

    def restated(self, ob: Obligation, out: Outcome) -> bool:
        """Whether a mutant's refutation ``out`` of ``ob`` shows no more than a restatement: ``ob`` is an
        equality or labelled ``restates``, or the question it refuted is one that one rule of the
        original decides (or that z3 could not tell)."""
        if _labelled_restates(ob.id):
            return True
        details = self.results[key(ob)].details
        return isinstance(details, SmtDetails) and bool(details.claim) and _question(out) in details.restated

    def oracles(self, obligations: Sequence[Obligation], parts: frozenset[str] | None = None) -> list[Obligation]:
        """The obligations a mutant changing ``parts`` (None: any part) can see: honest oracles before
        restatements, proofs first, the quickest first within a kind (on the original), so that a
        mutant is killed soon."""
        deps = [ob for ob in obligations if self.reads.get(key(ob)) and (parts is None or self.reads[key(ob)] & parts)]
        return sorted(deps, key=lambda ob: (self.restates(ob), _ORDER.get(ob.kind, len(_ORDER)), self.results[key(ob)].seconds))


def baseline(
    obligations: Sequence[Obligation],
    variant: str,
    budget_of: BudgetOf,
    jobs: int,
    display: Display | None = None,
    cache: Path | None = None,
    extra: bytes = b"",
) -> Baseline:
    """Run every obligation on the original ``variant`` once (on ``jobs`` lanes), noting what each
    reads of its pipeline; with ``cache``, a folder, reuse the decided answers of an earlier run of
    the same source (``extra``: what else the verdicts depend on, a user's tree file) and ask again
    only what it left unknown or in error."""
    source = _digest(obligations, variant, budget_of, extra)
    path = None if cache is None else cache / f"mutate-baseline-{source}.json"
    results: dict[str, Result] = {}
    reads: dict[str, frozenset[str]] = {}
    if path is not None and path.exists():
        doc = json.loads(path.read_text(encoding="utf-8"))
        results = {key(r): r for r in load_results(doc["results"]).results if r.verdict not in (Verdict.unknown, Verdict.error)}
        reads = {k: frozenset(v) for k, v in doc["reads"].items() if k in results}
    todo = [ob for ob in obligations if key(ob) not in results]
    with tempfile.TemporaryDirectory(prefix="navproof-mutate-") as tmp:
        folders = [str(Path(tmp) / str(i)) for i in range(len(todo))]
        tracked = [replace(ob, check=tracking(ob.check, variant, folder)) for ob, folder in zip(todo, folders)]
        results |= {key(r): r for r in run(tracked, budget_of, jobs, display)}
        reads |= {key(ob): parts_read(folder) for ob, folder in zip(todo, folders)}
    if path is not None and todo:
        path.parent.mkdir(parents=True, exist_ok=True)
        doc = {
            "reads": {k: sorted(v) for k, v in sorted(reads.items())},
            "results": RunResults(tuple(results[key(ob)] for ob in obligations), {}, __version__).to_json(),
        }
        write_text_atomic(path, json.dumps(doc, allow_nan=False))
    return Baseline(results, reads, source)


#: Sources the original's verdicts cannot depend on: the mutation analysis itself (but for what
#: notes the reads), its command and its report section. Editing them keeps the cache.
_NOT_READ = ("proofs/cli/mutate.py", "proofs/report/mutation.py")


def _digest(obligations: Sequence[Obligation], variant: str, budget_of: BudgetOf, extra: bytes) -> str:
    """What the original's verdicts depend on: every source file of the three packages but the
    mutation analysis's own, the obligations with their budgets, and the solver and search versions."""
    import hypothesis
    import z3

    h = hashlib.sha256()
    root = Path(__file__).resolve().parents[2]
    for pkg in ("spec", "nav_impl", "proofs"):
        for f in sorted((root / pkg).rglob("*.py")):
            name = f.relative_to(root).as_posix()
            if name in _NOT_READ or (name.startswith("proofs/mutation/") and name != "proofs/mutation/reads.py"):
                continue
            h.update(name.encode() + b"\0" + f.read_bytes())
    h.update(f"{variant}|{z3.get_version_string()}|{hypothesis.__version__}".encode() + extra)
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


def _in_domain(domain: str, w: MutationWitness, params: Params) -> bool:
    """Whether the distinguishing input lies in a property's input domain (``spec.properties.DOMAINS``)."""
    if domain == "double":
        return True
    rm = params.range_max_m
    readings = (0.0 <= d <= rm or (domain == "nonfinite" and not math.isfinite(d)) for d in w.ranges_m)
    return all(readings) and w.rho_m >= 0.0


def _domain(ob: Obligation) -> str:
    """An oracle's input domain: its catalogue entry's, else a sonar's (the closed-loop searches)."""
    prop = SUPERVISOR_PROPERTIES.get(ob.id) or COMMAND_PROPERTIES.get(ob.id)
    return prop.domain if prop is not None else "sonar"


def _shown(ob: Obligation, w: MutationWitness, params: Params) -> bool:
    """Whether the distinguishing input already shows the mutant breaking ``ob``, a ``never``
    property of the supervisor (its premise holds there and the mutant picks a forbidden state)."""
    prop = SUPERVISOR_PROPERTIES.get(ob.id)
    if prop is None or prop.claims is None or not _in_domain(prop.domain, w, params):
        return False
    state = State(w.mutant.state)
    at = Witness(w.ranges_m, w.rho_m, params)
    claims = prop.claims(quantities(regions(params)), len(params.sensors))
    return any(state in c.states and holds(c.when, at) for c in claims)


def guided(
    oracles: Sequence[Obligation],
    witness: MutationWitness | None,
    params: Params,
    restates: Callable[[Obligation], bool],
    parts: frozenset[str] = frozenset({"tree"}),
) -> list[Obligation]:
    """The oracles in the order the equivalence witness suggests (stable otherwise): first the
    supervisor's properties the witness already breaks, then those whose input domain holds the
    witness (a property of valid readings cannot see a slip that only a NaN shows); within each,
    where a tree slip (``parts``: what the mutant changes) picks another state, the supervisor's
    properties first; otherwise the command-level properties and the law's equations first (they
    state their premises over Eq. 5 as written, so they see a slip in the distances that the
    supervisor's properties, stated over the D_i the pipeline computes, do not). Restatements stay last."""
    if witness is None:
        return list(oracles)
    first = "SUP-" if witness.original.state != witness.mutant.state and "tree" in parts else "CMD-"
    rank = {first: 0, "IMPL-": 1} if first == "CMD-" else {first: 0, "CMD-": 1}
    shown = {key(ob) for ob in oracles if first == "SUP-" and not restates(ob) and _shown(ob, witness, params)}

    def order(ob: Obligation) -> tuple[bool, bool, bool, int]:
        prefix = next((r for p, r in rank.items() if ob.id.startswith(p)), 2)
        return restates(ob), key(ob) not in shown, not _in_domain(_domain(ob), witness, params), prefix

    return sorted(oracles, key=order)


@dataclass
class _Tally:
    """What the oracles asked of one mutant said, sorted by what it means for the score."""

    kills: list[OracleVerdict] = field(default_factory=list)
    restated: list[OracleVerdict] = field(default_factory=list)
    stale: list[OracleVerdict] = field(default_factory=list)
    undecided: list[OracleVerdict] = field(default_factory=list)
    asked: int = 0

    def into(self, details: MutationDetails) -> MutationDetails:
        return replace(
            details,
            kills=tuple(self.kills),
            restated=tuple(self.restated),
            stale=tuple(self.stale),
            undecided=tuple(self.undecided),
            oracles=self.asked,
        )


def _ask(oracles: Sequence[Obligation], base: Baseline, budget_of: BudgetOf, every_oracle: bool) -> _Tally:
    """Ask each oracle (under the mutant's substitution, installed by the caller) and compare with the
    original's verdict; stop at the first honest kill unless ``every_oracle``."""
    tally = _Tally()
    for ob in oracles:
        before = base.results[key(ob)].verdict
        out = _asked(ob, budget_of(ob))
        tally.asked += 1
        seen = OracleVerdict(ob.id, ob.variant, ob.kind, before, out.verdict, _evidence(out))
        if out.verdict is Verdict.refuted and before is not Verdict.refuted:
            (tally.restated if base.restated(ob, out) else tally.kills).append(seen)
        elif before is Verdict.refuted and out.verdict in (Verdict.proved, Verdict.not_refuted):
            tally.stale.append(seen)
        elif out.verdict in (Verdict.unknown, Verdict.error) and out.verdict is not before:
            tally.undecided.append(seen)
        if tally.kills and not every_oracle:
            break
    return tally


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
    """Equivalence first, then the oracles that read a part the mutant changes (stopping at the first
    honest kill unless ``every_oracle``; a restatement's refutation is recorded, never counted)."""
    eq = equivalence(original, m.mutated, m.params, equivalence_s)
    details = MutationDetails(m.layer, m.part, m.operator, m.path, m.description, eq.status, eq.note)
    if eq.status == EQUIVALENT:
        return Outcome(Verdict.equivalent, message=eq.note, details=details)
    parts = changed_parts(original, m.mutated)
    seeing = base.oracles(oracles, parts)
    with substituted(m.variant, m.apply):
        tally = _ask(guided(seeing, eq.witness, m.params, base.restates, parts), base, budget_of, every_oracle)
    details = tally.into(details)
    if tally.kills:
        return Outcome(Verdict.killed, eq.witness, f"killed by {tally.kills[0].id}: {tally.kills[0].evidence}", details)
    if tally.undecided:  # an oracle that timed out might have killed it: not a survivor
        names = ", ".join(f"{u.id} ({u.mutant.value})" for u in tally.undecided)
        return Outcome(Verdict.unknown, eq.witness, f"no honest oracle refuted it, but {names} did not decide", details)
    why = f"no honest oracle of the {len(seeing)} that read what it changes refuted it"
    if tally.restated:
        why += f"; only a restatement of the rules refuted it ({', '.join(r.id for r in tally.restated)}), which does not count"
    if tally.stale:
        why += f"; only a stale refutation ({', '.join(s.id for s in tally.stale)}), which does not count"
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
    with m.applied():
        tally = _ask(oracles, base, budget_of, every_oracle=False)
    details = tally.into(details)
    if tally.kills:
        return Outcome(Verdict.killed, None, f"killed by {tally.kills[0].id}: {tally.kills[0].evidence}", details)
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
    "sim_obligation",
    "sim_oracles",
]
