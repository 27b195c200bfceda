"""Exact arc integration of Eq. 2 against the closed form, numerical integration and itself."""

from __future__ import annotations

import math

from hypothesis import assume, given
from hypothesis import strategies as st

from nav_impl.sim.kinematics import arc_pose, point_speed_bound, wrap
from proofs.fuzz.strategies import commands, poses

ang = st.floats(-math.pi, math.pi, allow_nan=False)
vel = st.floats(-1.0, 1.0, allow_nan=False)
rate = st.floats(-2.0, 2.0, allow_nan=False)
dur = st.floats(0.0, 2.0, allow_nan=False)


@given(pose=poses(), cmd=commands(), t=dur)
def test_matches_textbook_closed_form(pose: tuple[float, float, float], cmd: tuple[float, float], t: float) -> None:
    """For omega != 0 the pose is x + (v/w)(sin(th + w t) - sin th), y - (v/w)(cos(th + w t) - cos th)."""
    (x, y, th), (v, w) = pose, cmd
    assume(abs(w) > 1e-2)
    X, Y, TH = arc_pose((x, y, th), v, w, t)
    r = v / w
    assert math.isclose(X, x + r * (math.sin(th + w * t) - math.sin(th)), abs_tol=1e-12)
    assert math.isclose(Y, y - r * (math.cos(th + w * t) - math.cos(th)), abs_tol=1e-12)
    assert TH == th + w * t


@given(pose=poses(), v=vel, t=dur)
def test_zero_rate_is_a_straight_line(pose: tuple[float, float, float], v: float, t: float) -> None:
    """omega = 0 moves v t along the heading, heading unchanged."""
    x, y, th = pose
    X, Y, TH = arc_pose((x, y, th), v, 0.0, t)
    assert math.isclose(X, x + v * t * math.cos(th), abs_tol=1e-12)
    assert math.isclose(Y, y + v * t * math.sin(th), abs_tol=1e-12)
    assert TH == th


@given(th=ang, v=vel, w=rate, t1=dur, t2=dur)
def test_arcs_compose(th: float, v: float, w: float, t1: float, t2: float) -> None:
    """Driving t1 then t2 with the same command is driving t1 + t2."""
    a = arc_pose(arc_pose((0.0, 0.0, th), v, w, t1), v, w, t2)
    b = arc_pose((0.0, 0.0, th), v, w, t1 + t2)
    assert all(math.isclose(p, q, abs_tol=1e-12) for p, q in zip(a, b))


@given(th=ang, v=vel, w=rate)
def test_matches_fine_numerical_integration(th: float, v: float, w: float) -> None:
    """RK4 on Eq. 2 with 400 steps over one control period agrees with the exact arc."""
    t, n = 0.1, 400
    x, y, h = 0.0, 0.0, th
    dt = t / n
    for _ in range(n):

        def f(hh: float) -> tuple[float, float, float]:
            return v * math.cos(hh), v * math.sin(hh), w

        k1 = f(h)
        k2 = f(h + dt / 2 * k1[2])
        k3 = f(h + dt / 2 * k2[2])
        k4 = f(h + dt * k3[2])
        x += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        y += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        h += dt * w
    X, Y, _ = arc_pose((0.0, 0.0, th), v, w, t)
    assert math.isclose(X, x, abs_tol=1e-12) and math.isclose(Y, y, abs_tol=1e-12)


@given(th=ang, v=vel, w=rate, t=dur, bx=st.floats(-0.3, 0.3), by=st.floats(-0.3, 0.3))
def test_body_points_obey_the_speed_bound(th: float, v: float, w: float, t: float, bx: float, by: float) -> None:
    """A body point within reach r moves at most (|v| + |omega| r) t in time t."""
    x0, y0, _ = arc_pose((0.0, 0.0, th), v, w, 0.0)
    X, Y, TH = arc_pose((0.0, 0.0, th), v, w, t)
    p0 = (x0 + bx * math.cos(th) - by * math.sin(th), y0 + bx * math.sin(th) + by * math.cos(th))
    p1 = (X + bx * math.cos(TH) - by * math.sin(TH), Y + bx * math.sin(TH) + by * math.cos(TH))
    bound = point_speed_bound(v, w, math.hypot(bx, by)) * t
    assert math.dist(p0, p1) <= bound + 1e-12


def test_wrap_range() -> None:
    """wrap maps angles into (-pi, pi] and keeps pi itself."""
    assert wrap(math.pi) == math.pi and wrap(-math.pi) == math.pi and math.isclose(wrap(3 * math.pi / 2), -math.pi / 2)
