"""Oracle selection: what an obligation reads of the pipeline, and which obligations a mutant is judged by."""

from __future__ import annotations

import math
from dataclasses import replace
from functools import partial
from pathlib import Path

from proofs.mutation.kill import Baseline, baseline, guided
from proofs.mutation.mutant import pipeline_mutants
from proofs.mutation.reads import changed_parts, parts_read, tracked
from proofs.obligation import Obligation, Outcome
from proofs.records import Decided, MutationWitness
from proofs.results import Result, Verdict
from spec.configs import CONFIGS
from spec.pipeline import pipeline
from spec.rules import State
from spec.substitution import substituted
from spec.supervisor import supervisor_tree

CFG = CONFIGS["corrected"]
ORIGINAL = pipeline(CFG.variant, CFG.params, CFG.law, CFG.policy)


def _reads_tree(budget_s: float) -> Outcome:
    supervisor_tree(CFG.variant, CFG.params)
    return Outcome(Verdict.proved)


def _reads_command(budget_s: float) -> Outcome:
    pipeline(CFG.variant, CFG.params, CFG.law, CFG.policy).command(State.Forward)
    return Outcome(Verdict.proved)


def test_a_check_of_the_tree_marks_the_tree_alone(tmp_path: Path) -> None:
    """A check that asks only for the supervisor's tree is noted as reading the tree and nothing else."""
    tracked(_reads_tree, CFG.variant, str(tmp_path / "marks"), 1.0)
    assert parts_read(str(tmp_path / "marks")) == {"tree"}


def test_a_check_of_one_command_marks_the_commands(tmp_path: Path) -> None:
    """A check that reads one state's command is noted as reading the commands."""
    tracked(_reads_command, CFG.variant, str(tmp_path / "marks"), 1.0)
    assert parts_read(str(tmp_path / "marks")) == {"commands"}


def test_a_mutant_changes_the_part_it_slips_in() -> None:
    """A tree slip changes the tree, a velocity-law slip the commands, an Eq. 5 slip the distances."""
    by_part = {
        m.part: changed_parts(ORIGINAL, m.mutated)
        for m in pipeline_mutants(CFG.variant, ORIGINAL, CFG.params, CFG.law, CFG.policy)
    }
    assert (by_part["tree"], by_part["command"], by_part["distance[0]"]) == ({"tree"}, {"commands"}, {"distances"})


def _obligation(oid: str) -> Obligation:
    return Obligation(id=oid, kind="smt", statement=oid, role="requirement", variant=CFG.variant, check=_reads_tree)


def test_a_mutant_is_judged_only_by_the_obligations_that_read_what_it_changes() -> None:
    """Of obligations reading the tree, the commands or nothing, a command slip is judged by the second only."""
    obs = [_obligation(i) for i in ("SUP-A", "CMD-B", "EQ-C")]
    reads = {
        "SUP-A@corrected": frozenset({"tree"}),
        "CMD-B@corrected": frozenset({"tree", "commands"}),
        "EQ-C@corrected": frozenset(),
    }
    results = {k: Result(k.split("@")[0], "smt", CFG.variant, "requirement", Verdict.proved, 1.0, k) for k in reads}
    base = Baseline(results, reads)
    assert [ob.id for ob in base.oracles(obs, frozenset({"commands"}))] == ["CMD-B"]


def _restates_none(ob: Obligation) -> bool:
    """No oracle restates a rule: the witness alone orders them."""
    return False


def _witness(ranges: tuple[float, ...], original: str, mutant: str) -> MutationWitness:
    return MutationWitness(ranges, 3.0, 0.0, Decided(original, 0.0, 0.0), Decided(mutant, 0.3, 0.0))


def test_a_nan_witness_asks_the_properties_of_invalid_readings_first() -> None:
    """Where the mutant differs only on a NaN reading, a property over valid readings is asked after one over any double."""
    w = _witness((math.nan, *(5.0,) * 7), "Pause", "Forward")
    obs = [_obligation(i) for i in ("SUP-PAUSE-ZONE", "SUP-TURN-MORE-OPEN", "SUP-INVALID-GOAL")]
    assert [ob.id for ob in guided(obs, w, CFG.params, _restates_none)][0] == "SUP-INVALID-GOAL"


def test_a_property_the_witness_breaks_is_asked_first() -> None:
    """A witness turning left toward the nearer side puts SUP-TURN-MORE-OPEN before every other supervisor property."""
    w = _witness((1.0, 1.0, 5.0, 0.75, 0.75, 5.0, 5.0, 5.0), "TurnRight", "TurnLeft")
    obs = [_obligation(i) for i in ("SUP-PAUSE-ZONE", "SUP-REACH-PAUSE", "SUP-TURN-MORE-OPEN")]
    assert [ob.id for ob in guided(obs, w, CFG.params, _restates_none)][0] == "SUP-TURN-MORE-OPEN"


def _counted(verdict: Verdict, folder: str, budget_s: float) -> Outcome:
    """A check that leaves one file per run in ``folder``."""
    runs = Path(folder)
    runs.mkdir(exist_ok=True)
    (runs / str(len(list(runs.iterdir())))).touch()
    return Outcome(verdict)


def test_the_cache_keeps_decided_verdicts_and_asks_undecided_ones_again(tmp_path: Path) -> None:
    """A second baseline of the same source reruns only the obligation the first left unknown."""
    obs = [
        replace(_obligation(oid), check=partial(_counted, verdict, str(tmp_path / oid)))
        for oid, verdict in (("SUP-A", Verdict.proved), ("SUP-B", Verdict.unknown))
    ]
    for _ in range(2):
        baseline(obs, CFG.variant, lambda _: 10.0, jobs=1, cache=tmp_path / "cache")
    assert [len(list((tmp_path / oid).iterdir())) for oid in ("SUP-A", "SUP-B")] == [1, 2]


def test_a_substituted_distance_does_not_move_eq5s_image() -> None:
    """The doubles encoding's Eq. 5 image is Eq. 5 as written, whatever pipeline a substitution puts in place."""
    from proofs.smt.image import distance

    m = next(m for m in pipeline_mutants(CFG.variant, ORIGINAL, CFG.params, CFG.law, CFG.policy) if m.part == "distance[0]")
    before = [distance(CFG.params, 0, d) for d in (0.0, 0.5, 2.0)]
    with substituted(CFG.variant, m.apply):
        during = [distance(CFG.params, 0, d) for d in (0.0, 0.5, 2.0)]
    assert during == before


def test_eq5s_image_reads_no_part_of_the_pipeline(tmp_path: Path) -> None:
    """Asking Eq. 5's image (what every double-precision SUP proof does) marks no part of the variant's pipeline."""
    from proofs.smt.image import distance

    def _image(budget_s: float) -> Outcome:
        distance(CFG.params, 3, 1.0)
        return Outcome(Verdict.proved)

    tracked(_image, CFG.variant, str(tmp_path / "marks"), 1.0)
    assert parts_read(str(tmp_path / "marks")) == frozenset()
