"""The symbolic mode: a pure-arithmetic black box run on z3 doubles, its command-level properties
proved over every double of their domain.

The function's own source goes through the translation validation's interpreter
(``proofs.smt.interpret``: Python's float semantics over z3, after checking the source compiles to
the running code), extended here with what a hand-written controller uses: module constants
(read once, as the function sees them now), ``math`` constants and ``math.isnan/isinf/isfinite/
fabs/sqrt/hypot/atan2/sin/cos/tan``, ``len``, ``min``/``max`` of a tuple, ``%``, and an ``if``
without a ``return`` merged into one state instead of forking the rest of the function.

Sums, products, quotients, remainders and libm calls of a non-constant operand are fresh doubles
tied to their operands only by IEEE facts (``proofs.smt.ieee``: NaN, sign and zero rules,
monotone growth, bounds), so z3 never bit-blasts an adder or a multiplier, only comparisons: an
over-approximation, so unsat is a proof for the function,
while a model is only a candidate: it is replayed on the function and counts only if it refutes
there. A raise (``ZeroDivisionError``, ``math.sqrt`` of a negative, ``math.sin`` of an infinity)
under a premise refutes as any forbidden command does. Only the properties whose premises are
about the readings are asked (those about rho, xi or the nearest echo's Eq. 5 are tested); a
construct outside the subset makes the whole function fall back to testing, with the reason.
"""

from __future__ import annotations

import ast
import builtins
import inspect
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import CodeType
from typing import Any

import z3

from proofs.blackbox.evidence import BlackBoxResult
from proofs.blackbox.function import BlackBox, Call, as_call
from proofs.blackbox.properties import refuted_result
from proofs.results import Verdict
from proofs.smt.budget import Budget
from proofs.smt.doubles import F64, RNE, Reading, fp, to_float
from proofs.smt.ieee import libm_facts, product_facts, quotient_facts, sum_facts
from proofs.smt.interpret import Interpreter, UnsupportedCode, Value, merge
from proofs.smt.judge import Point, Z3Atoms
from spec.commands import CommandProperty
from spec.params import Params

#: Premise atoms stated over the readings alone (the others need rho, xi or the function's state).
READING_ATOMS = frozenset(
    {"invalid-reading", "echo-in-zone", "free-space", "zone-clear", "left-blocked", "right-blocked", "way-ahead-free"}
)
#: Violations about (v, omega) alone.
COMMAND_VIOLATIONS = frozenset(
    {"moves-forward", "moves", "v-over-max", "omega-over-max", "v-not-finite", "omega-not-finite", "reverses"}
    | {"rotates-left", "rotates-right"}
)
#: Most z3 time per property (seconds).
CHECK_S = 30.0
#: Models refined per question before the answer is left to testing.
ROUNDS = 8

_MATH_CONSTANTS = {"pi": math.pi, "e": math.e, "tau": math.tau, "inf": math.inf, "nan": math.nan}
_Facts = Callable[[Sequence[z3.FPRef], z3.FPRef], list[z3.BoolRef]]


def symbolisable(prop: CommandProperty) -> str:
    """Why the symbolic mode does not ask ``prop`` ("" when it does)."""
    for f in prop.forbids:
        outside = [a for a in f.premise if a not in READING_ATOMS]
        if outside:
            return f"its premise {outside[0]!r} is about rho, xi or the state, which the symbolic mode does not state"
        if f.violation not in COMMAND_VIOLATIONS:
            return f"its violation {f.violation!r} needs Eq. 8's bearing or Eq. 5's nearest echo, which it does not state"
    return ""


def _is_const(x: z3.ExprRef) -> bool:
    return bool(z3.is_fp_value(z3.simplify(x)))


def _returns(st: ast.stmt) -> bool:
    return any(isinstance(n, ast.Return) for n in ast.walk(st))


def _sqrt_facts(args: Sequence[z3.FPRef], r: z3.FPRef) -> list[z3.BoolRef]:
    (x,) = args
    return [
        z3.fpIsNaN(r) == z3.fpIsNaN(x),
        z3.Implies(z3.fpGEQ(x, fp(0.0)), z3.fpGEQ(r, fp(0.0))),
        (r == z3.fpPlusInfinity(F64)) == (x == z3.fpPlusInfinity(F64)),
        z3.Implies(z3.fpIsZero(x), r == x),
    ]


def _hypot_facts(args: Sequence[z3.FPRef], r: z3.FPRef) -> list[z3.BoolRef]:
    a, b = args
    inf = z3.Or(z3.fpIsInf(a), z3.fpIsInf(b))
    nan = z3.And(z3.Not(inf), z3.Or(z3.fpIsNaN(a), z3.fpIsNaN(b)))
    # Rounding is monotone and |a|, |b| are doubles: the rounded hypot is at least each.
    return [
        z3.Implies(inf, r == z3.fpPlusInfinity(F64)),
        nan == z3.fpIsNaN(r),
        z3.Implies(z3.Not(nan), z3.And(z3.fpGEQ(r, z3.fpAbs(a)), z3.fpGEQ(r, z3.fpAbs(b)))),
    ]


def _mod_facts(args: Sequence[z3.FPRef], r: z3.FPRef) -> list[z3.BoolRef]:
    a, b = args
    nan = z3.Or(z3.fpIsNaN(a), z3.fpIsNaN(b), z3.fpIsInf(a))
    return [z3.Implies(nan, z3.fpIsNaN(r))]


class _Symbolic(Interpreter):
    """``proofs.smt.interpret.Interpreter`` with the extensions of the module docstring."""

    def __init__(self, globals_: dict[str, Any]) -> None:
        super().__init__(globals_)
        self.facts: list[z3.BoolRef] = []
        self.abstracted: set[str] = set()
        self.ops: list[tuple[str, tuple[z3.FPRef, ...], z3.FPRef]] = []
        self._count = 0

    def _fresh(self, op: str, facts: _Facts, args: Sequence[z3.FPRef]) -> z3.FPRef:
        self._count += 1
        r = z3.FP(f"bb_{op}_{self._count}", F64)
        self.facts += facts(args, r)
        self.abstracted.add(op)
        self.ops.append((op, tuple(args), r))
        return r

    def _block(self, body: Sequence[ast.stmt], env: dict[str, Value], pc: z3.BoolRef) -> Value | None:
        for i, st in enumerate(body):
            if isinstance(st, ast.If) and not _returns(st):
                # Both branches run to their end and the states merge: the rest runs once.
                c = self.truth(st.test, self.expr(st.test, env, pc))
                then, other = dict(env), dict(env)
                self._block(st.body, then, z3.And(pc, c))
                self._block(st.orelse, other, z3.And(pc, z3.Not(c)))
                for k in set(then) | set(other):
                    if k in then and k in other:
                        env[k] = then[k] if then[k] is other[k] else merge(c, then[k], other[k])
                    else:
                        env.pop(k, None)  # bound on one path only: a later use is unsupported
                continue
            if isinstance(st, ast.Expr) and isinstance(st.value, ast.Constant) and isinstance(st.value.value, str):
                continue  # a docstring
            if isinstance(st, ast.Assign):
                self._assign(st, env, pc)
                continue
            return super()._block(body[i:], env, pc)
        return None

    def _name(self, node: ast.AST, name: str, env: dict[str, Value]) -> Value:
        try:
            return super()._name(node, name, env)
        except UnsupportedCode:
            if name in ("len", "max") and name not in self.globals and getattr(builtins, name) is not None:
                return name
            if name in self.globals and name not in env:
                return _constant(node, name, self.globals[name])
            raise

    def expr(self, node: ast.expr, env: dict[str, Value], pc: z3.BoolRef) -> Value:
        match node:
            case ast.Attribute(value=ast.Name(id=mod), attr=attr) if mod not in env and self.globals.get(mod) is math:
                if attr in _MATH_CONSTANTS:
                    return fp(_MATH_CONSTANTS[attr])
                return f"math.{attr}"
            case ast.BinOp(left=a, op=ast.Mult() | ast.Div() | ast.Mod() as op, right=b):
                x, y = self.expr(a, env, pc), self.expr(b, env, pc)
                if isinstance(x, int) and isinstance(y, int):
                    raise UnsupportedCode(f"line={getattr(node, 'lineno', '?')!r}: int arithmetic is not modelled")
                x, y = _float(node, x), _float(node, y)
                if not isinstance(op, ast.Mult):
                    self.raises.append(z3.And(pc, z3.fpIsZero(y)))  # ZeroDivisionError
                if isinstance(op, ast.Mod):
                    return self._fresh("%", _mod_facts, (x, y))
                exact = z3.fpMul(RNE, x, y) if isinstance(op, ast.Mult) else z3.fpDiv(RNE, x, y)
                if _is_const(x) and _is_const(y):
                    return z3.simplify(exact)
                if isinstance(op, ast.Mult):
                    return self._fresh("*", lambda s, r: product_facts(s[0], s[1], r), (x, y))
                return self._fresh("/", lambda s, r: quotient_facts(s[0], s[1], r), (x, y))
            case ast.BinOp(left=a, op=ast.Add() | ast.Sub() as op, right=b):
                x, y = self.expr(a, env, pc), self.expr(b, env, pc)
                if isinstance(x, int) and isinstance(y, int):
                    raise UnsupportedCode(f"line={getattr(node, 'lineno', '?')!r}: int arithmetic is not modelled")
                x, y = _float(node, x), _float(node, y)
                y = y if isinstance(op, ast.Add) else z3.fpNeg(y)  # a - b is a + (-b) exactly in IEEE
                if _is_const(x) and _is_const(y):
                    return z3.simplify(z3.fpAdd(RNE, x, y))
                return self._fresh("+", lambda s, r: sum_facts(s[0], s[1], r), (x, y))
            case ast.Call(func=ast.Attribute() as f, args=args, keywords=[]):
                fn = self.expr(f, env, pc)
                return self._math(node, fn, [self.expr(a, env, pc) for a in args], pc)
        return super().expr(node, env, pc)

    def _call(self, node: ast.AST, fn: Value, args: list[Value], env: dict[str, Value]) -> Value:
        if fn in ("min", "max") and len(args) == 1 and isinstance(args[0], tuple):
            args = list(args[0])
            if len(args) == 1:
                return args[0]
        if fn == "max":
            if len(args) < 2 or not all(isinstance(a, z3.FPRef) for a in args):
                raise UnsupportedCode(f"line={getattr(node, 'lineno', '?')!r}: max of two or more floats only")
            out = args[0]
            for x in args[1:]:  # CPython's max: replace when item > current (false on NaN)
                out = z3.If(z3.fpGT(x, out), x, out)
            return out
        if fn == "len" and len(args) == 1 and isinstance(args[0], tuple):
            return len(args[0])
        return super()._call(node, fn, args, env)

    def _math(self, node: ast.AST, fn: Value, args: list[Value], pc: z3.BoolRef) -> Value:
        line = getattr(node, "lineno", "?")
        if not isinstance(fn, str) or not fn.startswith("math."):
            raise UnsupportedCode(f"line={line!r}: calls of {fn!r} are not modelled")
        name = fn[5:]
        xs = [_float(node, a) for a in args]
        arity = {
            "isnan": 1,
            "isinf": 1,
            "isfinite": 1,
            "fabs": 1,
            "sqrt": 1,
            "hypot": 2,
            "atan2": 2,
            "sin": 1,
            "cos": 1,
            "tan": 1,
        }
        if name not in arity or len(xs) != arity[name]:
            raise UnsupportedCode(f"line={line!r}: math.{name} with {len(xs)} argument(s) is not modelled")
        x = xs[0]
        match name:
            case "isnan":
                return z3.fpIsNaN(x)
            case "isinf":
                return z3.fpIsInf(x)
            case "isfinite":
                return z3.Not(z3.Or(z3.fpIsNaN(x), z3.fpIsInf(x)))
            case "fabs":
                return z3.fpAbs(x)
            case "sqrt":
                self.raises.append(z3.And(pc, z3.fpLT(x, fp(0.0))))  # ValueError: math domain error
                return self._fresh("sqrt", _sqrt_facts, (x,))
            case "hypot":
                return self._fresh("hypot", _hypot_facts, tuple(xs))
            case "atan2":
                return self._fresh("atan2", lambda s, r: libm_facts("atan2", tuple(s), r), tuple(xs))
        self.raises.append(z3.And(pc, z3.fpIsInf(x)))  # math.sin(inf) raises ValueError
        return self._fresh(name, lambda s, r: libm_facts(name, tuple(s), r), (x,))


def _float(node: ast.AST, v: Value) -> z3.FPRef:
    if isinstance(v, z3.FPRef):
        return v
    if isinstance(v, int) and not isinstance(v, bool) and abs(v) <= 2**53:
        return fp(float(v))
    raise UnsupportedCode(f"line={getattr(node, 'lineno', '?')!r}: operand {v!r} is not a float")


def _constant(node: ast.AST, name: str, value: object) -> Value:
    """A module global as a constant of the run: a float, an int or a tuple of them."""
    if isinstance(value, float):
        return fp(value)
    if isinstance(value, int) and not isinstance(value, bool):
        return value
    if isinstance(value, tuple) and all(isinstance(x, float | int) and not isinstance(x, bool) for x in value):
        return tuple(fp(float(x)) if isinstance(x, float) else x for x in value)
    raise UnsupportedCode(
        f"name={name!r} at line {getattr(node, 'lineno', '?')}: a global {type(value).__name__} is not modelled"
    )


@dataclass(frozen=True)
class Symbolic:
    """The function's command over symbolic inputs, or why it cannot be built."""

    d: tuple[z3.FPRef, ...]
    goal: tuple[z3.FPRef, z3.FPRef]
    pose: tuple[z3.FPRef, z3.FPRef, z3.FPRef]
    v: z3.FPRef
    omega: z3.FPRef
    raises: z3.BoolRef
    facts: tuple[z3.BoolRef, ...]
    abstracted: tuple[str, ...]
    ops: tuple[tuple[str, tuple[z3.FPRef, ...], z3.FPRef], ...]  # each free operation, in order

    @property
    def inputs(self) -> tuple[z3.FPRef, ...]:
        """Every input double: readings, goal, pose."""
        return (*self.d, *self.goal, *self.pose)


def _definition(box: BlackBox) -> ast.FunctionDef:
    """The function's definition, once its module's source is known to compile to the running code.

    The whole module is compiled, not the function alone: CPython 3.11 compiles ``math.f(x)`` to
    another opcode when it sees ``import math`` in the same source."""
    fn = box.function
    running = getattr(fn, "__code__", None)
    module = inspect.getmodule(fn)
    if running is None or module is None:
        raise UnsupportedCode(f"function={box.name!r}: not a Python function with a module")
    try:
        source = inspect.getsource(module)
    except (OSError, TypeError) as exc:
        raise UnsupportedCode(f"function={box.name!r}: no Python source ({exc})") from None
    pending = [compile(source, running.co_filename, "exec")]
    while pending:
        code = pending.pop()
        if (code.co_name, code.co_firstlineno) == (running.co_name, running.co_firstlineno):
            fields = ("co_code", "co_consts", "co_names", "co_varnames")
            if any(getattr(code, f) != getattr(running, f) for f in fields):
                break
            defs = [
                n for n in ast.walk(ast.parse(source)) if isinstance(n, ast.FunctionDef) and n.lineno == running.co_firstlineno
            ]
            if len(defs) == 1 and not defs[0].decorator_list:
                return defs[0]
            break
        pending += [c for c in code.co_consts if isinstance(c, CodeType)]
    raise UnsupportedCode(f"function={box.name!r}: its module's source text does not compile to the running code")


def symbolic_run(box: BlackBox) -> Symbolic:
    """The black box run on fresh z3 doubles; ``UnsupportedCode`` when it leaves the modelled subset."""
    fn = box.function
    fndef = _definition(box)
    n = len(box.params.sensors)
    d = tuple(z3.FP(f"bb_d{i}", F64) for i in range(n))
    goal = (z3.FP("bb_gx", F64), z3.FP("bb_gy", F64))
    pose = (z3.FP("bb_x", F64), z3.FP("bb_y", F64), z3.FP("bb_theta", F64))
    it = _Symbolic(fn.__globals__)
    try:
        out = it.call(fndef, [d, goal, pose])
    except RecursionError:
        raise UnsupportedCode(f"function={box.name!r}: too deeply nested to run symbolically") from None
    if not isinstance(out, tuple) or len(out) != 2:
        raise UnsupportedCode(f"function={box.name!r}: returns {type(out).__name__}, not a pair, on some path")
    v, w = (_float(fndef, x) for x in out)
    raises = z3.Or(it.raises) if it.raises else z3.BoolVal(False)
    return Symbolic(d, goal, pose, v, w, raises, tuple(it.facts), tuple(sorted(it.abstracted)), tuple(it.ops))


def _domain(sym: Symbolic, params: Params, domain: str) -> list[z3.BoolRef]:
    out = [Reading.of(x, params.range_max_m).domain(domain) for x in sym.d]
    if domain == "sonar":
        out += [z3.Not(z3.Or(z3.fpIsNaN(c), z3.fpIsInf(c))) for c in (*sym.goal, *sym.pose)]
    return out


def _concrete(sym: Symbolic, model: z3.ModelRef) -> Call:
    """The model's inputs as the function's concrete input."""

    def val(x: z3.FPRef) -> float:
        return to_float(model.eval(x, model_completion=True))

    return as_call([val(x) for x in sym.d], [val(x) for x in sym.goal], [val(x) for x in sym.pose])


_PY_OPS: dict[str, Callable[..., float]] = {
    "+": lambda a, b: a + b,
    "*": lambda a, b: a * b,
    "/": lambda a, b: a / b,
    "%": lambda a, b: a % b,
    "sqrt": math.sqrt,
    "hypot": math.hypot,
    "atan2": math.atan2,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
}


def _same(x: z3.FPRef, value: float) -> z3.BoolRef:
    return z3.fpIsNaN(x) if math.isnan(value) else x == fp(value)


def true_values(sym: Symbolic, model: z3.ModelRef) -> list[z3.BoolRef]:
    """Refinements from a model that did not replay: each free operation's true value at the
    operands the model's inputs give it (computed in Python, in program order), as facts."""
    known = [(x, fp(to_float(model.eval(x, model_completion=True)))) for x in sym.inputs]
    out = []
    for op, args, r in sym.ops:
        operands = [z3.simplify(z3.substitute(a, *known)) for a in args]
        if not all(z3.is_fp_value(a) for a in operands):
            continue
        xs = [to_float(a) for a in operands]
        try:
            value = float(_PY_OPS[op](*xs))
        except (ArithmeticError, ValueError):
            continue  # the raise is in the claim already
        known.append((r, fp(value)))
        out.append(z3.Implies(z3.And([_same(a, x) for a, x in zip(args, xs)]), _same(r, value)))
    return out


def prove_property(box: BlackBox, prop: CommandProperty, sym: Symbolic, *, check_s: float = CHECK_S) -> BlackBoxResult | str:
    """``proved`` or a replayed ``refuted`` from z3, or why z3 did not settle it (a string: test it)."""
    t0 = time.monotonic()
    face = Z3Atoms(box.params)
    point = Point(sym.d, None, None)
    budget = Budget(check_s)
    for forbid in prop.forbids:
        s = z3.Solver()
        s.add(*_domain(sym, box.params, prop.domain), *sym.facts)
        s.add(*(face.premise(atom, point) for atom in forbid.premise))
        s.add(z3.Or(sym.raises, face.violation(forbid.violation, sym.v, sym.omega, fp(0.0), None)))
        for _ in range(ROUNDS):
            answer = budget.check(s)
            if answer is None or answer == z3.unknown:
                return f"z3 gave no answer on question {forbid.label!r} ({budget.why(None if answer is None else s)})"
            if answer == z3.unsat:
                break
            model = s.model()
            result = refuted_result(box, prop, _concrete(sym, model), "z3", 0, time.monotonic() - t0)
            if result.verdict is Verdict.refuted:
                return result
            s.add(*true_values(sym, model))  # the model was spurious: pin what it got wrong, ask again
        else:
            free = ", ".join(sym.abstracted)
            return (
                f"z3's models of question {forbid.label!r} did not replay on the function in {ROUNDS} refinements: "
                f"the operations left free ({free}) hide the answer"
            )
    free = f"; left free (the proof holds whatever they give): {', '.join(sym.abstracted)}" if sym.abstracted else ""
    return BlackBoxResult(
        prop.id,
        prop.statement,
        Verdict.proved,
        "z3",
        0,
        f"proved for every input of the {prop.domain!r} domain, by z3 over the function's own source in IEEE doubles{free}",
        time.monotonic() - t0,
    )


__all__ = ["CHECK_S", "COMMAND_VIOLATIONS", "READING_ATOMS", "Symbolic", "prove_property", "symbolic_run", "symbolisable"]
