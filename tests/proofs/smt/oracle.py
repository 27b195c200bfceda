"""The catalogue's claims restated independently in plain Python, to judge witnesses in tests.

The SMT checks decide claims through the rule language; this oracle recomputes D_i, the region
minima and oP1/oP2 by hand and runs both compiled forms, so a witness is judged by code that
shares nothing with the encoding but the controller under test.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from nav_impl.compile import compile_tree
from proofs.records import SmtWitness
from spec.derived import eq5_constants, param_values, zone_m
from spec.params import Params
from spec.regions import regions
from spec.rules import State, Tree


def _eq5(d: float, k: float, c: float, rth: float) -> float:
    """The controller's clipped D_i for a raw reading, with the same IEEE operations."""
    return min(math.sqrt(d * d + k + 2.0 * d * c), rth)


def forms(tree: Tree, params: Params, ranges: Sequence[float], rho: float, memory: Sequence[float] = ()) -> tuple[State, State]:
    """The state of the scalar and of the numpy form of ``tree`` on one input (with what a
    stateful tree remembered; empty: its initial memory)."""
    c = compile_tree(tree, params)
    mem = tuple(memory) or None
    with np.errstate(over="ignore"):  # readings near 1e308 (the double domain) overflow d*d to inf
        batch = int(c.batch(np.array([ranges]), np.array([rho]), None if mem is None else np.array([mem]))[0])
    return c.state(list(ranges), rho, mem), c.leaf_states[batch]


def _view(params: Params, ranges: Sequence[float]) -> dict[str, Any]:
    k, c = eq5_constants(params)
    D = [_eq5(d, k[i], c[i], params.threshold_m) if 0.0 <= d < math.inf else math.nan for i, d in enumerate(ranges)]
    reg, v = regions(params), param_values(params)
    m = lambda idx: min(D[i] for i in idx)  # noqa: E731
    return {
        "D": D,
        "DL": m(reg.left),
        "DC": m(reg.centre),
        "DR": m(reg.right),
        "Dmin": min(D),
        "corners": min(D[reg.corner_pair[0]], D[reg.corner_pair[1]]),
        "op1": v["op1_m"],
        "op2": v["op2_m"],
        "zone": zone_m(params),
        "tol": params.goal_tol_m,
        "invalid": any(not (0.0 <= d < math.inf) for d in ranges),
    }


def _violated(pid: str, s: State, q: Mapping[str, Any], rho: float) -> bool:
    moves = s is not State.Pause
    free = q["corners"] >= q["op1"] and q["DC"] >= q["op2"]
    match pid:
        case "SUP-PAUSE-ZONE":
            return (q["Dmin"] < q["zone"] and moves) or (any(x < q["zone"] for x in q["D"]) and s is State.Forward)
        case "SUP-PAUSE-GOAL":
            return rho <= q["tol"] and moves
        case "SUP-PAUSE-CAUSE":
            return not (q["Dmin"] < q["zone"] or rho <= q["tol"] or q["invalid"]) and s is State.Pause
        case "SUP-TOTAL":
            return s is State.NoRule
        case "SUP-FORWARD-CLEAR":
            return s is State.Forward and not free
        case "SUP-NO-TURN-INTO-BLOCKED":
            return (s is State.TurnLeft and q["DL"] < q["op1"] <= q["DR"]) or (
                s is State.TurnRight and q["DR"] < q["op1"] <= q["DL"]
            )
        case "SUP-TURN-OPEN-SIDE":
            return (s is State.TurnLeft and q["DL"] < q["op1"]) or (s is State.TurnRight and q["DR"] < q["op1"])
        case "SUP-TURN-MORE-OPEN":
            return (s is State.TurnLeft and q["DL"] < q["DR"]) or (s is State.TurnRight and q["DR"] < q["DL"])
        case "SUP-BACKWARD-BLOCKED":
            return s is State.Backward and free
        case "SUP-FLOAT-NAN" | "SUP-INVALID-PAUSE":
            return q["invalid"] and moves
        case "SUP-INVALID-GOAL":
            return not rho >= 0.0 and moves
    raise AssertionError(pid)


def shows_violation(pid: str, tree: Tree, params: Params, witness: SmtWitness | None) -> bool:
    """Whether the witness of a refuted safety property shows the violation in both forms."""
    assert witness is not None and witness.inputs is not None
    ranges, rho = [float(x) for x in witness.inputs.ranges_m], float(witness.inputs.rho_m)
    if pid == "SUP-PARAMETRIC":
        assert witness.behaviour is not None
        chosen = {c.name: c.value for c in witness.inputs.params}
        return shows_violation(witness.behaviour.property, tree, params.replace(**chosen), witness)
    a = forms(tree, params, ranges, rho, witness.inputs.memory)
    if pid == "SUP-MIRROR":
        b = forms(tree, params, ranges[::-1], rho)
        return all(y is not x.mirrored for x, y in zip(a, b))
    q = _view(params, ranges)
    return all(_violated(pid, s, q, rho) for s in a)
