"""Symbolic execution of the generated scalar controller: its exact source text over z3 doubles.

The translation-validation obligation derives the scalar form's z3 terms from the code that runs,
never from the rule tree: this module walks the Python AST of ``CompiledPipeline.source`` (after
checking it compiles to the very code object that is exec'd) with Python's semantics on floats:
IEEE round-to-nearest ``+ - * /`` (``/`` raises ZeroDivisionError on a zero divisor), ``min``
keeping its first argument unless a later one is strictly smaller (``<``, false on NaN), chained
comparisons as short-circuit ``and``, ``not``/``and``/``or`` over bools, ``abs``, ``float('inf')``,
int constants (exact) and the namespace helpers of ``nav_impl.compile``, each by its proved model
(``HELPERS``). Any construct outside that subset is rejected with a one-line error: nothing is
silently skipped.
"""

from __future__ import annotations

import ast
import builtins
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache
from types import CodeType
from typing import Any

import z3

from nav_impl.compile import SCALAR_NAMESPACE
from proofs.smt.budget import Budget
from proofs.smt.doubles import F64, RNE, fp
from spec.errors import NavproofError

#: A value of the interpreted program: a double (z3 FP), a bool (z3 Bool), an int (a Python int,
#: or a z3 Int once paths merge), a str (only as float()'s argument), a tuple, or a callable name.
Value = Any


class UnsupportedCode(NavproofError, NotImplementedError):
    """The source uses a construct the symbolic interpreter does not model."""


class NotTheRunningCode(NavproofError, ValueError):
    """The source text does not compile to the function that is exec'd."""


def libm(name: str, arity: int) -> z3.FuncDeclRef:
    """The uninterpreted double function the pipeline model calls ``name`` (``proofs.smt.doubles``)."""
    return z3.Function(f"fp_{name}", *[F64] * (arity + 1))


def _finite(x: z3.FPRef) -> z3.BoolRef:
    return z3.Not(z3.Or(z3.fpIsInf(x), z3.fpIsNaN(x)))


def libm_hypothesis(term: z3.FuncDeclRef, arg: z3.FPRef) -> z3.BoolRef:
    """IEEE 754 (9.2) and C99 (F.9.1): tan, cos, sin of +-inf or NaN are NaN."""
    return z3.Implies(z3.Not(_finite(arg)), z3.fpIsNaN(term(arg)))


@dataclass(frozen=True)
class Helper:
    """A namespace helper: its model over z3 doubles read off its source in nav_impl.compile, the
    IEEE operation it is proved equal to (``helper_proved``)."""

    name: str
    arity: int
    model: Callable[..., z3.FPRef]
    canonical: Callable[..., z3.FPRef]


def _model_sqrt(x: z3.FPRef) -> z3.FPRef:
    # math.sqrt(x) if x >= 0.0 else math.nan (math.sqrt is IEEE's correctly rounded sqrt)
    return z3.If(z3.fpGEQ(x, fp(0.0)), z3.fpSqrt(RNE, x), z3.fpNaN(F64))


def _model_div(a: z3.FPRef, b: z3.FPRef) -> z3.FPRef:
    # if b != 0.0: a / b; if a == 0.0 or a != a: nan; else copysign(inf, a) * copysign(1.0, b)
    inf, one = fp(math.inf), fp(1.0)
    signed = z3.fpMul(RNE, z3.If(z3.fpIsNegative(a), z3.fpNeg(inf), inf), z3.If(z3.fpIsNegative(b), z3.fpNeg(one), one))
    zero_case = z3.If(z3.Or(z3.fpEQ(a, fp(0.0)), z3.Not(z3.fpEQ(a, a))), z3.fpNaN(F64), signed)
    return z3.If(z3.Not(z3.fpEQ(b, fp(0.0))), z3.fpDiv(RNE, a, b), zero_case)


def _finite_only(name: str) -> Callable[[z3.FPRef], z3.FPRef]:
    # f(x) if math.isfinite(x) else math.nan, f the platform's math.<name>
    return lambda x: z3.If(_finite(x), libm(name, 1)(x), z3.fpNaN(F64))


HELPERS: dict[str, Helper] = {
    "_sqrt": Helper("_sqrt", 1, _model_sqrt, lambda x: z3.fpSqrt(RNE, x)),
    "_div": Helper("_div", 2, _model_div, lambda a, b: z3.fpDiv(RNE, a, b)),
    "_tan": Helper("_tan", 1, _finite_only("tan"), lambda x: libm("tan", 1)(x)),
    "_cos": Helper("_cos", 1, _finite_only("cos"), lambda x: libm("cos", 1)(x)),
    "_sin": Helper("_sin", 1, _finite_only("sin"), lambda x: libm("sin", 1)(x)),
    "_atan2": Helper("_atan2", 2, lambda y, x: libm("atan2", 2)(y, x), lambda y, x: libm("atan2", 2)(y, x)),
}


#: Budget of one lemma about a helper's model (seconds).
HELPER_S = 60.0


def _prove(claim: z3.BoolRef, hypotheses: Sequence[z3.BoolRef] = ()) -> bool:
    s = z3.Solver()
    s.add(*hypotheses, z3.Not(claim))
    return bool(Budget(HELPER_S).check(s) == z3.unsat)


@cache
def helper_proved(name: str) -> bool:
    """Whether the helper's model equals its IEEE operation for every double (NaN equal NaN,
    -0.0 distinct from 0.0), split into the cases where the model branches."""
    h = HELPERS[name]
    a, b = z3.FP("lemma_a", F64), z3.FP("lemma_b", F64)
    if name == "_div":  # b != 0 is the same operation; b = +0 and b = -0 by substitution
        return all(_prove(h.model(a, zero) == h.canonical(a, zero)) for zero in (fp(0.0), fp(-0.0)))
    if name == "_sqrt":  # x >= 0 is the same operation; otherwise IEEE sqrt is NaN
        return _prove(z3.Implies(z3.Not(z3.fpGEQ(a, fp(0.0))), z3.fpIsNaN(h.canonical(a))))
    if h.arity == 1:
        f = libm(name[1:], 1)
        return _prove(h.model(a) == h.canonical(a), [libm_hypothesis(f, a)])
    return _prove(h.model(a, b) == h.canonical(a, b))


def check_source(source: str, function: Callable[..., Any]) -> ast.FunctionDef:
    """The one function definition of ``source``, once it is known to compile to ``function``'s code."""
    tree = ast.parse(source)
    defs = [n for n in tree.body if isinstance(n, ast.FunctionDef)]
    if len(tree.body) != 1 or len(defs) != 1:
        raise UnsupportedCode(f"source_statements={len(tree.body)!r}: expected exactly one function definition")
    code = next(c for c in compile(source, "<navproof-supervisor>", "exec").co_consts if isinstance(c, CodeType))
    running = function.__code__
    same = (code.co_code, code.co_consts, code.co_names, code.co_varnames) == (
        running.co_code,
        running.co_consts,
        running.co_names,
        running.co_varnames,
    )
    if not same or code.co_name != running.co_name:
        raise NotTheRunningCode(f"function={running.co_name!r}: the source text does not compile to the exec'd code")
    return defs[0]


def _unsupported(node: ast.AST, what: str = "") -> UnsupportedCode:
    line = getattr(node, "lineno", "?")
    return UnsupportedCode(f"construct={ast.dump(node)[:60]!r} at line {line}: {what or 'not modelled'}")


def _is_float(v: Value) -> bool:
    return isinstance(v, z3.FPRef)


def _is_bool(v: Value) -> bool:
    return isinstance(v, z3.BoolRef)


def _is_int(v: Value) -> bool:
    return (isinstance(v, int) and not isinstance(v, bool)) or (isinstance(v, z3.ArithRef) and v.is_int())


def _as_float(node: ast.AST, v: Value) -> z3.FPRef:
    """Python's int -> float promotion (exact only below 2**53: beyond that, rejected)."""
    if _is_float(v):
        return v
    if isinstance(v, int) and not isinstance(v, bool) and abs(v) <= 2**53:
        return fp(float(v))
    raise _unsupported(node, f"operand={v!r} is not a float")


def merge(c: z3.BoolRef, a: Value, b: Value) -> Value:
    """The value that is ``a`` where ``c`` holds and ``b`` elsewhere."""
    if isinstance(a, tuple) and isinstance(b, tuple) and len(a) == len(b):
        return tuple(merge(c, x, y) for x, y in zip(a, b))
    if _is_int(a) and _is_int(b):
        return a if isinstance(a, int) and isinstance(b, int) and a == b else z3.If(c, a, b)
    if (_is_float(a) and _is_float(b)) or (_is_bool(a) and _is_bool(b)):
        return z3.If(c, a, b)
    raise UnsupportedCode(f"values={type(a).__name__!r},{type(b).__name__!r}: paths return values of different shapes")


_FP_CMP: dict[type, Callable[[z3.FPRef, z3.FPRef], z3.BoolRef]] = {
    ast.Lt: z3.fpLT,
    ast.LtE: z3.fpLEQ,
    ast.Gt: z3.fpGT,
    ast.GtE: z3.fpGEQ,
    ast.Eq: z3.fpEQ,
    ast.NotEq: lambda a, b: z3.Not(z3.fpEQ(a, b)),
}
_INT_CMP: dict[type, Callable[[int, int], bool]] = {
    ast.Lt: lambda a, b: a < b,
    ast.LtE: lambda a, b: a <= b,
    ast.Gt: lambda a, b: a > b,
    ast.GtE: lambda a, b: a >= b,
    ast.Eq: lambda a, b: a == b,
    ast.NotEq: lambda a, b: a != b,
}
_FP_BIN: dict[type, Callable[[z3.FPRef, z3.FPRef], z3.FPRef]] = {
    ast.Add: lambda a, b: z3.fpAdd(RNE, a, b),
    ast.Sub: lambda a, b: z3.fpSub(RNE, a, b),
    ast.Mult: lambda a, b: z3.fpMul(RNE, a, b),
    ast.Div: lambda a, b: z3.fpDiv(RNE, a, b),
}
_BUILTINS = ("min", "abs", "float")


def _builtin(globals_: dict[str, Any], name: str) -> object:
    """What ``name`` means as a builtin in a function with these globals (exec's ``__builtins__``
    is a dict or the module)."""
    b = globals_.get("__builtins__", builtins)
    return b.get(name) if isinstance(b, dict) else getattr(b, name, None)


class Interpreter:
    """Runs one function's AST on symbolic arguments; ``raises`` collects the conditions under
    which an operation raises (a ``/`` by zero), so that never raising is part of the claim."""

    def __init__(self, globals_: dict[str, Any]) -> None:
        self.globals = globals_
        self.raises: list[z3.BoolRef] = []

    # ---- statements -------------------------------------------------------------------------------

    def call(self, fn: ast.FunctionDef, args: Sequence[Value]) -> Value:
        """The value ``fn`` returns on ``args`` (positional parameters only; a default is never
        used, so ``args`` gives every parameter)."""
        a = fn.args
        if a.posonlyargs or a.vararg or a.kwonlyargs or a.kwarg or fn.decorator_list:
            raise _unsupported(fn, "only plain positional parameters are modelled")
        if len(a.args) != len(args):
            raise _unsupported(fn, f"arguments={len(args)!r} for {len(a.args)} parameters")
        env = {p.arg: v for p, v in zip(a.args, args)}
        out = self._block(fn.body, env, z3.BoolVal(True))
        if out is None:
            raise _unsupported(fn, "the function can return None (falls off its end)")
        return out

    def _block(self, body: Sequence[ast.stmt], env: dict[str, Value], pc: z3.BoolRef) -> Value | None:
        for i, st in enumerate(body):
            if isinstance(st, ast.Return):
                if st.value is None:
                    raise _unsupported(st, "a bare return is not modelled")
                return self.expr(st.value, env, pc)
            if isinstance(st, ast.Assign):
                self._assign(st, env, pc)
                continue
            if isinstance(st, ast.If):
                c = self.truth(st.test, self.expr(st.test, env, pc))
                rest = list(body[i + 1 :])
                then = self._block([*st.body, *rest], dict(env), z3.And(pc, c))
                other = self._block([*st.orelse, *rest], dict(env), z3.And(pc, z3.Not(c)))
                if then is None or other is None:
                    raise _unsupported(st, "a path falls off the end of the function")
                return merge(c, then, other)
            raise _unsupported(st)
        return None

    def _assign(self, st: ast.Assign, env: dict[str, Value], pc: z3.BoolRef) -> None:
        if len(st.targets) != 1:
            raise _unsupported(st, "one assignment target only")
        target, value = st.targets[0], self.expr(st.value, env, pc)
        if isinstance(target, ast.Name):
            env[target.id] = value
            return
        if isinstance(target, ast.Tuple) and all(isinstance(t, ast.Name) for t in target.elts):
            if not isinstance(value, tuple) or len(value) != len(target.elts):
                raise _unsupported(st, "tuple unpacking of a value of another length")
            for t, v in zip(target.elts, value):
                env[t.id] = v  # type: ignore[attr-defined]
            return
        raise _unsupported(st, "assignment to a name or a tuple of names only")

    # ---- expressions ------------------------------------------------------------------------------

    def truth(self, node: ast.AST, v: Value) -> z3.BoolRef:
        """Python's truth value of ``v``."""
        if _is_bool(v):
            return v
        if _is_float(v):
            return z3.Not(z3.fpEQ(v, fp(0.0)))
        raise _unsupported(node, f"truth value of {type(v).__name__}")

    def expr(self, node: ast.expr, env: dict[str, Value], pc: z3.BoolRef) -> Value:
        """The value of ``node`` under path condition ``pc``."""
        match node:
            case ast.Constant(value=bool() as b):
                return z3.BoolVal(b)
            case ast.Constant(value=float() as x):
                return fp(x)
            case ast.Constant(value=int() as i):
                return i
            case ast.Constant(value=str() as s):
                return s
            case ast.Name(id=name, ctx=ast.Load()):
                return self._name(node, name, env)
            case ast.Tuple(elts=elts, ctx=ast.Load()):
                if any(isinstance(e, ast.Starred) for e in elts):
                    raise _unsupported(node)
                return tuple(self.expr(e, env, pc) for e in elts)
            case ast.Subscript(value=v, slice=s):
                seq, idx = self.expr(v, env, pc), self.expr(s, env, pc)
                if not isinstance(seq, tuple) or not isinstance(idx, int) or not -len(seq) <= idx < len(seq):
                    raise _unsupported(node, "indexing a tuple by an in-range int constant only")
                return seq[idx]
            case ast.UnaryOp(op=ast.USub(), operand=ast.Constant(value=float() as x)):
                return fp(-x)  # CPython folds -<constant> at compile time (and negation is exact)
            case ast.UnaryOp(op=ast.USub(), operand=a):
                v = self.expr(a, env, pc)
                if isinstance(v, int) and not isinstance(v, bool):
                    return -v
                return z3.fpNeg(_as_float(node, v))
            case ast.UnaryOp(op=ast.Not(), operand=a):
                return z3.Not(self.truth(a, self.expr(a, env, pc)))
            case ast.BinOp(left=a, op=op, right=b) if type(op) in _FP_BIN:
                x, y = self.expr(a, env, pc), self.expr(b, env, pc)
                if isinstance(x, int) and isinstance(y, int) and not isinstance(op, ast.Div):
                    raise _unsupported(node, "int arithmetic is not modelled")
                x, y = _as_float(node, x), _as_float(node, y)
                if isinstance(op, ast.Div):
                    self.raises.append(z3.And(pc, z3.fpEQ(y, fp(0.0))))  # ZeroDivisionError
                return _FP_BIN[type(op)](x, y)
            case ast.BoolOp(op=op, values=values):
                return self._boolop(node, isinstance(op, ast.And), values, env, pc)
            case ast.Compare(left=left, ops=ops, comparators=rest):
                return self._compare(node, left, ops, rest, env, pc)
            case ast.IfExp(test=t, body=a, orelse=b):
                c = self.truth(t, self.expr(t, env, pc))
                return merge(c, self.expr(a, env, z3.And(pc, c)), self.expr(b, env, z3.And(pc, z3.Not(c))))
            case ast.Call(func=ast.Name(id=name), args=args, keywords=[]) if not any(isinstance(a, ast.Starred) for a in args):
                return self._call(node, name, [self.expr(a, env, pc) for a in args], env)
        raise _unsupported(node)

    def _name(self, node: ast.AST, name: str, env: dict[str, Value]) -> Value:
        if name in env:
            return env[name]
        if name in HELPERS or name == "_INF":
            if self.globals.get(name, None) is not SCALAR_NAMESPACE[name]:
                raise _unsupported(node, f"name={name!r} is not nav_impl.compile's helper")
            return fp(math.inf) if name == "_INF" else name
        if name in _BUILTINS and name not in self.globals and _builtin(self.globals, name) is getattr(builtins, name):
            return name
        raise _unsupported(node, f"name={name!r} is not a local, a modelled helper or builtin")

    def _call(self, node: ast.AST, fn: Value, args: list[Value], env: dict[str, Value]) -> Value:
        if not isinstance(fn, str) or fn in env:
            raise _unsupported(node, "calls to a local value")
        if fn == "min":
            if len(args) < 2 or not all(_is_float(a) for a in args):
                raise _unsupported(node, "min of two or more floats only")
            out = args[0]
            for x in args[1:]:  # CPython's min: replace when item < current (false on NaN)
                out = z3.If(z3.fpLT(x, out), x, out)
            return out
        if fn == "abs" and len(args) == 1 and _is_float(args[0]):
            return z3.fpAbs(args[0])
        if fn == "float" and len(args) == 1:
            if isinstance(args[0], str):
                try:
                    return fp(float(args[0]))
                except ValueError:
                    raise _unsupported(node, f"float({args[0]!r}) raises") from None
            return _as_float(node, args[0])
        if fn in HELPERS:
            h = HELPERS[fn]
            if len(args) != h.arity or not all(_is_float(a) for a in args):
                raise _unsupported(node, f"{fn} takes {h.arity} float(s)")
            return (h.canonical if helper_proved(fn) else h.model)(*args)
        raise _unsupported(node, f"call={fn!r} with these arguments")

    def _boolop(self, node: ast.AST, conj: bool, values: list[ast.expr], env: dict[str, Value], pc: z3.BoolRef) -> Value:
        out: list[z3.BoolRef] = []
        here = pc
        for v in values:
            x = self.expr(v, env, here)
            if not _is_bool(x):
                raise _unsupported(node, "and/or over bools only")
            out.append(x)
            here = z3.And(here, x if conj else z3.Not(x))  # the next operand runs only then
        return z3.And(out) if conj else z3.Or(out)

    def _compare(
        self, node: ast.AST, left: ast.expr, ops: list[ast.cmpop], rest: list[ast.expr], env: dict[str, Value], pc: z3.BoolRef
    ) -> Value:
        # a < b < c is (a < b) and (b < c), b evaluated once, c only when a < b
        parts: list[z3.BoolRef] = []
        a = self.expr(left, env, pc)
        here = pc
        for op, r in zip(ops, rest):
            b = self.expr(r, env, here)
            if type(op) not in _FP_CMP:
                raise _unsupported(node, f"comparison={type(op).__name__!r}")
            if isinstance(a, int) and isinstance(b, int) and not isinstance(a, bool) and not isinstance(b, bool):
                part = z3.BoolVal(_INT_CMP[type(op)](a, b))
            else:
                part = _FP_CMP[type(op)](_as_float(node, a), _as_float(node, b))
            parts.append(part)
            here = z3.And(here, part)
            a = b
        return parts[0] if len(parts) == 1 else z3.And(parts)


@dataclass(frozen=True)
class Execution:
    """What a symbolic run of a function gave: its return value and when it raises."""

    value: Value
    raises: z3.BoolRef


def run_source(source: str, function: Callable[..., Any], args: Sequence[Value]) -> Execution:
    """What the function ``source`` defines does on symbolic ``args``."""
    fn = check_source(source, function)
    it = Interpreter(function.__globals__)
    out = it.call(fn, args)
    return Execution(out, z3.Or(it.raises) if it.raises else z3.BoolVal(False))


__all__ = [
    "HELPERS",
    "Execution",
    "Interpreter",
    "NotTheRunningCode",
    "UnsupportedCode",
    "helper_proved",
    "libm",
    "merge",
    "run_source",
]
