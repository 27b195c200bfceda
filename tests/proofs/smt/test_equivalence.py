"""Translation validation (IMPL-CONTROLLER-EQUIV-*): the generated code proved equal to the z3
model for every shipped configuration, and one-character changes to a copy of the code refuted
with a distinguishing input that replays."""

from __future__ import annotations

import dataclasses
from typing import Any

import pytest

from nav_impl.compile import Batch, BatchRun, CompiledPipeline
from nav_impl.controller import compiled_pipeline
from proofs.records import Distinguishing
from proofs.results import Verdict
from proofs.smt.equivalence import validate
from spec.configs import CONFIGS, Config
from spec.pipeline import pipeline

BUDGET_S = 240.0
CORRECTED = CONFIGS["corrected"]


def _compiled(cfg: Config) -> CompiledPipeline:
    return compiled_pipeline(cfg.variant, cfg.params, cfg.law, cfg.policy)


def _validate(form: str, cp: CompiledPipeline, cfg: Config) -> Any:
    return validate(form, cp, pipeline(cfg.variant, cfg.params, cfg.law, cfg.policy), cfg.params, BUDGET_S)


def _scalar_mutant(cp: CompiledPipeline, old: str, new: str) -> CompiledPipeline:
    """A copy of ``cp`` whose scalar source has ``old`` (once) replaced by ``new``, exec'd as the
    code generator execs its own."""
    assert cp.source.count(old) == 1, old
    src = cp.source.replace(old, new)
    ns = dict(cp.scalar.__globals__)
    exec(compile(src, "<navproof-supervisor>", "exec"), ns)
    return dataclasses.replace(cp, source=src, scalar=ns["run"])


def _guard(cp: CompiledPipeline) -> str:
    return next(line for line in cp.source.splitlines() if "_INF))):" in line and line.startswith("    if "))


def _replays(w: Distinguishing, mutant: CompiledPipeline, original: CompiledPipeline) -> bool:
    """The mutant computes the witness's code state on its input, the original code (proved equal
    to the model) the witness's model state, and their outputs differ (NaN equal to NaN)."""
    outs = []
    for cp in (mutant, original):
        r = cp.run(list(w.ranges_m), w.rho_m, w.xi_rad)
        outs.append((cp.tree.leaf_states[r.leaf].value, repr(r.v_mps), repr(r.omega_radps)))
    return (outs[0][0], outs[1][0]) == (w.code.state, w.model.state) and outs[0] != outs[1]


# The paper's configurations and most mutants take 10-40 s each on a loaded machine: slow suite.
ALL_CONFIGS = [pytest.param(n, marks=[] if n == "corrected" else [pytest.mark.slow]) for n in CONFIGS]


@pytest.mark.parametrize("name", ALL_CONFIGS)
def test_scalar_form_is_proved_equal_to_the_model(name: str) -> None:
    """The generated scalar code of every shipped configuration is proved equal to the z3 model."""
    cfg = CONFIGS[name]
    assert _validate("scalar", _compiled(cfg), cfg).verdict is Verdict.proved


@pytest.mark.parametrize("name", ALL_CONFIGS)
def test_numpy_form_is_proved_equal_to_the_model(name: str) -> None:
    """The batched numpy code of every shipped configuration is proved equal to the z3 model."""
    cfg = CONFIGS[name]
    assert _validate("numpy", _compiled(cfg), cfg).verdict is Verdict.proved


SCALAR_MUTANTS = {
    "d0-over-read-2cm": ("    D0 = min(", "    D0 = 0.02 + min("),
    "nan-check-dropped": ("(not (0.0 <= d0 < _INF)) or (not (0.0 <= d1", "(not (0.0 <= d0)) or (not (0.0 <= d1"),
    "gt-to-ge-at-threshold": ("if (min(_n2, _n3) > 0.8107481727486391):", "if (min(_n2, _n3) >= 0.8107481727486391):"),
}


@pytest.mark.parametrize(
    "mutant", [pytest.param(m, marks=[] if m == "gt-to-ge-at-threshold" else [pytest.mark.slow]) for m in SCALAR_MUTANTS]
)
def test_scalar_mutant_is_refuted_with_a_replaying_input(mutant: str) -> None:
    """A one-character change to a copy of the generated scalar source is refuted by an input on
    which the mutant and the original code differ as the witness says."""
    cp = _compiled(CORRECTED)
    old, new = SCALAR_MUTANTS[mutant]
    if mutant == "nan-check-dropped":
        old, new = _guard(cp), _guard(cp).replace(old, new)
    m = _scalar_mutant(cp, old, new)
    out = _validate("scalar", m, CORRECTED)
    assert out.verdict is Verdict.refuted and out.witness.distinguishing is not None
    assert _replays(out.witness.distinguishing, m, cp)


class _StrictToLoose:
    """The operator layer with numpy's ``>=`` answered by ``>``: the batched code's every ``>=``
    (the guard's 0 <= d_i, the thresholds) turned into ``>``."""

    def __init__(self, base: Any) -> None:
        self.base = base

    def __getattr__(self, name: str) -> Any:
        return getattr(self.base, "greater" if name == "greater_equal" else name)


@dataclasses.dataclass(frozen=True)
class _MutatedBatchForm(CompiledPipeline):
    """The compiled pipeline with its batched form run through ``_StrictToLoose``."""

    def evaluate(self, b: Batch) -> BatchRun:
        return super().evaluate(dataclasses.replace(b, ops=_StrictToLoose(b.ops)))


@pytest.mark.slow
def test_numpy_mutant_is_refuted_with_a_replaying_input() -> None:
    """A numpy-form mutation through the operator layer (>= answered as >) is refuted by an input
    on which the mutated batch differs from the original batch as the witness says."""
    cp = _compiled(CORRECTED)
    m = _MutatedBatchForm(**{f.name: getattr(cp, f.name) for f in dataclasses.fields(cp)})
    out = _validate("numpy", m, CORRECTED)
    assert out.verdict is Verdict.refuted and out.witness.distinguishing is not None
    w = out.witness.distinguishing
    got, want = (x.batch([list(w.ranges_m)], [w.rho_m], [w.xi_rad]) for x in (m, cp))
    assert m.tree.leaf_states[int(got.leaf[0])].value == w.code.state
    assert (int(got.leaf[0]), float(got.v_mps[0])) != (int(want.leaf[0]), float(want.v_mps[0]))


def test_uninterpretable_source_is_an_error_not_a_skip() -> None:
    """A source using a construct the interpreter does not model makes the obligation an error
    with a one-line message naming the construct."""
    cp = _compiled(CORRECTED)
    m = _scalar_mutant(cp, "    D0 = min(", "    D0 = 0.0 ** 2 + min(")
    out = _validate("scalar", m, CORRECTED)
    assert out.verdict is Verdict.error and "construct=" in out.message and "\n" not in out.message


STATEFUL = CONFIGS["corrected-stateful"]
#: Changes to corrected-stateful's generated source that only a decision from a latched memory, or
#: its next memory, shows: reading the initial memory whatever was remembered, and latching the
#: wrong side after TurnRight.
MEMORY_MUTANTS = {"memory-ignored": ("    m0 = m[0]\n", "    m0 = 0.0\n"), "wrong-latch": (", -1.0, m1), (", ", 1.0, m1), (")}


@pytest.mark.parametrize("mutant", list(MEMORY_MUTANTS))
def test_stateful_mutant_is_refuted_at_a_memory_value(mutant: str) -> None:
    """A stateful source that mishandles its memory is refuted with a remembered value and replays on it."""
    cp = _compiled(STATEFUL)
    m = _scalar_mutant(cp, *MEMORY_MUTANTS[mutant])
    out = _validate("scalar", m, STATEFUL)
    w = out.witness.distinguishing if out.witness is not None else None
    assert out.verdict is Verdict.refuted and w is not None and len(w.memory) == 2
    runs = [c.run(list(w.ranges_m), w.rho_m, w.xi_rad, w.memory) for c in (m, cp)]
    assert [(c.tree.leaf_states[r.leaf].value, r.memory) for c, r in zip((m, cp), runs)] == [
        (w.code.state, w.code.memory),
        (w.model.state, w.model.memory),
    ]
    assert (w.code.state, w.code.memory) != (w.model.state, w.model.memory)
