"""The rule language the supervisor is written in once, and walkers every backend shares.

Expressions name quantities (D_i, rho, parameters, constants) and combine them with min, + and -.
Conditions compare expressions and combine with and/or/not. A tree is Branch(cond, then, else_)
over Leaf(State). The numeric controller, the z3 model, the mutation engine and the report all
walk these same frozen objects.
"""

from __future__ import annotations

import enum
from collections.abc import Iterator
from dataclasses import dataclass


class State(enum.Enum):
    """A supervisor decision; NoRule marks inputs for which a variant's source gives no rule."""

    Pause = "Pause"
    Forward = "Forward"
    TurnLeft = "TurnLeft"
    TurnRight = "TurnRight"
    Backward = "Backward"
    NoRule = "NoRule"

    @property
    def code(self) -> int:
        """Small integer used by batched backends."""
        return _CODES[self]

    @staticmethod
    def from_code(code: int) -> State:
        """Inverse of ``code``."""
        return _STATES[int(code)]

    @property
    def mirrored(self) -> State:
        """The state for the mirror-image world (left and right swapped)."""
        return {State.TurnLeft: State.TurnRight, State.TurnRight: State.TurnLeft}.get(self, self)

    @property
    def moves(self) -> bool:
        """Whether the state commands motion (NoRule counts as motion: nothing stops the robot)."""
        return self is not State.Pause


_STATES = tuple(State)
_CODES = {s: i for i, s in enumerate(_STATES)}
MOTION_STATES = (State.Forward, State.TurnLeft, State.TurnRight, State.Backward)


# ---- expressions -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Dist:
    """D_i: Eq. 5 of raw reading d_i, clipped at R_th."""

    index: int


@dataclass(frozen=True)
class Goal:
    """rho: distance from the robot centre to the goal (Eq. 8)."""


@dataclass(frozen=True)
class Param:
    """A parameter by name: a Params field or a derived value (``op1_m``, ``op2_m``)."""

    name: str


@dataclass(frozen=True)
class Const:
    """A numeric constant."""

    value: float


@dataclass(frozen=True)
class Named:
    """A named quantity (DL, DC, DR, Dmin) standing for its defining expression."""

    name: str
    expr: Expr


@dataclass(frozen=True)
class Min:
    """The minimum of two or more expressions."""

    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Add:
    """a + b."""

    a: Expr
    b: Expr


@dataclass(frozen=True)
class Sub:
    """a - b."""

    a: Expr
    b: Expr


Expr = Dist | Goal | Param | Const | Named | Min | Add | Sub


# ---- conditions --------------------------------------------------------------------------------

CMP_OPS = ("<", "<=", ">", ">=")


@dataclass(frozen=True)
class Cmp:
    """a op b for op in <, <=, >, >=."""

    op: str
    a: Expr
    b: Expr

    def __post_init__(self) -> None:
        assert self.op in CMP_OPS, self.op


@dataclass(frozen=True)
class And:
    """All of args."""

    args: tuple[Cond, ...]


@dataclass(frozen=True)
class Or:
    """Any of args."""

    args: tuple[Cond, ...]


@dataclass(frozen=True)
class Not:
    """Negation."""

    arg: Cond


@dataclass(frozen=True)
class Invalid:
    """Raw reading d_i is not a usable range: NaN, infinite or negative."""

    index: int


Cond = Cmp | And | Or | Not | Invalid


# ---- trees -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Leaf:
    """A decision."""

    state: State


@dataclass(frozen=True)
class Branch:
    """if cond then ``then`` else ``else_``."""

    cond: Cond
    then: Tree
    else_: Tree


Tree = Branch | Leaf


# ---- walkers -----------------------------------------------------------------------------------


def nodes(tree: Tree, path: str = "") -> Iterator[tuple[str, Tree]]:
    """Every node with its path: "" is the root, then "T"/"E" per then/else step."""
    yield path, tree
    if isinstance(tree, Branch):
        yield from nodes(tree.then, path + "T")
        yield from nodes(tree.else_, path + "E")


def leaves(tree: Tree) -> list[tuple[str, Leaf]]:
    """Every leaf with its path."""
    return [(p, n) for p, n in nodes(tree) if isinstance(n, Leaf)]


def branches(tree: Tree) -> list[tuple[str, Branch]]:
    """Every branch node with its path."""
    return [(p, n) for p, n in nodes(tree) if isinstance(n, Branch)]


def subtree(tree: Tree, path: str) -> Tree:
    """The node at ``path``."""
    node = tree
    for step in path:
        assert isinstance(node, Branch), path
        node = node.then if step == "T" else node.else_
    return node


def path_conditions(tree: Tree, path: str) -> list[tuple[Cond, bool]]:
    """The branch conditions (and whether each holds) on the way from the root to ``path``."""
    out: list[tuple[Cond, bool]] = []
    node = tree
    for step in path:
        assert isinstance(node, Branch), path
        out.append((node.cond, step == "T"))
        node = node.then if step == "T" else node.else_
    return out


def replace_at(tree: Tree, path: str, new: Tree) -> Tree:
    """A copy of ``tree`` with the node at ``path`` replaced by ``new``."""
    if not path:
        return new
    assert isinstance(tree, Branch), path
    if path[0] == "T":
        return Branch(tree.cond, replace_at(tree.then, path[1:], new), tree.else_)
    return Branch(tree.cond, tree.then, replace_at(tree.else_, path[1:], new))


def uses_goal(node: Tree | Cond | Expr) -> bool:
    """Whether rho appears anywhere below ``node``."""
    match node:
        case Goal():
            return True
        case Branch(cond, then, else_):
            return uses_goal(cond) or uses_goal(then) or uses_goal(else_)
        case Cmp(_, a, b) | Add(a, b) | Sub(a, b):
            return uses_goal(a) or uses_goal(b)
        case And(args) | Or(args) | Min(args):
            return any(uses_goal(a) for a in args)
        case Not(arg):
            return uses_goal(arg)
        case Named(_, expr):
            return uses_goal(expr)
        case _:
            return False


# ---- printing ----------------------------------------------------------------------------------

_PARAM_SYMBOLS = {
    "robot_radius_m": "R",
    "security_distance_m": "D_s",
    "threshold_m": "R_th",
    "dbar_m": "Dbar",
    "goal_tol_m": "rho_tol",
    "op1_m": "oP1",
    "op2_m": "oP2",
}


def expr_text(e: Expr) -> str:
    """Pseudocode for an expression, in the paper's symbols."""
    match e:
        case Dist(i):
            return f"D{i}"
        case Goal():
            return "rho"
        case Param(name):
            return _PARAM_SYMBOLS.get(name, name)
        case Const(v):
            return repr(v)
        case Named(name, _):
            return name
        case Min(args):
            return "min(" + ", ".join(expr_text(a) for a in args) + ")"
        case Add(a, b):
            return f"{expr_text(a)} + {expr_text(b)}"
        case Sub(a, b):
            b_text = expr_text(b)
            return f"{expr_text(a)} - " + (f"({b_text})" if isinstance(b, (Add, Sub)) else b_text)
    raise AssertionError(e)


def cond_text(c: Cond) -> str:
    """Pseudocode for a condition."""
    match c:
        case Cmp(op, a, b):
            return f"{expr_text(a)} {op} {expr_text(b)}"
        case And(args):
            return " && ".join(f"({cond_text(a)})" for a in args)
        case Or(args):
            return " || ".join(f"({cond_text(a)})" for a in args)
        case Not(arg):
            return f"!({cond_text(arg)})"
        case Invalid(i):
            return f"invalid(d{i})"
    raise AssertionError(c)


def pseudocode(tree: Tree) -> list[tuple[str, str]]:
    """The tree as if/else pseudocode: (path of the node the line belongs to, line text)."""
    out: list[tuple[str, str]] = []

    def emit(node: Tree, path: str, depth: int) -> None:
        pad = "    " * depth
        if isinstance(node, Leaf):
            out.append((path, f"{pad}state = {node.state.value};"))
            return
        out.append((path, f"{pad}if ({cond_text(node.cond)}) {{"))
        emit(node.then, path + "T", depth + 1)
        out.append((path + "E", f"{pad}}} else {{"))
        emit(node.else_, path + "E", depth + 1)
        out.append((path, f"{pad}}}"))

    emit(tree, "", 0)
    return out
