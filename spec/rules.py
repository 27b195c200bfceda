"""The rule language the supervisor is written in once, and the one fold every backend shares.

Expressions name quantities (raw readings d_i, the Eq. 5 distances D_i, rho, xi, parameters,
constants, the memory m_i a stateful controller carried from its previous decision) and combine
them with min, + - * /, sqrt, |.|, the trigonometric functions of the
velocity laws and a conditional Select. Conditions compare expressions and combine with
and/or/not. A tree is Branch(cond, then, else_) over Leaf(State). The numeric controller, the
z3 model, the mutation engine and the report are all algebras of ``fold``: one exhaustive match
over the node union, so a new node type fails type checking in the fold and then in every
backend that does not handle it.
"""

from __future__ import annotations

import enum
import struct
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator
from dataclasses import dataclass, fields, is_dataclass
from typing import Any, Generic, TypeVar, assert_never, cast, final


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


@dataclass(frozen=True, eq=False)
class Const:
    """A numeric constant; equal to another exactly when the two doubles have the same bits, so
    that memoising folds never merge 0.0 with -0.0 (and NaN equals itself)."""

    value: float

    def _bits(self) -> int:
        return int(struct.unpack("<q", struct.pack("<d", float(self.value)))[0])

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Const) and self._bits() == other._bits()

    def __hash__(self) -> int:
        return hash(self._bits())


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


@dataclass(frozen=True)
class Reading:
    """d_i: raw sonar reading i (any double: the guard decides what is usable)."""

    index: int


@dataclass(frozen=True)
class Bearing:
    """xi: bearing of the goal in the body frame (Eq. 8)."""


@dataclass(frozen=True)
class Memory:
    """m_i: what memory slot i (named ``name``) held after the previous decision: the state a
    stateful controller carries from tick to tick (``spec.pipeline.Slot``)."""

    index: int
    name: str
    initial: float  # what the slot holds before the first decision
    values: tuple[float, ...] = ()  # every value the slot may hold (empty: any)
    # What each of ``values`` becomes in the world seen in a mirror (a latched side: its other
    # side), in ``values`` order; empty: every value is its own image.
    mirror: tuple[float, ...] = ()

    def image(self, value: float) -> float:
        """What ``value`` becomes when the world is mirrored left-right (itself when not listed)."""
        return dict(zip(self.values, self.mirror)).get(value, value)


@dataclass(frozen=True)
class Mul:
    """a * b."""

    a: Expr
    b: Expr


@dataclass(frozen=True)
class Div:
    """a / b (IEEE: x / 0 is +-inf or NaN)."""

    a: Expr
    b: Expr


@dataclass(frozen=True)
class Neg:
    """-a."""

    a: Expr


@dataclass(frozen=True)
class Sqrt:
    """sqrt(a), NaN for a negative a."""

    a: Expr


@dataclass(frozen=True)
class Abs:
    """|a|."""

    a: Expr


@dataclass(frozen=True)
class Select:
    """``a`` if ``cond`` holds, else ``b`` (only the chosen side matters)."""

    cond: Cond
    a: Expr
    b: Expr


@dataclass(frozen=True)
class Tan:
    """tan(a)."""

    a: Expr


@dataclass(frozen=True)
class Cos:
    """cos(a)."""

    a: Expr


@dataclass(frozen=True)
class Sin:
    """sin(a)."""

    a: Expr


@dataclass(frozen=True)
class Atan2:
    """atan2(y, x), in [-pi, pi]."""

    y: Expr
    x: Expr


Expr = (
    Dist
    | Goal
    | Param
    | Const
    | Named
    | Min
    | Add
    | Sub
    | Reading
    | Bearing
    | Memory
    | Mul
    | Div
    | Neg
    | Sqrt
    | Abs
    | Select
    | Tan
    | Cos
    | Sin
    | Atan2
)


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


def lt(a: Expr, b: Expr) -> Cmp:
    """a < b, the sugar the trees and the pipeline are written in."""
    return Cmp("<", a, b)


def gt(a: Expr, b: Expr) -> Cmp:
    """a > b."""
    return Cmp(">", a, b)


def ge(a: Expr, b: Expr) -> Cmp:
    """a >= b."""
    return Cmp(">=", a, b)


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


Node = Expr | Cond | Tree


def _hash_once(structural: Callable[[Any], int]) -> Callable[[Any], int]:
    """A node's structural hash, computed once and kept on the node: the folds memoise by node,
    and an uncached frozen-dataclass hash re-walks the whole subtree (a DAG unfolded) each time."""

    def __hash__(self: Any) -> int:
        h = self.__dict__.get("_hash")
        if h is None:
            h = structural(self)
            object.__setattr__(self, "_hash", h)
        return cast(int, h)

    return __hash__


def _state(self: Any) -> dict[str, Any]:
    # The cached hash never travels: string hashes differ between interpreters.
    return {k: v for k, v in self.__dict__.items() if k != "_hash"}


for _cls in Node.__args__:
    _cls.__hash__ = _hash_once(_cls.__hash__)
    _cls.__getstate__ = _state


# ---- the fold ----------------------------------------------------------------------------------

E = TypeVar("E")
C = TypeVar("C")
T = TypeVar("T")


class Algebra(ABC, Generic[E, C, T]):
    """What one backend makes of each node type, given what its children were folded to.

    E, C and T are the backend's results for expressions, conditions and trees. A backend that
    needs context (a path, a mask, a depth) makes its result a function of that context. Every
    method receives the node itself (for its fields) and its children's results.
    """

    @abstractmethod
    def dist(self, node: Dist) -> E: ...
    @abstractmethod
    def goal(self, node: Goal) -> E: ...
    @abstractmethod
    def param(self, node: Param) -> E: ...
    @abstractmethod
    def const(self, node: Const) -> E: ...
    @abstractmethod
    def named(self, node: Named, expr: E) -> E: ...
    @abstractmethod
    def minimum(self, node: Min, args: tuple[E, ...]) -> E: ...
    @abstractmethod
    def add(self, node: Add, a: E, b: E) -> E: ...
    @abstractmethod
    def sub(self, node: Sub, a: E, b: E) -> E: ...
    @abstractmethod
    def reading(self, node: Reading) -> E: ...
    @abstractmethod
    def bearing(self, node: Bearing) -> E: ...
    @abstractmethod
    def memory(self, node: Memory) -> E: ...
    @abstractmethod
    def mul(self, node: Mul, a: E, b: E) -> E: ...
    @abstractmethod
    def div(self, node: Div, a: E, b: E) -> E: ...
    @abstractmethod
    def neg(self, node: Neg, a: E) -> E: ...
    @abstractmethod
    def sqrt(self, node: Sqrt, a: E) -> E: ...
    @abstractmethod
    def abs(self, node: Abs, a: E) -> E: ...
    @abstractmethod
    def select(self, node: Select, cond: C, a: E, b: E) -> E: ...
    @abstractmethod
    def tan(self, node: Tan, a: E) -> E: ...
    @abstractmethod
    def cos(self, node: Cos, a: E) -> E: ...
    @abstractmethod
    def sin(self, node: Sin, a: E) -> E: ...
    @abstractmethod
    def atan2(self, node: Atan2, y: E, x: E) -> E: ...
    @abstractmethod
    def cmp(self, node: Cmp, a: E, b: E) -> C: ...
    @abstractmethod
    def and_(self, node: And, args: tuple[C, ...]) -> C: ...
    @abstractmethod
    def or_(self, node: Or, args: tuple[C, ...]) -> C: ...
    @abstractmethod
    def not_(self, node: Not, arg: C) -> C: ...
    @abstractmethod
    def invalid(self, node: Invalid) -> C: ...
    @abstractmethod
    def leaf(self, node: Leaf) -> T: ...
    @abstractmethod
    def branch(self, node: Branch, cond: C, then: T, else_: T) -> T: ...


#: Every backend algebra by name (filled by ``backend``), so a test can check that none is abstract.
BACKENDS: dict[str, type[Algebra[Any, Any, Any]]] = {}

A = TypeVar("A", bound=type[Algebra[Any, Any, Any]])


def backend(name: str) -> Callable[[A], A]:
    """Register an algebra class as the backend ``name``."""

    def register(cls: A) -> A:
        assert name not in BACKENDS, name
        BACKENDS[name] = cls
        return cls

    return register


class Fold(Generic[E, C, T]):
    """Folds nodes bottom-up through one algebra, memoised by node: a subexpression that occurs
    many times (a Named minimum, a shared subtree) is computed once per Fold."""

    def __init__(self, algebra: Algebra[E, C, T]) -> None:
        self.algebra = algebra
        self._memo: dict[Node, object] = {}

    def expr(self, e: Expr) -> E:
        """The algebra's result for an expression."""
        return cast(E, self._node(e))

    def cond(self, c: Cond) -> C:
        """The algebra's result for a condition."""
        return cast(C, self._node(c))

    def tree(self, t: Tree) -> T:
        """The algebra's result for a tree."""
        return cast(T, self._node(t))

    def _node(self, node: Node) -> object:
        if node in self._memo:
            return self._memo[node]
        alg = self.algebra
        out: object
        match node:
            case Dist():
                out = alg.dist(node)
            case Goal():
                out = alg.goal(node)
            case Param():
                out = alg.param(node)
            case Const():
                out = alg.const(node)
            case Named(_, inner):
                out = alg.named(node, self.expr(inner))
            case Min(args):
                out = alg.minimum(node, tuple(self.expr(a) for a in args))
            case Add(a, b):
                out = alg.add(node, self.expr(a), self.expr(b))
            case Sub(a, b):
                out = alg.sub(node, self.expr(a), self.expr(b))
            case Reading():
                out = alg.reading(node)
            case Bearing():
                out = alg.bearing(node)
            case Memory():
                out = alg.memory(node)
            case Mul(a, b):
                out = alg.mul(node, self.expr(a), self.expr(b))
            case Div(a, b):
                out = alg.div(node, self.expr(a), self.expr(b))
            case Neg(a):
                out = alg.neg(node, self.expr(a))
            case Sqrt(a):
                out = alg.sqrt(node, self.expr(a))
            case Abs(a):
                out = alg.abs(node, self.expr(a))
            case Select(cond, a, b):
                out = alg.select(node, self.cond(cond), self.expr(a), self.expr(b))
            case Tan(a):
                out = alg.tan(node, self.expr(a))
            case Cos(a):
                out = alg.cos(node, self.expr(a))
            case Sin(a):
                out = alg.sin(node, self.expr(a))
            case Atan2(y, x):
                out = alg.atan2(node, self.expr(y), self.expr(x))
            case Cmp(_, a, b):
                out = alg.cmp(node, self.expr(a), self.expr(b))
            case And(args):
                out = alg.and_(node, tuple(self.cond(a) for a in args))
            case Or(args):
                out = alg.or_(node, tuple(self.cond(a) for a in args))
            case Not(arg):
                out = alg.not_(node, self.cond(arg))
            case Invalid():
                out = alg.invalid(node)
            case Leaf():
                out = alg.leaf(node)
            case Branch(cond, then, else_):
                out = alg.branch(node, self.cond(cond), self.tree(then), self.tree(else_))
            case _:
                assert_never(node)
        self._memo[node] = out
        return out


# ---- tree outline: paths, leaves and comparisons -----------------------------------------------


@dataclass(frozen=True)
class Site:
    """One tree node at its path: the node, and which of branch or leaf it is."""

    path: str
    node: Tree
    branch: Branch | None
    leaf: Leaf | None


_Sites = Callable[[str], tuple[Site, ...]]


@final
@backend("outline")
class _Outline(Algebra[tuple[Cmp, ...], tuple[Cmp, ...], _Sites]):
    """Every node at its path (pre-order), and the comparisons inside an expression or condition."""

    def dist(self, node: Dist) -> tuple[Cmp, ...]:
        return ()

    def goal(self, node: Goal) -> tuple[Cmp, ...]:
        return ()

    def param(self, node: Param) -> tuple[Cmp, ...]:
        return ()

    def const(self, node: Const) -> tuple[Cmp, ...]:
        return ()

    def named(self, node: Named, expr: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return expr

    def minimum(self, node: Min, args: tuple[tuple[Cmp, ...], ...]) -> tuple[Cmp, ...]:
        return tuple(c for a in args for c in a)

    def add(self, node: Add, a: tuple[Cmp, ...], b: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a + b

    def sub(self, node: Sub, a: tuple[Cmp, ...], b: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a + b

    def reading(self, node: Reading) -> tuple[Cmp, ...]:
        return ()

    def bearing(self, node: Bearing) -> tuple[Cmp, ...]:
        return ()

    def memory(self, node: Memory) -> tuple[Cmp, ...]:
        return ()

    def mul(self, node: Mul, a: tuple[Cmp, ...], b: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a + b

    def div(self, node: Div, a: tuple[Cmp, ...], b: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a + b

    def neg(self, node: Neg, a: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a

    def sqrt(self, node: Sqrt, a: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a

    def abs(self, node: Abs, a: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a

    def select(self, node: Select, cond: tuple[Cmp, ...], a: tuple[Cmp, ...], b: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return cond + a + b

    def tan(self, node: Tan, a: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a

    def cos(self, node: Cos, a: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a

    def sin(self, node: Sin, a: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return a

    def atan2(self, node: Atan2, y: tuple[Cmp, ...], x: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return y + x

    def cmp(self, node: Cmp, a: tuple[Cmp, ...], b: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return (node, *a, *b)

    def and_(self, node: And, args: tuple[tuple[Cmp, ...], ...]) -> tuple[Cmp, ...]:
        return tuple(c for a in args for c in a)

    def or_(self, node: Or, args: tuple[tuple[Cmp, ...], ...]) -> tuple[Cmp, ...]:
        return tuple(c for a in args for c in a)

    def not_(self, node: Not, arg: tuple[Cmp, ...]) -> tuple[Cmp, ...]:
        return arg

    def invalid(self, node: Invalid) -> tuple[Cmp, ...]:
        return ()

    def leaf(self, node: Leaf) -> _Sites:
        return lambda path: (Site(path, node, None, node),)

    def branch(self, node: Branch, cond: tuple[Cmp, ...], then: _Sites, else_: _Sites) -> _Sites:
        return lambda path: (Site(path, node, node, None), *then(path + "T"), *else_(path + "E"))


def sites(tree: Tree) -> tuple[Site, ...]:
    """Every node of ``tree`` with its path, in pre-order: "" is the root, then "T"/"E" per step."""
    return Fold(_Outline()).tree(tree)("")


def nodes(tree: Tree) -> list[tuple[str, Tree]]:
    """Every node with its path: "" is the root, then "T"/"E" per then/else step."""
    return [(s.path, s.node) for s in sites(tree)]


def leaves(tree: Tree) -> list[tuple[str, Leaf]]:
    """Every leaf with its path."""
    return [(s.path, s.leaf) for s in sites(tree) if s.leaf is not None]


def branches(tree: Tree) -> list[tuple[str, Branch]]:
    """Every branch node with its path."""
    return [(s.path, s.branch) for s in sites(tree) if s.branch is not None]


def walk(x: object) -> Iterator[object]:
    """Every node of a rule-language value once (a shared sub-expression once), in no set order."""
    seen: set[int] = set()
    stack: list[object] = [x]
    while stack:
        y = stack.pop()
        if id(y) in seen:
            continue
        seen.add(id(y))
        yield y
        if isinstance(y, tuple):
            stack.extend(y)
        elif is_dataclass(y) and not isinstance(y, type):
            stack.extend(getattr(y, f.name) for f in fields(y))


def memory_nodes(tree: Tree) -> tuple[Memory, ...]:
    """The Memory nodes the tree reads, by slot (empty for a memoryless tree)."""
    found = {x.index: x for x in walk(tree) if isinstance(x, Memory)}
    return tuple(found[i] for i in sorted(found))


def comparisons(tree: Tree) -> tuple[Cmp, ...]:
    """Every comparison in the branch conditions of ``tree``, branches in pre-order."""
    fold = Fold(_Outline())
    return tuple(c for s in fold.tree(tree)("") if s.branch is not None for c in fold.cond(s.branch.cond))


def _branch_at(tree: Tree, path: str) -> Branch:
    by_path = {s.path: s for s in sites(tree)}
    site = by_path.get(path)
    assert site is not None and site.branch is not None, path
    return site.branch


def subtree(tree: Tree, path: str) -> Tree:
    """The node at ``path``."""
    by_path = {s.path: s.node for s in sites(tree)}
    assert path in by_path, path
    return by_path[path]


def path_conditions(tree: Tree, path: str) -> list[tuple[Cond, bool]]:
    """The branch conditions (and whether each holds) on the way from the root to ``path``."""
    return [(_branch_at(tree, path[:k]).cond, path[k] == "T") for k in range(len(path))]


def replace_at(tree: Tree, path: str, new: Tree) -> Tree:
    """A copy of ``tree`` with the node at ``path`` replaced by ``new``."""
    for k in reversed(range(len(path))):
        b = _branch_at(tree, path[:k])
        new = Branch(b.cond, new, b.else_) if path[k] == "T" else Branch(b.cond, b.then, new)
    return new


# ---- rebuilding --------------------------------------------------------------------------------


@backend("rebuild")
class Rebuild(Algebra[Expr, Cond, Tree]):
    """The identity fold: every node rebuilt from its rebuilt children. A transformation
    overrides the methods of the nodes it changes."""

    def dist(self, node: Dist) -> Expr:
        return node

    def goal(self, node: Goal) -> Expr:
        return node

    def param(self, node: Param) -> Expr:
        return node

    def const(self, node: Const) -> Expr:
        return node

    def named(self, node: Named, expr: Expr) -> Expr:
        return Named(node.name, expr)

    def minimum(self, node: Min, args: tuple[Expr, ...]) -> Expr:
        return Min(args)

    def add(self, node: Add, a: Expr, b: Expr) -> Expr:
        return Add(a, b)

    def sub(self, node: Sub, a: Expr, b: Expr) -> Expr:
        return Sub(a, b)

    def reading(self, node: Reading) -> Expr:
        return node

    def bearing(self, node: Bearing) -> Expr:
        return node

    def memory(self, node: Memory) -> Expr:
        return node

    def mul(self, node: Mul, a: Expr, b: Expr) -> Expr:
        return Mul(a, b)

    def div(self, node: Div, a: Expr, b: Expr) -> Expr:
        return Div(a, b)

    def neg(self, node: Neg, a: Expr) -> Expr:
        return Neg(a)

    def sqrt(self, node: Sqrt, a: Expr) -> Expr:
        return Sqrt(a)

    def abs(self, node: Abs, a: Expr) -> Expr:
        return Abs(a)

    def select(self, node: Select, cond: Cond, a: Expr, b: Expr) -> Expr:
        return Select(cond, a, b)

    def tan(self, node: Tan, a: Expr) -> Expr:
        return Tan(a)

    def cos(self, node: Cos, a: Expr) -> Expr:
        return Cos(a)

    def sin(self, node: Sin, a: Expr) -> Expr:
        return Sin(a)

    def atan2(self, node: Atan2, y: Expr, x: Expr) -> Expr:
        return Atan2(y, x)

    def cmp(self, node: Cmp, a: Expr, b: Expr) -> Cond:
        return Cmp(node.op, a, b)

    def and_(self, node: And, args: tuple[Cond, ...]) -> Cond:
        return And(args)

    def or_(self, node: Or, args: tuple[Cond, ...]) -> Cond:
        return Or(args)

    def not_(self, node: Not, arg: Cond) -> Cond:
        return Not(arg)

    def invalid(self, node: Invalid) -> Cond:
        return node

    def leaf(self, node: Leaf) -> Tree:
        return node

    def branch(self, node: Branch, cond: Cond, then: Tree, else_: Tree) -> Tree:
        return Branch(cond, then, else_)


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

#: Printed text of an expression and its binding: 0 an atom or call, 1 a product or negation, 2 a
#: sum or difference (parenthesised after "-" and inside products).
_Text = tuple[str, int]
_Lines = Callable[[str, int], list[tuple[str, str]]]


@final
@backend("pseudocode")
class _Printer(Algebra[_Text, str, _Lines]):
    """Pseudocode in the paper's symbols; a tree prints as (node path, line) pairs."""

    def dist(self, node: Dist) -> _Text:
        return f"D{node.index}", 0

    def goal(self, node: Goal) -> _Text:
        return "rho", 0

    def param(self, node: Param) -> _Text:
        return _PARAM_SYMBOLS.get(node.name, node.name), 0

    def const(self, node: Const) -> _Text:
        return repr(node.value), 0

    def named(self, node: Named, expr: _Text) -> _Text:
        return node.name, 0

    def minimum(self, node: Min, args: tuple[_Text, ...]) -> _Text:
        return "min(" + ", ".join(t for t, _ in args) + ")", 0

    def add(self, node: Add, a: _Text, b: _Text) -> _Text:
        return f"{a[0]} + {b[0]}", 2

    def sub(self, node: Sub, a: _Text, b: _Text) -> _Text:
        return f"{a[0]} - " + (f"({b[0]})" if b[1] == 2 else b[0]), 2

    def reading(self, node: Reading) -> _Text:
        return f"d{node.index}", 0

    def bearing(self, node: Bearing) -> _Text:
        return "xi", 0

    def memory(self, node: Memory) -> _Text:
        return node.name, 0

    def mul(self, node: Mul, a: _Text, b: _Text) -> _Text:
        return f"{_wrap(a, 2)} * {_wrap(b, 2)}", 1

    def div(self, node: Div, a: _Text, b: _Text) -> _Text:
        return f"{_wrap(a, 2)} / {_wrap(b, 1)}", 1

    def neg(self, node: Neg, a: _Text) -> _Text:
        return f"-{_wrap(a, 1)}", 1

    def sqrt(self, node: Sqrt, a: _Text) -> _Text:
        return f"sqrt({a[0]})", 0

    def abs(self, node: Abs, a: _Text) -> _Text:
        return f"|{a[0]}|", 0

    def select(self, node: Select, cond: str, a: _Text, b: _Text) -> _Text:
        return f"({cond} ? {a[0]} : {b[0]})", 0

    def tan(self, node: Tan, a: _Text) -> _Text:
        return f"tan({a[0]})", 0

    def cos(self, node: Cos, a: _Text) -> _Text:
        return f"cos({a[0]})", 0

    def sin(self, node: Sin, a: _Text) -> _Text:
        return f"sin({a[0]})", 0

    def atan2(self, node: Atan2, y: _Text, x: _Text) -> _Text:
        return f"atan2({y[0]}, {x[0]})", 0

    def cmp(self, node: Cmp, a: _Text, b: _Text) -> str:
        return f"{a[0]} {node.op} {b[0]}"

    def and_(self, node: And, args: tuple[str, ...]) -> str:
        return " && ".join(f"({a})" for a in args)

    def or_(self, node: Or, args: tuple[str, ...]) -> str:
        return " || ".join(f"({a})" for a in args)

    def not_(self, node: Not, arg: str) -> str:
        return f"!({arg})"

    def invalid(self, node: Invalid) -> str:
        return f"invalid(d{node.index})"

    def leaf(self, node: Leaf) -> _Lines:
        return lambda path, depth: [(path, f"{'    ' * depth}state = {node.state.value};")]

    def branch(self, node: Branch, cond: str, then: _Lines, else_: _Lines) -> _Lines:
        def lines(path: str, depth: int) -> list[tuple[str, str]]:
            pad = "    " * depth
            return [
                (path, f"{pad}if ({cond}) {{"),
                *then(path + "T", depth + 1),
                (path + "E", f"{pad}}} else {{"),
                *else_(path + "E", depth + 1),
                (path, f"{pad}}}"),
            ]

        return lines


def _wrap(t: _Text, binding: int) -> str:
    """``t`` parenthesised when it binds as loosely as ``binding`` or looser."""
    return f"({t[0]})" if t[1] >= binding else t[0]


def expr_text(e: Expr) -> str:
    """Pseudocode for an expression, in the paper's symbols."""
    return Fold(_Printer()).expr(e)[0]


def cond_text(c: Cond) -> str:
    """Pseudocode for a condition."""
    return Fold(_Printer()).cond(c)


def pseudocode(tree: Tree) -> list[tuple[str, str]]:
    """The tree as if/else pseudocode: (path of the node the line belongs to, line text)."""
    return Fold(_Printer()).tree(tree)("", 0)
