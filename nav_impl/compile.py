"""Compile the rule language to scalar Python source and to a batched numpy evaluator.

Both forms perform the same IEEE-754 double operations in the same order, starting from the raw
readings (Eq. 5 as sqrt((d*d + k) + (2*d)*c), then the clip at R_th, as ``spec.pipeline``
defines it), so the tree's decision agrees bit for bit, including exactly at every threshold.
The trigonometric functions of the velocity laws are the platform's: ``math`` in the scalar form,
numpy's (possibly SIMD) kernels in the batched form, which may differ in the last bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, cast, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from nav_impl.ops import NUMPY, Ops
from spec.derived import param_values
from spec.params import Params
from spec.pipeline import Pipeline, eq5_distance
from spec.rules import (
    Abs,
    Add,
    Algebra,
    And,
    Atan2,
    Bearing,
    Branch,
    Cmp,
    Const,
    Cos,
    Dist,
    Div,
    Expr,
    Fold,
    Goal,
    Invalid,
    Leaf,
    Memory,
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
    backend,
    leaves,
)

# ---- IEEE helpers of the scalar form: what numpy answers where ``math`` raises ------------------


def _safe_sqrt(x: float) -> float:
    """math.sqrt that answers NaN (as numpy does) instead of raising on a negative radicand."""
    return math.sqrt(x) if x >= 0.0 else math.nan


def _div(a: float, b: float) -> float:
    """IEEE a / b: +-inf for a nonzero a over zero, NaN for 0/0 and NaN operands."""
    if b != 0.0:
        return a / b
    if a == 0.0 or a != a:
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


def _finite_only(f: Callable[[float], float]) -> Callable[[float], float]:
    def g(x: float) -> float:
        return f(x) if math.isfinite(x) else math.nan

    return g


#: The names the generated scalar source calls (read-only: the translation validation models each).
SCALAR_NAMESPACE: Mapping[str, Any] = MappingProxyType(
    {
        "_sqrt": _safe_sqrt,
        "_div": _div,
        "_tan": _finite_only(math.tan),
        "_cos": _finite_only(math.cos),
        "_sin": _finite_only(math.sin),
        "_atan2": math.atan2,
        "_INF": math.inf,
    }
)


@dataclass(frozen=True)
class CompiledTree:
    """A rule tree compiled for one parameter set: scalar and batched forms of the same rules."""

    tree: Tree
    params: Params
    leaf_paths: tuple[str, ...]
    leaf_states: tuple[State, ...]
    source: str
    scalar: Callable[..., int] = field(repr=False)  # (d, rho) or, for a stateful tree, (d, rho, m)
    batched: _BatchTree = field(repr=False)

    @property
    def leaf_codes(self) -> NDArray[np.int8]:
        """State code of each leaf index, for vectorised lookup."""
        return np.array([s.code for s in self.leaf_states], dtype=np.int8)

    def state(self, d: Sequence[float], rho: float = math.inf, memory: Sequence[float] | None = None) -> State:
        """The state the tree picks for one raw reading vector and goal distance (and, for a
        stateful tree, what it remembers; its initial memory when None)."""
        return self.leaf_states[self.scalar(d, rho) if memory is None else self.scalar(d, rho, tuple(memory))]

    def batch(self, d: ArrayLike, rho: ArrayLike = math.inf, memory: ArrayLike | None = None) -> NDArray[np.int32]:
        """Leaf index for every row of raw readings d[B, N] (rho broadcasts to [B], memory to [B, M])."""
        with np.errstate(all="ignore"):
            return _leaves(self.batched, make_batch(d, rho, 0.0, len(self.params.sensors), m=memory))

    def batch_states(self, d: ArrayLike, rho: ArrayLike = math.inf, memory: ArrayLike | None = None) -> NDArray[np.int8]:
        """State code for every row (see ``State.from_code``)."""
        return self.leaf_codes[self.batch(d, rho, memory)]


# ---- scalar code generation ----------------------------------------------------------------------

#: A tree's scalar code at a (path, indentation depth).
_Code = Callable[[str, int], list[str]]
#: The return statement of a leaf, from its index and state.
_Return = Callable[[int, State], str]


@final
@backend("scalar-python")
class _ScalarGen(Algebra[str, str, _Code]):
    """Python source of one function: each Named quantity is one local variable, each branch an
    ``if`` whose block returns; a Select is Python's conditional expression (only the chosen side
    is evaluated)."""

    def __init__(self, values: dict[str, float], leaf_index: dict[str, int], ret: _Return) -> None:
        self.values = values
        self.leaf_index = leaf_index
        self.ret = ret
        self.named_lines: list[str] = []
        self.memory_nodes: dict[int, Memory] = {}  # every Memory node folded, by slot

    def dist(self, node: Dist) -> str:
        return f"D{node.index}"

    def goal(self, node: Goal) -> str:
        return "rho"

    def param(self, node: Param) -> str:
        return repr(self.values[node.name])

    def const(self, node: Const) -> str:
        return repr(float(node.value)) if math.isfinite(node.value) else f"float({str(float(node.value))!r})"

    def named(self, node: Named, expr: str) -> str:
        var = f"_n{len(self.named_lines)}"
        self.named_lines.append(f"    {var} = {expr}")
        return var

    def minimum(self, node: Min, args: tuple[str, ...]) -> str:
        # Python's min of one argument iterates it: a one-sensor region is that sensor's value.
        return args[0] if len(args) == 1 else "min(" + ", ".join(args) + ")"

    def add(self, node: Add, a: str, b: str) -> str:
        return f"({a} + {b})"

    def sub(self, node: Sub, a: str, b: str) -> str:
        return f"({a} - {b})"

    def reading(self, node: Reading) -> str:
        return f"d{node.index}"

    def bearing(self, node: Bearing) -> str:
        return "xi"

    def memory(self, node: Memory) -> str:
        assert self.memory_nodes.setdefault(node.index, node) == node, node  # one node per slot
        return f"m{node.index}"

    def mul(self, node: Mul, a: str, b: str) -> str:
        return f"({a} * {b})"

    def div(self, node: Div, a: str, b: str) -> str:
        return f"_div({a}, {b})"

    def neg(self, node: Neg, a: str) -> str:
        return f"(-{a})"

    def sqrt(self, node: Sqrt, a: str) -> str:
        return f"_sqrt({a})"

    def abs(self, node: Abs, a: str) -> str:
        return f"abs({a})"

    def select(self, node: Select, cond: str, a: str, b: str) -> str:
        return f"({a} if {cond} else {b})"

    def tan(self, node: Tan, a: str) -> str:
        return f"_tan({a})"

    def cos(self, node: Cos, a: str) -> str:
        return f"_cos({a})"

    def sin(self, node: Sin, a: str) -> str:
        return f"_sin({a})"

    def atan2(self, node: Atan2, y: str, x: str) -> str:
        return f"_atan2({y}, {x})"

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
        def code(path: str, depth: int) -> list[str]:
            i = self.leaf_index[path]
            return [f"{'    ' * depth}{self.ret(i, node.state)}  # {path or 'root'}: {node.state.value}"]

        return code

    def branch(self, node: Branch, cond: str, then: _Code, else_: _Code) -> _Code:
        # No ``else``: the then-block returns.
        return lambda path, depth: [f"{'    ' * depth}if {cond}:", *then(path + "T", depth + 1), *else_(path + "E", depth)]


def _function(
    name: str,
    args: str,
    params: Params,
    distances: Sequence[Expr],
    tree: Tree,
    ret: _Return,
    extra: Callable[[Fold[str, str, _Code]], list[str]] = lambda fold: [],
) -> str:
    """The source of ``def name(args)``: readings unpacked, D_i by its definition (Eq. 5), every
    Named quantity (those the ``extra`` lines use included), the ``extra`` lines, then the tree.
    A stateful tree's function takes its memory as one more argument ``m`` (the initial memory by
    default); a memoryless tree's source is what it always was."""
    values = param_values(params)
    gen = _ScalarGen(values, {path: i for i, (path, _) in enumerate(leaves(tree))}, ret)
    fold = Fold(gen)
    n = len(params.sensors)
    dist_lines = [f"    D{i} = {fold.expr(distances[i])}" for i in range(n)]
    code = fold.tree(tree)("", 1)
    more = extra(fold)
    mem = [gen.memory_nodes[i] for i in sorted(gen.memory_nodes)]
    assert [m.index for m in mem] == list(range(len(mem))), mem  # slots are numbered from 0
    if mem:
        args += ", m=(" + "".join(f"{m.initial!r}, " for m in mem) + ")"
    head = [f"def {name}({args}):", "    " + ", ".join(f"d{i}" for i in range(n)) + (", = d" if n == 1 else " = d")]
    head += [f"    m{m.index} = m[{m.index}]" for m in mem]
    return "\n".join(head + dist_lines + gen.named_lines + more + code) + "\n"


def _exec(src: str, name: str) -> Any:
    namespace = dict(SCALAR_NAMESPACE)
    exec(compile(src, "<navproof-supervisor>", "exec"), namespace)
    return namespace[name]


# ---- batched evaluation --------------------------------------------------------------------------


@dataclass
class Batch:
    """One batch being evaluated: raw readings d[B, N], rho[B], xi[B], the operators every
    closure calls (numpy, or a symbolic implementation), and the values of Named quantities and
    distances computed so far."""

    d: NDArray[np.float64]
    rho: NDArray[np.float64]
    xi: NDArray[np.float64]
    ops: Ops = NUMPY
    named: dict[object, NDArray[Any]] = field(default_factory=dict)
    m: Any = None  # memory [M] or [B, M], read through ``ops.memory``; None: every slot's initial value


def make_batch(d: ArrayLike, rho: ArrayLike, xi: ArrayLike, n: int, ops: Ops = NUMPY, m: Any = None) -> Batch:
    """A batch of ``n``-reading rows with the operators ``ops`` (which read the inputs and, for a
    stateful pipeline, the memory of every row)."""
    return Batch(*ops.inputs(d, rho, xi, n), ops=ops, m=m)


_Column = Callable[[Batch], NDArray[Any]]
#: A tree's evaluation: write the leaf index of every row selected by ``mask`` into ``out``.
_BatchTree = Callable[[Batch, str, NDArray[np.bool_], NDArray[np.int32]], None]

_CMP = {"<": "less", "<=": "less_equal", ">": "greater", ">=": "greater_equal"}


def _leaves(tree: _BatchTree, b: Batch) -> NDArray[np.int32]:
    ops = b.ops
    out = ops.index_column(b.d, -1)
    tree(b, "", ops.every_row(b.d), out)
    assert ops.assigned(out)
    return out


@final
@backend("numpy")
class _BatchGen(Algebra[_Column, _Column, _BatchTree]):
    """Batched numpy evaluation, built once per compiled form: expressions and conditions are
    functions of a batch, a tree assigns leaf indices row-wise under masks (empty masks stop)."""

    def __init__(self, values: dict[str, float], leaf_index: dict[str, int], distances: tuple[_Column, ...]) -> None:
        self.values = values
        self.leaf_index = leaf_index
        self.distances = distances
        self.named_nodes: dict[str, Named] = {}  # every Named quantity folded, by name (for ``probe``)

    def dist(self, node: Dist) -> _Column:
        return self.distances[node.index]

    def goal(self, node: Goal) -> _Column:
        return lambda b: b.rho

    def param(self, node: Param) -> _Column:
        value = self.values[node.name]
        return lambda b: b.ops.full(b.d, value)

    def const(self, node: Const) -> _Column:
        value = float(node.value)
        return lambda b: b.ops.full(b.d, value)

    def named(self, node: Named, expr: _Column) -> _Column:
        assert self.named_nodes.setdefault(node.name, node) == node, node.name  # names are unique
        return _cached(node, expr)

    def minimum(self, node: Min, args: tuple[_Column, ...]) -> _Column:
        def column(b: Batch) -> NDArray[Any]:
            out = args[0](b)
            for a in args[1:]:
                out = b.ops.minimum(out, a(b))
            return out

        return column

    def add(self, node: Add, a: _Column, b: _Column) -> _Column:
        return lambda x: x.ops.add(a(x), b(x))

    def sub(self, node: Sub, a: _Column, b: _Column) -> _Column:
        return lambda x: x.ops.subtract(a(x), b(x))

    def reading(self, node: Reading) -> _Column:
        return lambda b: b.ops.column(b.d, node.index)

    def bearing(self, node: Bearing) -> _Column:
        return lambda b: b.xi

    def memory(self, node: Memory) -> _Column:
        def column(b: Batch) -> NDArray[Any]:
            if b.m is None:
                return b.ops.full(b.d, node.initial)
            return b.ops.memory(b.d, b.m, node.index)

        return column

    def mul(self, node: Mul, a: _Column, b: _Column) -> _Column:
        return lambda x: x.ops.multiply(a(x), b(x))

    def div(self, node: Div, a: _Column, b: _Column) -> _Column:
        return lambda x: x.ops.divide(a(x), b(x))

    def neg(self, node: Neg, a: _Column) -> _Column:
        return lambda x: x.ops.negative(a(x))

    def sqrt(self, node: Sqrt, a: _Column) -> _Column:
        return lambda x: x.ops.sqrt(a(x))

    def abs(self, node: Abs, a: _Column) -> _Column:
        return lambda x: x.ops.abs(a(x))

    def select(self, node: Select, cond: _Column, a: _Column, b: _Column) -> _Column:
        return lambda x: x.ops.where(cond(x), a(x), b(x))

    def tan(self, node: Tan, a: _Column) -> _Column:
        return lambda x: x.ops.tan(a(x))

    def cos(self, node: Cos, a: _Column) -> _Column:
        return lambda x: x.ops.cos(a(x))

    def sin(self, node: Sin, a: _Column) -> _Column:
        return lambda x: x.ops.sin(a(x))

    def atan2(self, node: Atan2, y: _Column, x: _Column) -> _Column:
        return lambda b: b.ops.arctan2(y(b), x(b))

    def cmp(self, node: Cmp, a: _Column, b: _Column) -> _Column:
        op = _CMP[node.op]
        return lambda x: getattr(x.ops, op)(a(x), b(x))

    def and_(self, node: And, args: tuple[_Column, ...]) -> _Column:
        return lambda x: x.ops.all_of([a(x) for a in args])

    def or_(self, node: Or, args: tuple[_Column, ...]) -> _Column:
        return lambda x: x.ops.any_of([a(x) for a in args])

    def not_(self, node: Not, arg: _Column) -> _Column:
        return lambda x: x.ops.invert(arg(x))

    def invalid(self, node: Invalid) -> _Column:
        def column(x: Batch) -> NDArray[Any]:
            ops = x.ops
            col = ops.column(x.d, node.index)
            return ops.invert(ops.both(ops.greater_equal(col, 0.0), ops.less(col, np.inf)))

        return column

    def leaf(self, node: Leaf) -> _BatchTree:
        def assign(x: Batch, path: str, mask: NDArray[np.bool_], out: NDArray[np.int32]) -> None:
            x.ops.put(out, mask, self.leaf_index[path])

        return assign

    def branch(self, node: Branch, cond: _Column, then: _BatchTree, else_: _BatchTree) -> _BatchTree:
        def assign(x: Batch, path: str, mask: NDArray[np.bool_], out: NDArray[np.int32]) -> None:
            ops = x.ops
            if not ops.any(mask):
                return
            c = cond(x)
            then(x, path + "T", ops.both(mask, c), out)
            else_(x, path + "E", ops.both(mask, ops.invert(c)), out)

        return assign


def _cached(key: object, column: _Column) -> _Column:
    """``column`` computed once per batch."""

    def get(b: Batch) -> NDArray[Any]:
        if key not in b.named:
            b.named[key] = column(b)
        return b.named[key]

    return get


def _batch_fold(params: Params, definitions: Sequence[Expr], tree: Tree) -> Fold[_Column, _Column, _BatchTree]:
    """The numpy fold for ``tree``'s leaves, with Dist(i) evaluated by its definition (Eq. 5),
    once per batch."""
    values = param_values(params)
    raw = Fold(_BatchGen(values, {}, ()))  # Eq. 5 over readings needs no tree
    distances = tuple(_cached(("D", i), raw.expr(e)) for i, e in enumerate(definitions))
    return Fold(_BatchGen(values, {path: i for i, (path, _) in enumerate(leaves(tree))}, distances))


def compile_tree(tree: Tree, params: Params) -> CompiledTree:
    """Compile ``tree`` at ``params`` to scalar Python source and a batched evaluator."""
    lv = leaves(tree)
    definitions = tuple(eq5_distance(params, i) for i in range(len(params.sensors)))
    src = _function("decide", "d, rho", params, definitions, tree, lambda i, s: f"return {i}")
    fold = _batch_fold(params, definitions, tree)
    return CompiledTree(
        tree=tree,
        params=params,
        leaf_paths=tuple(p for p, _ in lv),
        leaf_states=tuple(n.state for _, n in lv),
        source=src,
        scalar=_exec(src, "decide"),
        batched=fold.tree(tree),
    )


# ---- the whole pipeline ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Run:
    """One decision of the compiled pipeline: leaf index, invalid flags, reported quantities, (v,
    omega), and what a stateful pipeline remembers for the next decision."""

    leaf: int
    invalid: tuple[bool, ...]
    reported: tuple[float, ...]
    v_mps: float
    omega_radps: float
    memory: tuple[float, ...] = ()


@dataclass(frozen=True)
class BatchRun:
    """Decisions of the compiled pipeline for a batch: leaf[B], invalid[B, N], reported[B, K], v[B],
    omega[B], and the next memory[B, M] of a stateful pipeline (None for a memoryless one)."""

    leaf: NDArray[np.int32]
    invalid: NDArray[np.bool_]
    reported: NDArray[np.float64]
    v_mps: NDArray[np.float64]
    omega_radps: NDArray[np.float64]
    memory: NDArray[np.float64] | None = None


@dataclass(frozen=True)
class Probe:
    """Stage values of the batched evaluator for a batch: every Named quantity and D_i (``"D0"``,
    ...) by name, the reported quantities [B, K] and each state's command (v[B], omega[B]),
    whatever state the tree picks."""

    values: Mapping[str, NDArray[Any]]
    reported: NDArray[np.float64]
    commands: Mapping[State, tuple[NDArray[np.float64], NDArray[np.float64]]]


@dataclass(frozen=True)
class CompiledPipeline:
    """A pipeline compiled for one parameter set: the tree, and scalar and batched forms of the
    whole decision from raw readings, rho and xi (and, for a stateful pipeline, its memory).
    ``glue`` is the source the compiled loop calls around ``run``: ``initial_memory()`` and
    ``decide(d, rho, xi, mem)``, which decides and writes the next memory into ``mem``."""

    pipeline: Pipeline
    tree: CompiledTree
    source: str
    glue: str
    scalar: Callable[..., tuple[int, tuple[bool, ...], tuple[float, ...], tuple[float, ...]]] = field(repr=False)
    _invalid: tuple[_Column, ...] = field(repr=False)
    _reported: tuple[_Column, ...] = field(repr=False)
    _commands: tuple[tuple[_Column, _Column], ...] = field(repr=False)
    _memory: tuple[tuple[_Column, ...], ...] = field(repr=False)
    _named: Mapping[str, Named] = field(repr=False)
    _distances: tuple[_Column, ...] = field(repr=False)

    def distance(self, d: ArrayLike, i: int) -> NDArray[np.float64]:
        """D_i of Eq. 5 with its clip for raw readings d[B, N]: the evaluator's own column, and
        nothing downstream of it (what the z3 doubles encoding inverts reading by reading)."""
        with np.errstate(all="ignore"):
            b = make_batch(d, math.inf, 0.0, len(self.tree.params.sensors))
            return np.broadcast_to(self._distances[i](b), b.d.shape[:1])

    @property
    def initial_memory(self) -> tuple[float, ...]:
        """What a stateful pipeline remembers before its first decision (empty when memoryless)."""
        return tuple(slot.node.initial for slot in self.pipeline.memory)

    def run(self, d: Sequence[float], rho: float = math.inf, xi: float = 0.0, memory: Sequence[float] | None = None) -> Run:
        """The decision for one raw reading vector, goal distance and goal bearing, from
        ``memory`` (the initial memory when None)."""
        if memory is None or not self.pipeline.memory:
            leaf, invalid, reported, cmd = self.scalar(d, rho, xi)
        else:
            leaf, invalid, reported, cmd = self.scalar(d, rho, xi, tuple(memory))
        return Run(leaf, invalid, reported, cmd[0], cmd[1], tuple(cmd[2:]))

    def batch(self, d: ArrayLike, rho: ArrayLike = math.inf, xi: ArrayLike = 0.0, memory: ArrayLike | None = None) -> BatchRun:
        """The decisions for raw readings d[B, N] (rho and xi broadcast to [B], memory to [B, M])."""
        with np.errstate(all="ignore"):
            return self.evaluate(make_batch(d, rho, xi, len(self.tree.params.sensors), m=memory))

    def evaluate(self, b: Batch) -> BatchRun:
        """The decisions for a batch, every operation through the batch's operators (numpy's, or
        a symbolic implementation of them: what the translation validation runs)."""
        ops = b.ops
        leaf = _leaves(self.tree.batched, b)
        codes = ops.take(self.tree.leaf_codes, leaf)
        v, w = ops.zeros(b.d), ops.zeros(b.d)
        mem = [ops.zeros(b.d) for _ in self.pipeline.memory]
        for code, (cv, cw) in enumerate(self._commands):
            rows = ops.equal(codes, code)
            if ops.any(rows):
                ops.put_rows(v, rows, cv(b))
                ops.put_rows(w, rows, cw(b))
                for col, nxt in zip(mem, self._memory[code]):
                    ops.put_rows(col, rows, nxt(b))
        invalid = ops.stack([col(b) for col in self._invalid], leaf)
        reported = ops.stack([col(b) for col in self._reported], leaf)
        return BatchRun(leaf, invalid, reported, v, w, ops.stack(mem, leaf) if mem else None)

    def probe(
        self, d: ArrayLike, rho: ArrayLike = math.inf, xi: ArrayLike = 0.0, given: Mapping[str, ArrayLike] | None = None
    ) -> Probe:
        """Run the batched evaluator on raw readings d[B, N] with the quantities named in ``given``
        (Named quantities such as ``"x_k[Forward]"``, or ``"D0"``, ...) fixed to the given values, so
        that one stage of the decision runs on inputs of the caller's choosing through the
        evaluator's own code for everything downstream (what the IMPL-* checks sample)."""
        with np.errstate(all="ignore"):
            return self._probe(make_batch(d, rho, xi, len(self.tree.params.sensors)), given or {})

    def _probe(self, b: Batch, given: Mapping[str, ArrayLike]) -> Probe:
        n = len(self.tree.params.sensors)
        rows = b.d.shape[:1]
        for name, value in given.items():
            key: object = ("D", int(name[1:])) if name in {f"D{i}" for i in range(n)} else self._named[name]
            b.named[key] = np.broadcast_to(np.asarray(value, dtype=float), rows)
        reported = np.stack([np.broadcast_to(col(b), rows) for col in self._reported], axis=1)
        commands = {s: (np.broadcast_to(cv(b), rows), np.broadcast_to(cw(b), rows)) for s, (cv, cw) in zip(State, self._commands)}
        # Every D_i and Named quantity the reported columns and commands use is now in the batch's
        # cache (those upstream of a given one were never computed, and are left out).
        values = {f"D{i}": b.named[("D", i)] for i in range(n) if ("D", i) in b.named}
        values |= {name: b.named[node] for name, node in self._named.items() if node in b.named}
        return Probe(values, reported, commands)


def compile_pipeline(pipeline: Pipeline, params: Params) -> CompiledPipeline:
    """Compile the whole decision at ``params``: one scalar function and one batched evaluator."""
    tree = compile_tree(pipeline.tree, params)

    def extra(fold: Fold[str, str, _Code]) -> list[str]:
        for slot in pipeline.memory:
            fold.expr(slot.node)  # every slot is an argument, read by the tree or not
        invalid = ", ".join(fold.cond(c) for c in pipeline.invalid)
        reported = ", ".join(fold.expr(e) for e in pipeline.reported)
        commands = ", ".join("(" + ", ".join(fold.expr(e) for e in (c.v, c.omega, *c.memory)) + ")" for c in pipeline.commands)
        return [f"    _inv = ({invalid},)", f"    _rep = ({reported},)", f"    _cmd = ({commands},)"]

    src = _function(
        "run",
        "d, rho, xi",
        params,
        pipeline.distances,
        pipeline.tree,
        lambda i, s: f"return {i}, _inv, _rep, _cmd[{s.code}]",
        extra,
    )
    fold = _batch_fold(params, pipeline.distances, pipeline.tree)
    commands = tuple((fold.expr(c.v), fold.expr(c.omega)) for c in pipeline.commands)
    return CompiledPipeline(
        pipeline=pipeline,
        tree=tree,
        source=src,
        glue=_glue(pipeline),
        scalar=_exec(src, "run"),
        _invalid=tuple(fold.cond(c) for c in pipeline.invalid),
        _reported=tuple(fold.expr(e) for e in pipeline.reported),
        _commands=commands,
        _memory=tuple(tuple(fold.expr(e) for e in c.memory) for c in pipeline.commands),
        _named=dict(cast(_BatchGen, fold.algebra).named_nodes),
        _distances=cast(_BatchGen, fold.algebra).distances,
    )


def _glue(pipeline: Pipeline) -> str:
    """``initial_memory()`` and ``decide(d, rho, xi, mem)`` around the generated ``run``: the
    compiled loop keeps the memory in an array and ``decide`` writes the next memory into it."""
    slots = pipeline.memory
    init = "np.array([" + ", ".join(repr(s.node.initial) for s in slots) + "])" if slots else "np.zeros(0)"
    args = "d, rho, xi, (" + "".join(f"mem[{i}], " for i in range(len(slots))) + ")" if slots else "d, rho, xi"
    lines = ["def initial_memory():", f"    return {init}", "", "", "def decide(d, rho, xi, mem):", f"    r = run({args})"]
    lines += [f"    mem[{i}] = r[3][{2 + i}]" for i in range(len(slots))]
    return "\n".join([*lines, "    return r", ""])


__all__ = [
    "SCALAR_NAMESPACE",
    "Batch",
    "BatchRun",
    "CompiledPipeline",
    "CompiledTree",
    "Probe",
    "compile_pipeline",
    "compile_tree",
    "make_batch",
]
