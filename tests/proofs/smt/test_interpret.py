"""The symbolic interpreter of the generated scalar source and the z3 model of numpy's operators:
each agrees with the Python or numpy it models, and what it does not model it rejects."""

from __future__ import annotations

import math
import struct
from typing import Any

import numpy as np
import pytest
import z3

from nav_impl.compile import SCALAR_NAMESPACE
from nav_impl.ops import NUMPY
from proofs.smt.doubles import F64, fp, to_float
from proofs.smt.interpret import HELPERS, NotTheRunningCode, UnsupportedCode, helper_proved, run_source
from proofs.smt.numpy_ops import Z3NumpyOps

SPECIAL = (0.0, -0.0, 1.5, -2.0, 5e-324, 1e308, math.inf, -math.inf, math.nan)


def _bits(x: float) -> int | str:
    return "nan" if math.isnan(x) else struct.unpack("<Q", struct.pack("<d", x))[0]


def _run(src: str, *args: Any) -> Any:
    ns: dict[str, Any] = dict(SCALAR_NAMESPACE)
    exec(compile(src, "<test>", "exec"), ns)
    return run_source(src, ns["f"], args)


def _value(src: str, *xs: float) -> float:
    """The interpreter's result of ``f`` on concrete doubles, folded by z3."""
    return to_float(z3.simplify(_run(src, *(fp(x) for x in xs)).value))


@pytest.mark.parametrize("name", list(HELPERS))
def test_helper_model_is_proved_equal_to_its_ieee_operation(name: str) -> None:
    """Each namespace helper's model equals its IEEE operation for every double (z3 proof)."""
    assert helper_proved(name)


@pytest.mark.parametrize("name", ["_sqrt", "_div"])
def test_helper_model_agrees_with_the_helper(name: str) -> None:
    """The model of _sqrt and _div gives the helper's own result, bit for bit, on special doubles."""
    h, f = HELPERS[name], SCALAR_NAMESPACE[name]
    pairs = [(x,) for x in SPECIAL] if h.arity == 1 else [(a, b) for a in SPECIAL for b in SPECIAL]
    assert all(_bits(to_float(z3.simplify(h.model(*(fp(x) for x in p))))) == _bits(f(*p)) for p in pairs)


PROGRAMS = {
    "min keeps the first on ties and NaN": "def f(a, b):\n    return min(a, b, 1.0)\n",
    "chained comparison": "def f(a, b):\n    return (1.0 if (0.0 <= a < b) else -1.0)\n",
    "not/and/or": "def f(a, b):\n    return (1.0 if (not (a > b) and (a < 2.0 or b != b)) else 0.0)\n",
    "if statements": "def f(a, b):\n    if (a > b):\n        return abs(a)\n    return (-b)\n",
    "helpers": "def f(a, b):\n    return _div(_sqrt(a), b)\n",
}


def _python(src: str, a: float, b: float) -> float:
    ns: dict[str, Any] = dict(SCALAR_NAMESPACE)
    exec(src, ns)
    return float(ns["f"](a, b))


@pytest.mark.parametrize("name", list(PROGRAMS))
def test_interpreter_agrees_with_python(name: str) -> None:
    """Interpreting a program over z3 doubles gives CPython's result on every pair of special doubles."""
    src = PROGRAMS[name]
    assert all(_bits(_value(src, a, b)) == _bits(_python(src, a, b)) for a in SPECIAL for b in SPECIAL)


@pytest.mark.parametrize(
    "src",
    [
        "def f(a, b):\n    return a ** b\n",
        "def f(a, b):\n    while a < b:\n        a = a + 1.0\n    return a\n",
        "def f(a, b):\n    return max(a, b)\n",
        "def f(a, b):\n    return [a, b][0]\n",
    ],
)
def test_interpreter_rejects_unmodelled_constructs(src: str) -> None:
    """A construct outside the modelled subset raises UnsupportedCode with a one-line message."""
    x = z3.FP("x", F64)
    with pytest.raises(UnsupportedCode, match=r"^[^\n]+$"):
        _run(src, x, x)


def test_interpreter_records_when_division_raises() -> None:
    """A bare ``/`` raises ZeroDivisionError exactly when the divisor is zero (either sign)."""
    x, y = z3.FP("x", F64), z3.FP("y", F64)
    raises = _run("def f(a, b):\n    return a / b\n", x, y).raises
    s = z3.Solver()
    s.add(raises != z3.fpIsZero(y))
    assert s.check() == z3.unsat


def test_source_must_be_the_code_that_runs() -> None:
    """Interpreting a source that does not compile to the exec'd function is refused."""
    ns: dict[str, Any] = {}
    exec("def f(a, b):\n    return a\n", ns)
    with pytest.raises(NotTheRunningCode):
        run_source("def f(a, b):\n    return b\n", ns["f"], (fp(1.0), fp(2.0)))


BINARY = ["add", "subtract", "multiply", "divide", "minimum", "less", "less_equal", "greater", "greater_equal", "arctan2"]


@pytest.mark.parametrize("name", [n for n in BINARY if n != "arctan2"] + ["sqrt", "abs", "negative"])
def test_symbolic_numpy_operator_agrees_with_numpy(name: str) -> None:
    """Each z3 operator of the symbolic batch gives numpy's result, bit for bit, on special doubles
    (np.minimum's NaN and signed zeros, division by zero, sqrt of negatives, NaN comparisons)."""
    z = Z3NumpyOps()
    zf, nf = getattr(z, name), getattr(NUMPY, name)
    pairs = [(a, b) for a in SPECIAL for b in SPECIAL] if name in BINARY else [(a,) for a in SPECIAL]
    for p in pairs:
        with np.errstate(all="ignore"):
            want = nf(*(np.array([x]) for x in p))[0]
        got = z3.simplify(zf(*(fp(x) for x in p)))
        assert (z3.is_true(got) == bool(want)) if isinstance(want, np.bool_) else _bits(to_float(got)) == _bits(float(want)), p
