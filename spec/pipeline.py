"""The whole decision in the rule language: raw readings to (state, v, omega), written once.

Eq. 5 turns each raw reading d_i into D_i = min(sqrt((d*d + k_i) + (2*d)*c_i), R_th) (the
definition every concrete backend evaluates for Dist(i); the z3 encodings reason about its image
instead). The guarded rule tree picks the state from D_i, the region minima and rho. Each state's
command is the direction policy's steering point (x_k, y_k) fed to a velocity law (Eq. 12-16),
scaled by Eq. 15 with the tree's own D_min. Every operation is written in the order the
controller has always performed it, so the generated scalar code is the same IEEE computation.

The policies (``nav_impl.policy`` documents them; tests/nav_impl/reference.py is a hand-written reference):
``sector`` steers Forward toward the goal bearing clamped to the centre sector and turns toward
the side sectors' bisectors; ``paper`` turns toward +-pi/4; ``straight`` drives Forward straight.
Stops (Pause, NoRule, or a non-finite D_min) command (0, 0).

A stateful controller (a file with ``memory`` slots) reads what it remembered as Memory nodes and,
with each state's command, says what it remembers next (``Command.memory``): the state is one more
input of the decision and one more output, so every backend gets it from this one source.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from spec.derived import eq5_constants
from spec.errors import InputError
from spec.params import Params
from spec.regions import regions
from spec.rules import (
    Abs,
    Add,
    And,
    Atan2,
    Bearing,
    Cmp,
    Cond,
    Const,
    Cos,
    Dist,
    Div,
    Expr,
    Goal,
    Invalid,
    Min,
    Mul,
    Named,
    Neg,
    Not,
    Or,
    Param,
    Reading,
    Select,
    Sin,
    Sqrt,
    State,
    Sub,
    Tan,
    Tree,
    ge,
    gt,
    lt,
)
from spec.substitution import replacement
from spec.supervisor import controller, quantities, written_tree
from spec.treefile import MemorySlot

_NAN, _INF = Const(math.nan), Const(math.inf)


@dataclass(frozen=True)
class Steering:
    """A direction policy as data: whether Forward follows the goal, and the turn bearing."""

    name: str
    forward_uses_goal: bool = True  # False: Forward steers straight ahead
    turn_bearing_rad: float | None = None  # None: the side sector's bisector (the sector width)


STEERING = {
    "sector": Steering("sector"),
    "paper": Steering("paper", turn_bearing_rad=math.pi / 4),
    "straight": Steering("straight", forward_uses_goal=False),
}


@dataclass(frozen=True)
class Command:
    """What one state commands: (v, omega) as expressions."""

    state: State
    v: Expr
    omega: Expr
    memory: tuple[Expr, ...] = ()  # what each memory slot holds after this decision


@dataclass(frozen=True)
class Pipeline:
    """Definitions, tree and per-state commands of one controller: what every backend compiles.

    ``distances[i]`` defines Dist(i) over Reading(i); ``invalid[i]`` is the guard's Invalid(i);
    ``reported`` are the quantities a decision
    reports (D_i, NaN where reading i is invalid, then D^L, D^C, D^R, D_min, NaN when a reading of
    the region is invalid); ``commands`` has one entry per State, in State order; ``memory`` the state a stateful
    controller carries between decisions (empty for a memoryless one).
    """

    distances: tuple[Expr, ...]
    tree: Tree
    invalid: tuple[Cond, ...]
    reported: tuple[Expr, ...]
    commands: tuple[Command, ...]
    memory: tuple[MemorySlot, ...] = ()  # the slots the tree and the commands read as Memory nodes

    def command(self, state: State) -> Command:
        """The command of ``state``."""
        return self.commands[state.code]


def eq5_distance(params: Params, i: int) -> Expr:
    """Eq. 5 of raw reading i clipped at R_th, in the controller's operation order."""
    k, c = eq5_constants(params)
    d = Reading(i)
    radicand = Add(Add(Mul(d, d), Const(k[i])), Mul(Mul(Const(2.0), d), Const(c[i])))
    return Min((Sqrt(radicand), Param("threshold_m")))


def _is_zero(x: Expr) -> Cond:
    """x == 0 (false on NaN), with the rule language's comparisons."""
    return And((Cmp(">=", x, Const(0.0)), Cmp("<=", x, Const(0.0))))


def _finite(x: Expr) -> Cond:
    """x is neither infinite nor NaN."""
    return lt(Abs(x), _INF)


def _speed_factor(d_obs: Expr, tag: str) -> Expr:
    """Eq. 15: mu = 1 when d_obs >= d-bar_min, else d_obs / d-bar_min."""
    dmin_bar = Param("dmin_bar_m")
    return Named(f"mu[{tag}]", Select(ge(d_obs, dmin_bar), Const(1.0), Div(d_obs, dmin_bar)))


def _heading(xk: Expr, yk: Expr, tag: str) -> Expr:
    """Eq. 13-14: phi_d on reaching (x_k, y_k) along the circle driven forward from the origin;
    on the x-axis 0 ahead (and at the origin), pi behind."""
    r = Div(Add(Mul(xk, xk), Mul(yk, yk)), Mul(Const(2.0), yk))
    on_arc = Select(ge(yk, Const(0.0)), Atan2(xk, Sub(r, yk)), Neg(Atan2(xk, Sub(yk, r))))
    on_axis = Select(lt(xk, Const(0.0)), Const(math.pi), Const(0.0))
    return Named(f"phi_d[{tag}]", Select(Not(_is_zero(yk)), on_arc, on_axis))


def _cot(t: Expr) -> Expr:
    return Select(Not(_is_zero(t)), Div(Const(1.0), t), _INF)


def _law_eq16(xk: Expr, yk: Expr, d_obs: Expr, tag: str) -> tuple[Expr, Expr]:
    """Eq. 16 as printed (its set notation read as unions) at phi_d of (x_k, y_k) and mu(d_obs)."""
    phi, mu = _heading(xk, yk, tag), _speed_factor(d_obs, tag)
    p0, vm, wm = Param("phi0_rad"), Param("v_max_mps"), Param("omega_max_radps")
    a = Named(f"|phi_d|[{tag}]", Abs(phi))
    sg = Named(f"sgn(phi_d)[{tag}]", Select(gt(phi, Const(0.0)), Const(1.0), Select(lt(phi, Const(0.0)), Const(-1.0), phi)))
    back = Named(f"phi_back[{tag}]", Sub(Mul(sg, Const(math.pi)), phi))
    tan_phi, tan_back = Named(f"tan(phi_d)[{tag}]", Tan(phi)), Named(f"tan(phi_back)[{tag}]", Tan(back))
    b1 = Cmp("<=", a, p0)
    b2 = And((gt(a, p0), Cmp("<=", a, Const(math.pi / 2))))
    b3 = ge(a, Sub(Const(math.pi), p0))
    v = Select(
        b1,
        Mul(mu, vm),
        Select(
            b2, Mul(Mul(mu, wm), Abs(_cot(tan_phi))), Select(b3, Mul(Neg(mu), vm), Mul(Mul(Neg(mu), wm), Abs(_cot(tan_back))))
        ),
    )
    # |cot| at +-pi/2 is ~6e-17 in floats; the law means exactly 0 there (pure rotation).
    v = Select(Cmp("<=", Abs(Sub(a, Const(math.pi / 2))), Const(1e-15)), Const(0.0), v)
    w = Select(
        b1,
        Mul(Mul(mu, vm), tan_phi),
        Select(b2, Mul(Mul(mu, wm), sg), Select(b3, Mul(Mul(mu, vm), tan_back), Mul(Mul(mu, wm), sg))),
    )
    return v, w


def _law_arc(xk: Expr, yk: Expr, d_obs: Expr, tag: str) -> tuple[Expr, Expr]:
    """Drive the circle of Eq. 13 through (x_k, y_k) at the largest speed within mu v_max and
    mu omega_max, forward when x_k >= 0; (0, 0) at the origin."""
    vm, wm = Param("v_max_mps"), Param("omega_max_radps")
    n2 = Add(Mul(xk, xk), Mul(yk, yk))
    kappa = Named(f"kappa[{tag}]", Select(gt(n2, Const(0.0)), Div(Mul(Const(2.0), yk), n2), Const(0.0)))
    turn_limited = Select(Not(_is_zero(kappa)), Div(wm, Abs(kappa)), _INF)
    s = Select(lt(vm, turn_limited), vm, turn_limited)  # np.minimum(v_max, .): NaN propagates
    direction = Select(ge(xk, Const(0.0)), Const(1.0), Const(-1.0))
    at_origin = And((_is_zero(xk), _is_zero(yk)))
    v = Named(f"v[{tag}]", Select(at_origin, Const(0.0), Mul(Mul(direction, _speed_factor(d_obs, tag)), s)))
    return v, Mul(v, kappa)


#: A velocity law: (x_k, y_k) the steering point in the body frame, d_obs the distance Eq. 15 scales
#: by, a tag naming the state in its Named nodes -> (v, omega), in the rule language, so that every
#: backend compiles it. The built-in ones; a plugin adds its own (``navproof.plugins``).
VelocityLaw = Callable[[Expr, Expr, Expr, str], tuple[Expr, Expr]]
LAWS: dict[str, VelocityLaw] = {"eq16": _law_eq16, "arc": _law_arc}


def _constant_point(angle: float, reach: float) -> tuple[Expr, Expr]:
    if angle == math.pi:  # exactly behind: sin(pi) = 1.2e-16 would leave the x-axis
        return Const(-reach), Const(0.0)
    return Const(reach * math.cos(angle)), Const(reach * math.sin(angle))


def _steering_point(steer: Steering, state: State, params: Params) -> tuple[Expr, Expr] | None:
    """(x_k, y_k) in the body frame that ``state`` steers toward, or None for a stop."""
    w, reach = params.sector_width_rad, params.lookahead_m
    turn = w if steer.turn_bearing_rad is None else steer.turn_bearing_rad
    match state:
        case State.TurnLeft:
            return _constant_point(turn, reach)
        case State.TurnRight:
            return _constant_point(-turn, reach)
        case State.Backward:
            return _constant_point(math.pi, reach)
        case State.Forward:
            rho, look = Goal(), Param("lookahead_m")
            near = Select(gt(Const(1e-9), rho), Const(1e-9), rho)  # max(rho, 1e-9)
            far = Named("reach[Forward]", Select(_finite(rho), Select(lt(near, look), near, look), look))
            if not steer.forward_uses_goal:
                return Mul(far, Const(math.cos(0.0))), Mul(far, Const(math.sin(0.0)))
            half = Div(Param("sector_width_rad"), Const(2.0))
            low = Select(lt(Bearing(), Neg(half)), Neg(half), Bearing())  # np.clip: NaN propagates
            angle = Named("bearing[Forward]", Select(gt(low, half), half, low))
            return Mul(far, Cos(angle)), Mul(far, Sin(angle))
    return None


def _command(state: State, steer: Steering, law: str, params: Params, d_obs: Expr) -> Command:
    point = _steering_point(steer, state, params)
    if point is None:
        return Command(state, Const(0.0), Const(0.0))
    xk, yk = Named(f"x_k[{state.value}]", point[0]), Named(f"y_k[{state.value}]", point[1])
    v, w = LAWS[law](xk, yk, d_obs, state.value)
    # A non-finite nearest distance or goal bearing (broken sonars or localisation) stops the robot
    # in every state (CMD-INVALID-GOAL-STOP): steering from a NaN bearing would pick a direction.
    ok = And((_finite(d_obs), _finite(Bearing())))
    v_lim, w_lim = _limited(v, Param("v_max_mps")), _limited(w, Param("omega_max_radps"))
    return Command(state, Select(ok, v_lim, Const(0.0)), Select(ok, w_lim, Const(0.0)))


def _limited(x: Expr, bound: Expr) -> Expr:
    """The output limiter every real drive has: x within [-bound, bound] as it is, beyond it the
    bound with x's sign, a non-finite x a stop. Each law keeps |v| <= v_max and |omega| <= omega_max
    in exact arithmetic; this keeps the rounded command there too (omega = v kappa can exceed
    omega_max by an ulp) and turns an overflow or NaN into 0 (CMD-BOUNDED, CMD-FINITE)."""
    beyond = Select(_finite(x), Select(gt(x, Const(0.0)), bound, Neg(bound)), Const(0.0))
    return Select(Cmp("<=", Abs(x), bound), x, beyond)


def pipeline(variant: str, params: Params, law: str = "eq16", policy: str = "sector") -> Pipeline:
    """The whole decision of ``variant`` at ``params`` with a velocity law and a direction policy;
    while a substitution for ``variant`` is in force (``spec.substitution``), its replacement."""
    original = written_pipeline(variant, params, law, policy)
    sub = replacement(variant)
    return original if sub is None else sub(original, params, law, policy)


def written_pipeline(variant: str, params: Params, law: str = "eq16", policy: str = "sector") -> Pipeline:
    """The whole decision of ``variant`` as written here, ignoring any substitution."""
    if law not in LAWS:
        raise InputError(f"law={law!r}: expected one of {', '.join(LAWS)}")
    if policy not in STEERING:
        raise InputError(f"policy={policy!r}: expected one of {', '.join(STEERING)}")
    reg = regions(params)
    q = quantities(reg)
    n = len(params.sensors)

    def unless_invalid(idx: tuple[int, ...], x: Expr) -> Expr:
        return Select(Or(tuple(Invalid(i) for i in idx)), _NAN, x)

    reported = (
        *(unless_invalid((i,), Dist(i)) for i in range(n)),
        unless_invalid(reg.left, q.DL),
        unless_invalid(reg.centre, q.DC),
        unless_invalid(reg.right, q.DR),
        unless_invalid(reg.all, q.Dmin),
    )
    steer = STEERING[policy]
    slots = controller(variant).memory(params)
    commands = tuple(_command(s, steer, law, params, q.Dmin) for s in State)
    return Pipeline(
        distances=tuple(eq5_distance(params, i) for i in range(n)),
        tree=written_tree(variant, params),
        invalid=tuple(Invalid(i) for i in range(n)),
        reported=reported,
        commands=tuple(Command(c.state, c.v, c.omega, tuple(m.next[c.state.code] for m in slots)) for c in commands),
        memory=slots,
    )
