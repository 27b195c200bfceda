"""Compile a rule tree to scalar Python source and to a batched numpy evaluator.

Both forms perform the same IEEE-754 double operations in the same order (Eq. 5 as
sqrt((d*d + k) + (2*d)*c) with per-sensor constants computed once, then the clip at R_th), so
they agree bit for bit, including exactly at every threshold.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from spec.derived import eq5_constants, param_values
from spec.params import Params
from spec.rules import (
    Add,
    And,
    Cmp,
    Cond,
    Const,
    Dist,
    Expr,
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
    _values: dict[str, float] = field(repr=False)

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
        return _BatchEval(self, d, rho_arr).run()

    def batch_states(self, d: ArrayLike, rho: ArrayLike = math.inf) -> NDArray[np.int8]:
        """State code for every row (see ``State.from_code``)."""
        return self.leaf_codes[self.batch(d, rho)]


# ---- scalar code generation ----------------------------------------------------------------------


class _ScalarGen:
    def __init__(self, tree: Tree, params: Params, values: dict[str, float]) -> None:
        self.params = params
        self.values = values
        self.leaf_index = {path: i for i, (path, _) in enumerate(leaves(tree))}
        self.named: dict[Named, str] = {}
        self.named_lines: list[str] = []
        self.tree = tree

    def expr(self, e: Expr) -> str:
        match e:
            case Dist(i):
                return f"D{i}"
            case Goal():
                return "rho"
            case Param(name):
                return repr(self.values[name])
            case Const(v):
                return repr(float(v))
            case Named():
                if e not in self.named:
                    var = f"_n{len(self.named)}"
                    body = self.expr(e.expr)
                    self.named[e] = var
                    self.named_lines.append(f"    {var} = {body}")
                return self.named[e]
            case Min(args):
                return "min(" + ", ".join(self.expr(a) for a in args) + ")"
            case Add(a, b):
                return f"({self.expr(a)} + {self.expr(b)})"
            case Sub(a, b):
                return f"({self.expr(a)} - {self.expr(b)})"
        raise AssertionError(e)

    def cond(self, c: Cond) -> str:
        match c:
            case Cmp(op, a, b):
                return f"({self.expr(a)} {op} {self.expr(b)})"
            case And(args):
                return "(" + " and ".join(self.cond(a) for a in args) + ")"
            case Or(args):
                return "(" + " or ".join(self.cond(a) for a in args) + ")"
            case Not(arg):
                return f"(not {self.cond(arg)})"
            case Invalid(i):
                return f"(not (0.0 <= d{i} < _INF))"
        raise AssertionError(c)

    def body(self, node: Tree, path: str, depth: int) -> list[str]:
        pad = "    " * depth
        if isinstance(node, Leaf):
            return [f"{pad}return {self.leaf_index[path]}  # {path or 'root'}: {node.state.value}"]
        lines = [f"{pad}if {self.cond(node.cond)}:"]
        lines += self.body(node.then, path + "T", depth + 1)
        lines += self.body(node.else_, path + "E", depth)
        return lines

    def source(self) -> str:
        n = len(self.params.sensors)
        k, c = eq5_constants(self.params)
        rth = repr(self.params.threshold_m)
        code = self.body(self.tree, "", 1)
        head = ["def decide(d, rho):", "    " + ", ".join(f"d{i}" for i in range(n)) + (", = d" if n == 1 else " = d")]
        head += [f"    D{i} = min(_sqrt(d{i} * d{i} + {k[i]!r} + 2.0 * d{i} * {c[i]!r}), {rth})" for i in range(n)]
        return "\n".join(head + self.named_lines + code) + "\n"


# ---- batched evaluation --------------------------------------------------------------------------


class _BatchEval:
    def __init__(self, compiled: CompiledTree, d: NDArray[np.float64], rho: NDArray[np.float64]) -> None:
        self.c = compiled
        self.d = d
        self.rho = rho
        k, cc = (np.array(v) for v in eq5_constants(compiled.params))
        with np.errstate(invalid="ignore", over="ignore"):  # huge or non-finite readings are guarded
            self.D = np.minimum(np.sqrt(d * d + k + 2.0 * d * cc), compiled.params.threshold_m)
        self.cache: dict[object, NDArray] = {}
        self.leaf_index = {p: i for i, p in enumerate(compiled.leaf_paths)}

    def expr(self, e: Expr) -> NDArray[np.float64]:
        match e:
            case Dist(i):
                return self.D[:, i]
            case Goal():
                return self.rho
            case Param(name):
                return np.full(self.d.shape[0], self.c._values[name])
            case Const(v):
                return np.full(self.d.shape[0], float(v))
            case Named():
                if e not in self.cache:
                    self.cache[e] = self.expr(e.expr)
                return self.cache[e]
            case Min(args):
                out = self.expr(args[0])
                for a in args[1:]:
                    out = np.minimum(out, self.expr(a))
                return out
            case Add(a, b):
                return self.expr(a) + self.expr(b)
            case Sub(a, b):
                return self.expr(a) - self.expr(b)
        raise AssertionError(e)

    def cond(self, c: Cond) -> NDArray[np.bool_]:
        match c:
            case Cmp(op, a, b):
                x, y = self.expr(a), self.expr(b)
                with np.errstate(invalid="ignore"):
                    return {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal}[op](x, y)
            case And(args):
                return np.logical_and.reduce([self.cond(a) for a in args])
            case Or(args):
                return np.logical_or.reduce([self.cond(a) for a in args])
            case Not(arg):
                return ~self.cond(arg)
            case Invalid(i):
                col = self.d[:, i]
                return ~((col >= 0.0) & (col < np.inf))
        raise AssertionError(c)

    def run(self) -> NDArray[np.int32]:
        out = np.full(self.d.shape[0], -1, dtype=np.int32)
        self._assign(self.c.tree, "", np.ones(self.d.shape[0], dtype=bool), out)
        assert (out >= 0).all()
        return out

    def _assign(self, node: Tree, path: str, mask: NDArray[np.bool_], out: NDArray[np.int32]) -> None:
        if not mask.any():
            return
        if isinstance(node, Leaf):
            out[mask] = self.leaf_index[path]
            return
        c = self.cond(node.cond)
        self._assign(node.then, path + "T", mask & c, out)
        self._assign(node.else_, path + "E", mask & ~c, out)


def compile_tree(tree: Tree, params: Params) -> CompiledTree:
    """Compile ``tree`` at ``params`` to scalar Python source and a batched evaluator."""
    values = param_values(params)
    gen = _ScalarGen(tree, params, values)
    src = gen.source()
    namespace: dict[str, object] = {"_sqrt": _safe_sqrt, "_INF": math.inf}
    exec(compile(src, "<navproof-supervisor>", "exec"), namespace)
    lv = leaves(tree)
    return CompiledTree(
        tree=tree,
        params=params,
        leaf_paths=tuple(p for p, _ in lv),
        leaf_states=tuple(n.state for _, n in lv),
        source=src,
        scalar=namespace["decide"],
        _values=values,
    )  # type: ignore[arg-type]
