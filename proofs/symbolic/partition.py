"""EQ-9 to EQ-11: the region index sets and the forward rectangle, derived from Table 1.

Eq. 9's index sets are derived from the sensor angles and the three closed 60 degree sectors
with exact arithmetic; Eq. 10 from intersecting each ray with the line tangent to the security
circle; Eq. 11 as the norm of that intersection point.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import sympy as sp

from proofs.obligation import Obligation, Outcome
from proofs.results import Verdict
from proofs.symbolic.audit import audit
from proofs.symbolic.decide import Deadline, budgeted, conclude, exact, identity, value
from proofs.symbolic.errata import code, erratum
from spec import equations as E
from spec.params import PAPER, Params
from spec.regions import regions

Sets = dict[str, tuple[int, ...]]


def sector_sets(params: Params, tol: sp.Expr) -> Sets:
    """Sensors whose exact Table 1 angle lies in each closed sector widened by ``tol``."""
    half, pi = sp.pi / 6, sp.pi  # the paper's three 60 degree regions
    bounds = {"L": (half, pi / 2), "C": (-half, half), "R": (-pi / 2, -half)}
    deltas = [exact(s.delta_rad) for s in params.sensors.sonars]
    out = {
        k: tuple(i for i, a in enumerate(deltas) if bool(lo - tol <= a) and bool(a <= hi + tol)) for k, (lo, hi) in bounds.items()
    }
    out["min"] = tuple(range(len(deltas)))
    return out


def _boundary_offsets(params: Params) -> dict[str, float]:
    """Signed distance of each sensor's angle from the nearest sector boundary (rad)."""
    edges = [-sp.pi / 2, -sp.pi / 6, sp.pi / 6, sp.pi / 2]
    out = {}
    for i, s in enumerate(params.sensors.sonars):
        a = exact(s.delta_rad)
        nearest = min(edges, key=lambda e: abs(float(a - e)))
        out[f"sensor_{i}"] = float(value(a - nearest, {}))
    return out


@budgeted
def check_eq9(dl: Deadline, params: Params = PAPER, printed: Sequence[tuple[str, tuple[int, ...]]] = E.EQ9_PRINTED) -> Outcome:
    """EQ-9: each printed line names the right minimum over the right sensors."""
    strict = sector_sets(params, sp.Integer(0))
    derived = sector_sets(params, exact(params.sector_tol_rad))
    dl.check()
    steps = []
    for n, (label, idx) in enumerate(printed, start=1):
        ok = derived.get(label) == tuple(idx)
        steps.append(
            (
                f"line {n}: {label} over {list(idx)}",
                Verdict.proved if ok else Verdict.refuted,
                None if ok else _conflict(printed, n - 1),
            )
        )
    labels = [label for label, _ in printed]
    missing = [k for k in ("L", "C", "R", "min") if k not in labels]
    steps.append(
        (
            "every region has a line",
            Verdict.refuted if missing else Verdict.proved,
            {f"lines_naming_{k}": 0 for k in missing} if missing else None,
        )
    )
    union = tuple(sorted(set(derived["L"]) | set(derived["C"]) | set(derived["R"])))
    steps.append(
        (
            "D_min's sensors are the union of the regions'",
            Verdict.proved if union == derived["min"] else Verdict.refuted,
            None if union == derived["min"] else {"union": list(union)},
        )
    )
    reg = regions(params)
    ours = {"L": reg.left, "C": reg.centre, "R": reg.right}
    same = all(ours[k] == derived[k] for k in ours)
    steps.append(
        (
            "navproof's spec.regions equals the derivation",
            Verdict.proved if same else Verdict.refuted,
            None if same else {"left": list(reg.left), "centre": list(reg.centre), "right": list(reg.right)},
        )
    )
    offsets = _boundary_offsets(params)
    shared = sorted(set(derived["L"]) & set(derived["C"]) | set(derived["R"]) & set(derived["C"]))
    details = {
        "derived_sets": {k: list(v) for k, v in derived.items()},
        "strict_sets": {k: list(v) for k, v in strict.items()},
        "boundary_offsets_rad": offsets,
        "shared_sensors": shared,
    }
    wrong = [(n, label, idx) for n, (label, idx) in enumerate(printed, start=1) if derived.get(label) != tuple(idx)]
    findings, corrections, witness = [], [], {}
    if wrong:
        n, label, idx = wrong[0]
        right = next((k for k, v in derived.items() if v == tuple(idx)), "?")
        findings.append(
            f"line {n} is labelled D^{label}_min but takes the sensors of region {right}"
            + (f", so D^{label}_min is defined twice and D^{right}_min never" if right in missing else "")
        )
        corrections.append(f"D^{right}_min = min{{D_i : i = {', '.join(map(str, idx))}}}")
        witness = _conflict(printed, n - 1) or {"line": n}
    if strict != derived:
        moved = sorted({i for k in derived for i in derived[k] if i not in strict[k]})
        outside = {f"sensor_{i}": offsets[f"sensor_{i}"] for i in moved}
        findings.append(
            "the sets follow from the angles only with closed sectors and Table 1 read to its "
            f"{params.sector_tol_rad:g} rad rounding: sensors {', '.join(map(str, moved))} sit "
            f"{min(abs(v) for v in outside.values()):.1e} to {max(abs(v) for v in outside.values()):.1e} rad "
            "outside the sectors they are counted in (0.524 vs pi/6 = 0.5236, 1.571 vs pi/2 = 1.5708); "
            f"the shared sensors {' and '.join(map(str, shared))} lie on the side/centre boundaries"
        )
        corrections.append("sectors closed, boundary sensors (delta = +-pi/6) in both regions")
        witness = witness or {f"offset_{k}_rad": v for k, v in outside.items()}
    found = None
    if findings:
        n, label, idx = wrong[0] if wrong else (1, printed[0][0], printed[0][1])
        found = erratum(
            equation="9",
            printed=code(f"D^{label}_min = min{{D_i : i = {', '.join(map(str, idx))}}} (line {n})"),
            finding="; ".join(findings),
            witness=witness,
            corrected="; ".join(corrections),
        )
    return conclude(steps, details=details, erratum=found)


def _conflict(printed: Sequence[tuple[str, tuple[int, ...]]], line: int) -> dict | None:
    """A distance vector on which line ``line`` and another line with its label disagree."""
    label, idx = printed[line]
    for j, (other, idx2) in enumerate(printed):
        if j != line and other == label and set(idx) != set(idx2):
            D = [sp.Integer(1) if (i in idx) != (i in idx2) and i in idx else sp.Integer(4) for i in range(8)]
            m1, m2 = sp.Min(*[D[i] for i in idx]), sp.Min(*[D[i] for i in idx2])
            return {"D": [float(x) for x in D], f"line_{line + 1}_D{label}": float(m1), f"line_{j + 1}_D{label}": float(m2)}
    return None


def _tangent_reading(y: sp.Expr, delta: sp.Expr, side: int) -> sp.Expr:
    """The reading at which the ray from height y at angle delta meets y = side (R + D_s)."""
    dbar = sp.Symbol("dbar", real=True)
    (sol,) = sp.solve(sp.Eq(y + dbar * sp.sin(delta), side * (E.R + E.D_s)), dbar)
    return sol


@budgeted
def check_eq10(
    dl: Deadline,
    params: Params = PAPER,
    printed: Callable[..., sp.Expr] = E.eq10,
    printed_mirror: Callable[..., sp.Expr] = E.eq10_mirror,
) -> Outcome:
    """EQ-10: d-bar from the ray / tangent-line intersection, left and right, and their symmetry."""
    y, delta = E.y_s, E.delta
    left, right = _tangent_reading(y, delta, +1), _tangent_reading(y, delta, -1)
    steps = [
        ("left ray meets y = R + D_s at the printed d-bar", *identity(printed(E.R, E.D_s, y, delta), left, dl)),
        ("right ray meets y = -(R + D_s) at the printed mirror form", *identity(printed_mirror(E.R, E.D_s, y, delta), right, dl)),
        (
            "mirror form at the reflected sensor equals the left form",
            *identity(printed_mirror(E.R, E.D_s, -y, -delta), printed(E.R, E.D_s, y, delta), dl),
        ),
    ]
    reg = regions(params)
    s = params.sensors
    at = {E.R: exact(params.robot_radius_m), E.D_s: exact(params.security_distance_m)}
    values = {}
    for name, (i, j) in {"dbar1": reg.corner_pair, "dbar2": reg.edge_pair}.items():
        mirror = exact(s[j].y_m) == -exact(s[i].y_m) and exact(s[j].delta_rad) == -exact(s[i].delta_rad)
        steps.append(
            (
                f"sensors {i} and {j} are mirror images in Table 1",
                Verdict.proved if mirror else Verdict.refuted,
                None if mirror else {"y_i": s[i].y_m, "y_j": s[j].y_m},
            )
        )
        v = value(printed(E.R, E.D_s, exact(s[i].y_m), exact(s[i].delta_rad)).subs(at), {})
        steps.append(
            (
                f"{name} (sensor {i}) is a positive reading",
                Verdict.proved if v > 0 else Verdict.refuted,
                None if v > 0 else {name: float(v)},
            )
        )
        values[f"{name}_m"] = float(v)
    return conclude(steps, details={"values": values, "sensors": {"dbar1": list(reg.corner_pair), "dbar2": list(reg.edge_pair)}})


@budgeted
def check_eq11(dl: Deadline, params: Params = PAPER, printed: Callable[..., sp.Expr] = E.eq11) -> Outcome:
    """EQ-11: oP-bar is the norm of the tangent-line intersection point (whose y is R + D_s)."""
    x, y, delta = E.x_s, E.y_s, E.delta
    steps = []
    for side, name in ((+1, "left"), (-1, "right")):
        dbar = _tangent_reading(y, delta, side)
        px, py = E.eq3(dbar, x, y, delta)
        steps.append((f"{name}: point lies on the tangent line", *identity(py, side * (E.R + E.D_s), dl)))
        steps.append(
            (f"{name}: printed oP-bar^2 is |P-bar|^2", *identity(printed(dbar, x, y, delta) ** 2, px**2 + (E.R + E.D_s) ** 2, dl))
        )
    reg = regions(params)
    s = params.sensors
    at = {E.R: exact(params.robot_radius_m), E.D_s: exact(params.security_distance_m)}
    values = {}
    for name, i in (("oP1", reg.corner_pair[0]), ("oP2", reg.edge_pair[0])):
        dbar = _tangent_reading(exact(s[i].y_m), exact(s[i].delta_rad), +1)
        values[f"{name}_m"] = float(value(printed(dbar, exact(s[i].x_m), exact(s[i].y_m), exact(s[i].delta_rad)).subs(at), {}))
    return conclude(
        steps, details={"values": values, "note": "the text says 'From (9)'; Eq. 11 is Eq. 5 evaluated at the d-bar of Eq. 10"}
    )


def audits() -> list[Obligation]:
    """The paper audits of Eq. 9-11 at Table 1."""
    return [
        audit(
            "EQ-9",
            "Eq. 9's four lines name D^L, D^C, D^R and D_min over the sensors whose Table 1 angles lie in the "
            "left, centre and right closed 60 degree sectors (and all sensors).",
            check_eq9,
        ),
        audit(
            "EQ-10",
            "Eq. 10's d-bar_1, d-bar_2 (and their mirror forms with sensors 6 and 5) are the readings at which "
            "the rays meet the lines y = +-(R + D_s), for all sensor poses, positive at Table 1.",
            check_eq10,
        ),
        audit(
            "EQ-11",
            "Eq. 11's oP-bar_1, oP-bar_2 are the centre distances of those intersection points, for all sensor poses.",
            check_eq11,
        ),
    ]
