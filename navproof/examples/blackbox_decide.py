"""A hand-written Python version of the paper's controller (navproof's ``corrected`` tree, the
Pioneer P3-DX sonar ring of Table 1 and navproof's default parameters) as a black box:
``decide(readings, goal, pose) -> (v, omega)``.

Check it with ``navproof blackbox navproof/examples/blackbox_decide.py:decide``. It is written in
the plain arithmetic the symbolic mode runs on z3 values (assignments, ``if``, ``min``, ``abs``,
``math`` calls, module constants), so some properties are proved over every double, not tested.
"""

from __future__ import annotations

import math

# navproof's default parameters (spec.params.CORRECTED).
V_MAX = 0.3  # m/s
OMEGA_MAX = 0.523  # rad/s
ZONE = 0.4  # robot radius + security distance D_s, m
OP1 = 0.531261379372413  # corner clearance of the forward rectangle (Eq. 10), m
OP2 = 0.8107481727486391  # centre clearance of the forward rectangle (Eq. 11), m
DBAR = 0.3  # D-bar of Option 1, m
R_TH = 4.0  # readings are clipped at this echo distance, m
DMIN_BAR = 4.0  # Eq. 15's slow-down distance, m
GOAL_TOL = 0.05  # m
K_TURN = 1.0  # omega per radian of goal bearing in Forward, 1/s
V_BACK = 0.2  # backing-up speed as a fraction of the slowed-down forward speed
# Eq. 5 per sonar: D_i^2 = d^2 + K_i + 2 d C_i (the sonar's offset from the robot centre).
K = (0.023257000000000003, 0.027157, 0.027987999999999996, 0.028285000000000005,
     0.028285000000000005, 0.027987999999999996, 0.027157, 0.023257000000000003)  # fmt: skip
C = (0.1359859437281164, 0.16443343242548386, 0.16716915839961072, 0.16816552517324604,
     0.16816552517324604, 0.16716915839961072, 0.16443343242548386, 0.1359859437281164)  # fmt: skip
K0, K1, K2, K3, K4, K5, K6, K7 = K
C0, C1, C2, C3, C4, C5, C6, C7 = C


def decide(readings: tuple[float, ...], goal: tuple[float, float], pose: tuple[float, float, float]) -> tuple[float, float]:
    """(v, omega) from 8 raw sonar readings (m, sonar 0 leftmost), the goal (x, y) and the pose (x, y, theta)."""
    d0, d1, d2, d3, d4, d5, d6, d7 = readings
    gx, gy = goal
    x, y, th = pose
    # Any invalid reading (NaN, +-inf, negative) stops the robot.
    valid = 0.0 <= d0 < math.inf and 0.0 <= d1 < math.inf and 0.0 <= d2 < math.inf and 0.0 <= d3 < math.inf
    valid = valid and 0.0 <= d4 < math.inf and 0.0 <= d5 < math.inf and 0.0 <= d6 < math.inf and 0.0 <= d7 < math.inf
    if not valid:
        return 0.0, 0.0
    # Eq. 8: goal distance and bearing in the robot frame.
    dx = gx - x
    dy = gy - y
    rho = math.hypot(dx, dy)
    xi = math.atan2(dy, dx) - th
    if not (rho > GOAL_TOL) or not (abs(xi) <= 8.0):
        return 0.0, 0.0  # goal reached, or a broken localisation
    if xi > math.pi:
        xi = xi - 2.0 * math.pi
    if xi < -math.pi:
        xi = xi + 2.0 * math.pi
    # Eq. 5: echo distances from the robot centre, clipped at R_th.
    D0 = min(math.sqrt((d0 * d0 + K0) + (2.0 * d0) * C0), R_TH)
    D1 = min(math.sqrt((d1 * d1 + K1) + (2.0 * d1) * C1), R_TH)
    D2 = min(math.sqrt((d2 * d2 + K2) + (2.0 * d2) * C2), R_TH)
    D3 = min(math.sqrt((d3 * d3 + K3) + (2.0 * d3) * C3), R_TH)
    D4 = min(math.sqrt((d4 * d4 + K4) + (2.0 * d4) * C4), R_TH)
    D5 = min(math.sqrt((d5 * d5 + K5) + (2.0 * d5) * C5), R_TH)
    D6 = min(math.sqrt((d6 * d6 + K6) + (2.0 * d6) * C6), R_TH)
    D7 = min(math.sqrt((d7 * d7 + K7) + (2.0 * d7) * C7), R_TH)
    # Eq. 9: region minima (Table 1 shares sonars 2 and 5 between a side and the centre).
    DL = min(D0, D1, D2)
    DC = min(D2, D3, D4, D5)
    DR = min(D5, D6, D7)
    Dmin = min(DL, DC, DR)
    if Dmin < ZONE:
        return 0.0, 0.0
    forward_free = min(D1, D6) >= OP1 and DC >= OP2
    left_open = DL >= OP1
    right_open = DR >= OP1
    # state: 1 forward, 2 turn left, 3 turn right, 4 backward
    state = 4.0
    if forward_free:
        state = 1.0
        if min(DL, DR) > OP2:
            if DR > DL and DC < DR - DBAR:
                state = 3.0
            elif DL > DR and DC < DL - DBAR:
                state = 2.0
    elif left_open and right_open:
        if DR > DL:
            state = 3.0
        elif DL > DR:
            state = 2.0
    elif left_open:
        state = 2.0
    elif right_open:
        state = 3.0
    # Velocity law: Eq. 15's slow-down near obstacles, steer toward the goal in Forward.
    mu = Dmin / DMIN_BAR if Dmin < DMIN_BAR else 1.0
    v = 0.0
    omega = 0.0
    if state == 1.0:
        v = mu * V_MAX
        omega = K_TURN * xi
    if state == 2.0:
        omega = 0.5 * OMEGA_MAX
    if state == 3.0:
        omega = -0.5 * OMEGA_MAX
    if state == 4.0:
        v = -(V_BACK * (mu * V_MAX))
    # Output limiter: never exceed the bounds, never send a non-finite command.
    if not (abs(v) <= V_MAX):
        v = 0.0
    if omega > OMEGA_MAX:
        omega = OMEGA_MAX
    if omega < -OMEGA_MAX:
        omega = -OMEGA_MAX
    if not (abs(omega) <= OMEGA_MAX):
        omega = 0.0
    return v, omega
