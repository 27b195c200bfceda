"""IEEE-754 facts of an operation left free: what any correctly rounded +, *, / (and any libm
within an ulp) gives, as z3 constraints between a fresh double and its operands.

Both command-level backends use them (the pipeline's ``proofs.smt.command`` and the black box's
``proofs.blackbox.symbolic``): z3 then reasons only over comparisons, never a bit-blasted multiplier,
and every constraint is true of the real operation, so unsat stays a proof.
"""

from __future__ import annotations

import math

import z3

from proofs.smt.doubles import F64, fp

_TINY, _HUGE = 2.0**-500, 2.0**500


def sum_facts(a: z3.FPRef, b: z3.FPRef, r: z3.FPRef) -> list[z3.BoolRef]:
    """IEEE facts of r = a + b: NaN, infinities, zero operands, monotone growth away from 0."""
    inf = z3.fpPlusInfinity(F64)
    nan = z3.Or(z3.fpIsNaN(a), z3.fpIsNaN(b), z3.And(z3.fpIsInf(a), z3.fpIsInf(b), z3.fpIsNegative(a) != z3.fpIsNegative(b)))
    zero = fp(0.0)
    big = fp(2.0**1000)
    return [
        nan == z3.fpIsNaN(r),
        z3.Implies(z3.fpIsZero(a), z3.Or(z3.fpIsNaN(b), z3.fpEQ(r, b))),
        z3.Implies(z3.fpIsZero(b), z3.Or(z3.fpIsNaN(a), z3.fpEQ(r, a))),
        z3.Implies(z3.And(z3.fpGEQ(a, zero), z3.fpGEQ(b, zero)), z3.And(z3.fpGEQ(r, a), z3.fpGEQ(r, b))),
        z3.Implies(z3.And(z3.fpLEQ(a, zero), z3.fpLEQ(b, zero)), z3.And(z3.fpLEQ(r, a), z3.fpLEQ(r, b))),
        z3.Implies(z3.Or(a == inf, b == inf), z3.Or(z3.fpIsNaN(r), r == inf)),
        z3.Implies(z3.And(z3.fpLEQ(z3.fpAbs(a), big), z3.fpLEQ(z3.fpAbs(b), big)), z3.Not(z3.fpIsInf(r))),
    ]


def product_facts(a: z3.FPRef, b: z3.FPRef, r: z3.FPRef) -> list[z3.BoolRef]:
    """IEEE facts of r = a * b (round to nearest): NaN, signs, zeros, exact unit factors, bounds."""
    nan = z3.Or(z3.fpIsNaN(a), z3.fpIsNaN(b), z3.And(z3.fpIsInf(a), z3.fpIsZero(b)), z3.And(z3.fpIsZero(a), z3.fpIsInf(b)))
    one, minus = fp(1.0), fp(-1.0)
    return [
        nan == z3.fpIsNaN(r),
        z3.Implies(z3.Not(nan), z3.fpIsNegative(r) == z3.Xor(z3.fpIsNegative(a), z3.fpIsNegative(b))),
        z3.Implies(z3.And(z3.Not(nan), z3.Or(z3.fpIsZero(a), z3.fpIsZero(b))), z3.fpIsZero(r)),
        z3.Implies(z3.And(z3.Not(nan), z3.Or(z3.fpIsInf(a), z3.fpIsInf(b))), z3.fpIsInf(r)),
        z3.Implies(a == one, r == b),
        z3.Implies(b == one, r == a),
        z3.Implies(a == minus, r == z3.fpNeg(b)),
        z3.Implies(b == minus, r == z3.fpNeg(a)),
        # |a| <= 1 gives |ab| <= |b| (rounding is monotone and |b| is a double); likewise for b.
        z3.Implies(z3.And(z3.Not(nan), z3.fpLEQ(z3.fpAbs(a), one)), z3.fpLEQ(z3.fpAbs(r), z3.fpAbs(b))),
        z3.Implies(z3.And(z3.Not(nan), z3.fpLEQ(z3.fpAbs(b), one)), z3.fpLEQ(z3.fpAbs(r), z3.fpAbs(a))),
        # Products of doubles in [2^-500, 2^500] in magnitude neither underflow to 0 nor overflow.
        z3.Implies(
            z3.And(*(z3.And(z3.fpGEQ(z3.fpAbs(x), fp(_TINY)), z3.fpLEQ(z3.fpAbs(x), fp(_HUGE))) for x in (a, b))),
            z3.And(z3.Not(z3.fpIsZero(r)), z3.Not(z3.fpIsInf(r))),
        ),
    ]


def quotient_facts(a: z3.FPRef, b: z3.FPRef, r: z3.FPRef) -> list[z3.BoolRef]:
    """IEEE facts of r = a / b: NaN, signs, zeros, infinities, |a| <= |b| gives |r| <= 1."""
    nan = z3.Or(z3.fpIsNaN(a), z3.fpIsNaN(b), z3.And(z3.fpIsZero(a), z3.fpIsZero(b)), z3.And(z3.fpIsInf(a), z3.fpIsInf(b)))
    return [
        nan == z3.fpIsNaN(r),
        z3.Implies(z3.Not(nan), z3.fpIsNegative(r) == z3.Xor(z3.fpIsNegative(a), z3.fpIsNegative(b))),
        z3.Implies(z3.And(z3.Not(nan), z3.Or(z3.fpIsZero(a), z3.fpIsInf(b))), z3.fpIsZero(r)),
        z3.Implies(z3.And(z3.Not(nan), z3.Or(z3.fpIsInf(a), z3.fpIsZero(b))), z3.fpIsInf(r)),
        z3.Implies(b == fp(1.0), r == a),
        z3.Implies(z3.And(z3.Not(nan), z3.fpLEQ(z3.fpAbs(a), z3.fpAbs(b))), z3.fpLEQ(z3.fpAbs(r), fp(1.0))),
        z3.Implies(
            z3.And(*(z3.And(z3.fpGEQ(z3.fpAbs(x), fp(_TINY)), z3.fpLEQ(z3.fpAbs(x), fp(_HUGE))) for x in (a, b))),
            z3.And(z3.Not(z3.fpIsZero(r)), z3.Not(z3.fpIsInf(r))),
        ),
    ]


def libm_facts(name: str, args: tuple[z3.FPRef, ...], r: z3.FPRef) -> list[z3.BoolRef]:
    """What every libm within an ulp gives: NaN off the finite doubles (the scalar form's rule,
    numpy's too), sin and cos in [-1, 1] with the signs they have near 0, atan2 within [-pi, pi]."""
    x = args[0]
    finite = z3.Not(z3.Or(z3.fpIsNaN(x), z3.fpIsInf(x)))
    one = fp(1.0)
    if name == "atan2":
        y, xx = args
        nan = z3.Or(z3.fpIsNaN(y), z3.fpIsNaN(xx))
        return [nan == z3.fpIsNaN(r), z3.Implies(z3.Not(nan), z3.fpLEQ(z3.fpAbs(r), fp(math.pi)))]
    out = [z3.fpIsNaN(r) == z3.Not(finite)]
    if name in ("sin", "cos"):
        out.append(z3.Implies(finite, z3.fpLEQ(z3.fpAbs(r), one)))
    if name == "cos":
        out.append(z3.Implies(z3.fpLEQ(z3.fpAbs(x), fp(1.5)), z3.fpGT(r, fp(0.0))))
    if name in ("sin", "tan"):
        small = z3.fpLEQ(z3.fpAbs(x), fp(1.5))
        out += [
            z3.Implies(z3.And(small, z3.fpGT(x, fp(0.0))), z3.fpGT(r, fp(0.0))),
            z3.Implies(z3.And(small, z3.fpLT(x, fp(0.0))), z3.fpLT(r, fp(0.0))),
            z3.Implies(z3.fpIsZero(x), r == x),
        ]
    return out


__all__ = ["libm_facts", "product_facts", "quotient_facts", "sum_facts"]
