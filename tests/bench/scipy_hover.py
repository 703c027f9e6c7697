#!/usr/bin/python3
"""The homework-4 hover flight as a student would write it in SciPy: the yardstick for the speed of a
whole `hummingbird run scenes/hover.yaml --no-frames --no-movie --no-plots` process (docs/performance.md,
"Performance"). The same vehicle, LQR design (forward-Euler discretization, Bryson weights, dare),
sample-and-hold at dt = 0.01 s with the bounding of s, and the twelve Euler-angle ODEs integrated with
solve_ivp (RK45, rtol = atol = 1e-9) over each period for 10 s; writes the state to a CSV as `run`
writes state.csv. Run: /usr/bin/python3 tests/bench/scipy_hover.py OUT.csv (Debian's python3-scipy).
"""
import sys

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import solve_discrete_are

m, g, l, kF, kM, sigma_max = 0.5, 9.81, 0.5, 1e-5, 1e-7, 1000.0
J = np.diag([3.65e-3, 3.68e-3, 7.03e-3])
J_inv = np.linalg.inv(J)
# u = W s, plus layout: rotors 1 (+x, ccw), 2 (+y, cw), 3 (-x, ccw), 4 (-y, cw); frame 1 z down.
W = np.array([[0, -l * kF, 0, l * kF],
              [l * kF, 0, -l * kF, 0],
              [kM, -kM, kM, -kM],
              [kF, kF, kF, kF]])
W_inv = np.linalg.inv(W)
dt, duration = 0.01, 10.0


def R_ZYX(t1, t2, t3):
    c1, s1, c2, s2, c3, s3 = np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2), np.cos(t3), np.sin(t3)
    return np.array([[c1 * c2, c1 * s2 * s3 - s1 * c3, c1 * s2 * c3 + s1 * s3],
                     [s1 * c2, s1 * s2 * s3 + c1 * c3, s1 * s2 * c3 - c1 * s3],
                     [-s2, c2 * s3, c2 * c3]])


def f(t, x, u):
    theta, v, w = x[3:6], x[6:9], x[9:12]
    c2, s2, c3, s3 = np.cos(theta[1]), np.sin(theta[1]), np.cos(theta[2]), np.sin(theta[2])
    S = np.array([[0, s3, c3], [0, c2 * c3, -c2 * s3], [c2, s2 * s3, s2 * c3]]) / c2
    vdot = (R_ZYX(*theta) @ np.array([0, 0, -u[3]]) + np.array([0, 0, m * g])) / m
    wdot = J_inv @ (u[:3] - np.cross(w, J @ w))
    return np.concatenate([v, S @ w, vdot, wdot])


# Linearization at hover with zero yaw (homework 3), then forward Euler and the discrete LQR.
Ac = np.zeros((12, 12))
Ac[0:3, 6:9] = np.eye(3)
Ac[3:6, 9:12] = np.array([[0, 0, 1], [0, 1, 0], [1, 0, 0]])
Ac[6, 4], Ac[7, 5] = -g, g
Bc = np.zeros((12, 4))
Bc[8, 3] = -1 / m
Bc[9:12, 0:3] = J_inv
Ad, Bd = np.eye(12) + Ac * dt, Bc * dt
Qd = np.diag([1 / 0.3**2] * 6 + [1.0] * 3 + [1 / 3.0**2] * 3)
Rd = np.diag([1 / 0.1**2] * 3 + [1 / 2.0**2])
P = solve_discrete_are(Ad, Bd, Qd, Rd)
Kd = np.linalg.solve(Rd + Bd.T @ P @ Bd, Bd.T @ P @ Ad)
u_eq = np.array([0, 0, 0, m * g])

x = np.array([0.5, -0.5, -0.5, -np.pi / 4, np.pi / 6, np.pi / 12, 0, 0, 0, 0, 0, 0])
rows = []
for i in range(int(round(duration / dt)) + 1):
    t = i * dt
    s = np.clip(W_inv @ (u_eq - Kd @ x), 0, sigma_max**2)
    u = W @ s
    rows.append(np.concatenate([[t], x, u, np.sqrt(s)]))
    if i * dt >= duration - 1e-12:
        break
    x = solve_ivp(f, (t, t + dt), x, args=(u,), method="RK45", rtol=1e-9, atol=1e-9).y[:, -1]
np.savetxt(sys.argv[1] if len(sys.argv) > 1 else "scipy_hover.csv", np.array(rows), delimiter=",",
           header="t,o1,o2,o3,theta1,theta2,theta3,v1,v2,v3,w1,w2,w3,u1,u2,u3,u4,sigma1,sigma2,sigma3,sigma4",
           comments="", fmt="%.17g")
