"""Compile a rule tree to scalar Python source and to a batched numpy evaluator.

Both forms perform the same IEEE-754 double operations in the same order (Eq. 5 as
sqrt((d*d + k) + (2*d)*c) with per-sensor constants computed once, then the clip at R_th), so
they agree bit for bit, including exactly at every threshold.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from nav_impl.geometry import eq5_constants
from nav_impl.regions import param_values
from spec.params import Params
from spec.rules import (
    Add,
    Algebra,
    And,
    Branch,
    Cmp,
    Const,
    Dist,
    Fold,
    Goal,
    Invalid,
    Leaf,
    Min,
    Named,
    Not,
    Or,
    Param,
    State,
    Sub,
    Tree,
    backend,
    leaves,
)


def _safe_sqrt(x: float) -> float:
    """math.sqrt that answers NaN (as numpy does) instead of raising on a negative radicand."""
    return math.sqrt(x) if x >= 0.0 else math.nan


@dataclass(frozen=True)
class CompiledTree:
    """A rule tree compiled for one parameter set: scalar and batched forms of the same rules."""

    tree: Tree
    params: Params
    leaf_paths: tuple[str, ...]
    leaf_states: tuple[State, ...]
    source: str
    scalar: Callable[[Sequence[float], float], int] = field(repr=False)
    batched: _BatchTree = field(repr=False)

    @property
    def leaf_codes(self) -> NDArray[np.int8]:
        """State code of each leaf index, for vectorised lookup."""
        return np.array([s.code for s in self.leaf_states], dtype=np.int8)

    def state(self, d: Sequence[float], rho: float = math.inf) -> State:
        """The state the tree picks for one raw reading vector and goal distance."""
        return self.leaf_states[self.scalar(d, rho)]

    def batch(self, d: ArrayLike, rho: ArrayLike = math.inf) -> NDArray[np.int32]:
        """Leaf index for every row of raw readings d[B, N] (rho broadcasts to [B])."""
        d = np.asarray(d, dtype=float)
        assert d.ndim == 2 and d.shape[1] == len(self.params.sensors), d.shape
        rho_arr = np.broadcast_to(np.asarray(rho, dtype=float), d.shape[:1])
        k, c = (np.array(v) for v in eq5_constants(self.params))
        with np.errstate(invalid="ignore", over="ignore"):  # huge or non-finite readings are guarded
            D = np.minimum(np.sqrt(d * d + k + 2.0 * d * c), self.params.threshold_m)
        out = np.full(d.shape[0], -1, dtype=np.int32)
        self.batched(_Batch(d, D, rho_arr), "", np.ones(d.shape[0], dtype=bool), out)
        assert (out >= 0).all()
        return out

    def batch_states(self, d: ArrayLike, rho: ArrayLike = math.inf) -> NDArray[np.int8]:
        """State code for every row (see ``State.from_code``)."""
        return self.leaf_codes[self.batch(d, rho)]


# ---- scalar code generation ----------------------------------------------------------------------

#: A tree's scalar code at a (path, indentation depth).
_Code = Callable[[str, int], list[str]]


@final
@backend("scalar-python")
class _ScalarGen(Algebra[str, str, _Code]):
    """Python source of one decide(d, rho) function: each Named quantity is one local variable,
    each branch an ``if`` that returns its leaf's index."""

    def __init__(self, values: dict[str, float], leaf_index: dict[str, int]) -> None:
        self.values = values
        self.leaf_index = leaf_index
        self.named_lines: list[str] = []

    def dist(self, node: Dist) -> str:
        return f"D{node.index}"

    def goal(self, node: Goal) -> str:
        return "rho"

    def param(self, node: Param) -> str:
        return repr(self.values[node.name])

    def const(self, node: Const) -> str:
        return repr(float(node.value))

    def named(self, node: Named, expr: str) -> str:
        var = f"_n{len(self.named_lines)}"
        self.named_lines.append(f"    {var} = {expr}")
        return var

    def minimum(self, node: Min, args: tuple[str, ...]) -> str:
        return "min(" + ", ".join(args) + ")"

    def add(self, node: Add, a: str, b: str) -> str:
        return f"({a} + {b})"

    def sub(self, node: Sub, a: str, b: str) -> str:
        return f"({a} - {b})"

    def cmp(self, node: Cmp, a: str, b: str) -> str:
        return f"({a} {node.op} {b})"

    def and_(self, node: And, args: tuple[str, ...]) -> str:
        return "(" + " and ".join(args) + ")"

    def or_(self, node: Or, args: tuple[str, ...]) -> str:
        return "(" + " or ".join(args) + ")"

    def not_(self, node: Not, arg: str) -> str:
        return f"(not {arg})"

    def invalid(self, node: Invalid) -> str:
        return f"(not (0.0 <= d{node.index} < _INF))"

    def leaf(self, node: Leaf) -> _Code:
        return lambda path, depth: [f"{'    ' * depth}return {self.leaf_index[path]}  # {path or 'root'}: {node.state.value}"]

    def branch(self, node: Branch, cond: str, then: _Code, else_: _Code) -> _Code:
        # No ``else``: the then-block returns.
        return lambda path, depth: [f"{'    ' * depth}if {cond}:", *then(path + "T", depth + 1), *else_(path + "E", depth)]


def _source(tree: Tree, params: Params, values: dict[str, float], leaf_index: dict[str, int]) -> str:
    gen = _ScalarGen(values, leaf_index)
    code = Fold(gen).tree(tree)("", 1)
    n = len(params.sensors)
    k, c = eq5_constants(params)
    rth = repr(params.threshold_m)
    head = ["def decide(d, rho):", "    " + ", ".join(f"d{i}" for i in range(n)) + (", = d" if n == 1 else " = d")]
    head += [f"    D{i} = min(_sqrt(d{i} * d{i} + {k[i]!r} + 2.0 * d{i} * {c[i]!r}), {rth})" for i in range(n)]
    return "\n".join(head + gen.named_lines + code) + "\n"


# ---- batched evaluation --------------------------------------------------------------------------


@dataclass
class _Batch:
    """One batch being evaluated: raw readings d[B, N], clipped distances D[B, N], rho[B], and
    the values of Named quantities computed so far."""

    d: NDArray[np.float64]
    D: NDArray[np.float64]
    rho: NDArray[np.float64]
    named: dict[Named, NDArray[Any]] = field(default_factory=dict)


_Column = Callable[[_Batch], NDArray[Any]]
#: A tree's evaluation: write the leaf index of every row selected by ``mask`` into ``out``.
_BatchTree = Callable[[_Batch, str, NDArray[np.bool_], NDArray[np.int32]], None]

_NP_CMP = {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal}


@final
@backend("numpy")
class _BatchGen(Algebra[_Column, _Column, _BatchTree]):
    """Batched numpy evaluation, built once per compiled tree: expressions and conditions are
    functions of a batch, a tree assigns leaf indices row-wise under masks (empty masks stop)."""

    def __init__(self, values: dict[str, float], leaf_index: dict[str, int]) -> None:
        self.values = values
        self.leaf_index = leaf_index

    def dist(self, node: Dist) -> _Column:
        return lambda b: b.D[:, node.index]

    def goal(self, node: Goal) -> _Column:
        return lambda b: b.rho

    def param(self, node: Param) -> _Column:
        value = self.values[node.name]
        return lambda b: np.full(b.d.shape[0], value)

    def const(self, node: Const) -> _Column:
        value = float(node.value)
        return lambda b: np.full(b.d.shape[0], value)

    def named(self, node: Named, expr: _Column) -> _Column:
        def column(b: _Batch) -> NDArray[Any]:
            if node not in b.named:
                b.named[node] = expr(b)
            return b.named[node]

        return column

    def minimum(self, node: Min, args: tuple[_Column, ...]) -> _Column:
        def column(b: _Batch) -> NDArray[Any]:
            out = args[0](b)
            for a in args[1:]:
                out = np.minimum(out, a(b))
            return out

        return column

    def add(self, node: Add, a: _Column, b: _Column) -> _Column:
        return lambda x: a(x) + b(x)

    def sub(self, node: Sub, a: _Column, b: _Column) -> _Column:
        return lambda x: a(x) - b(x)

    def cmp(self, node: Cmp, a: _Column, b: _Column) -> _Column:
        op = _NP_CMP[node.op]

        def column(x: _Batch) -> NDArray[Any]:
            with np.errstate(invalid="ignore"):
                return np.asarray(op(a(x), b(x)))

        return column

    def and_(self, node: And, args: tuple[_Column, ...]) -> _Column:
        return lambda x: np.logical_and.reduce([a(x) for a in args])

    def or_(self, node: Or, args: tuple[_Column, ...]) -> _Column:
        return lambda x: np.logical_or.reduce([a(x) for a in args])

    def not_(self, node: Not, arg: _Column) -> _Column:
        return lambda x: ~arg(x)

    def invalid(self, node: Invalid) -> _Column:
        def column(x: _Batch) -> NDArray[Any]:
            col = x.d[:, node.index]
            return ~((col >= 0.0) & (col < np.inf))

        return column

    def leaf(self, node: Leaf) -> _BatchTree:
        def assign(x: _Batch, path: str, mask: NDArray[np.bool_], out: NDArray[np.int32]) -> None:
            out[mask] = self.leaf_index[path]

        return assign

    def branch(self, node: Branch, cond: _Column, then: _BatchTree, else_: _BatchTree) -> _BatchTree:
        def assign(x: _Batch, path: str, mask: NDArray[np.bool_], out: NDArray[np.int32]) -> None:
            if not mask.any():
                return
            c = cond(x)
            then(x, path + "T", mask & c, out)
            else_(x, path + "E", mask & ~c, out)

        return assign


def compile_tree(tree: Tree, params: Params) -> CompiledTree:
    """Compile ``tree`` at ``params`` to scalar Python source and a batched evaluator."""
    values = param_values(params)
    lv = leaves(tree)
    leaf_index = {path: i for i, (path, _) in enumerate(lv)}
    src = _source(tree, params, values, leaf_index)
    namespace: dict[str, Any] = {"_sqrt": _safe_sqrt, "_INF": math.inf}
    exec(compile(src, "<navproof-supervisor>", "exec"), namespace)
    return CompiledTree(
        tree=tree,
        params=params,
        leaf_paths=tuple(p for p, _ in lv),
        leaf_states=tuple(n.state for _, n in lv),
        source=src,
        scalar=namespace["decide"],
        batched=Fold(_BatchGen(values, leaf_index)).tree(tree),
    )
