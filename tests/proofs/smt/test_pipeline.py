"""The z3 doubles term of the whole pipeline (raw readings to state, v, omega) is the controller."""

from __future__ import annotations

import math

import numpy as np
import pytest
import z3

from nav_impl.controller import Controller
from proofs.fuzz.strategies import random_batch
from proofs.smt.doubles import fp, pipeline_terms, to_float
from proofs.smt.evaluate import substituter
from spec.params import CORRECTED, PAPER, Params
from spec.pipeline import pipeline
from spec.rules import State
from spec.supervisor import VARIANTS


def _functions(term: z3.ExprRef) -> set[str]:
    """Names of the uninterpreted functions anywhere in ``term`` (a DAG: each node visited once)."""
    seen, out, todo = set(), set(), [term]
    while todo:
        t = todo.pop()
        if t.get_id() in seen:
            continue
        seen.add(t.get_id())
        if z3.is_app(t):
            decl = t.decl()
            if decl.kind() == z3.Z3_OP_UNINTERPRETED and t.num_args() > 0:
                out.add(decl.name())
            todo.extend(t.children())
    return out


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("params", [PAPER, CORRECTED], ids=["paper", "corrected"])
def test_pipeline_terms_agree_with_the_controller(variant: str, params: Params) -> None:
    """Without trigonometry (arc law, straight policy) z3's state, v and omega equal the controller's bit for bit."""
    pipe = pipeline(variant, params, "arc", "straight")
    terms = pipeline_terms(pipe, params)
    assert not _functions(terms.v) and not _functions(terms.omega)
    p = terms.point
    # A stateful controller decides from its initial memory here, as its first step does.
    memory = [z3.FP(f"m{i}", z3.Float64()) for i in range(len(pipe.memory))]
    state, v, omega = (substituter(t, [*p.d, p.rho, p.xi, *memory]) for t in (terms.state, terms.v, terms.omega))
    initial = [fp(float(slot.node.initial)) for slot in pipe.memory]
    ctl = Controller(variant, params, "arc", "straight")
    rng = np.random.default_rng(2)
    d = random_batch(params, 24, seed=8)
    d[3, 2], d[5, 0] = math.nan, -1.0
    for row, rho in zip(d, rng.choice([math.inf, 0.02, 0.7, 2.5], len(d))):
        values = [*(fp(float(x)) for x in row), fp(float(rho)), fp(0.3), *initial]
        dec = ctl.decide(row.tolist(), float(rho), 0.3)
        got = (State.from_code(state(values).as_long()), to_float(v(values)), to_float(omega(values)))
        assert got == (dec.state, dec.v_mps, dec.omega_radps), (row.tolist(), rho)


def test_pipeline_terms_leave_trigonometry_uninterpreted() -> None:
    """Eq. 16 under the sector policy goes through uninterpreted double tan, atan2, cos and sin."""
    terms = pipeline_terms(pipeline("corrected", CORRECTED, "eq16", "sector"), CORRECTED)
    assert _functions(terms.omega) == {"fp_tan", "fp_atan2", "fp_cos", "fp_sin"}
