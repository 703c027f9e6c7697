#!/usr/bin/env python3
"""Homework problem 4 in Python: the hover LQR designed with SciPy, flown in Simbody.

1 take Ad, Bd (and the weights Qd, Rd) of the hover scene from hummingbird.analyze;
2 solve the discrete Riccati equation with scipy.linalg.solve_discrete_are and form Kd;
3 fly Kd as a Python controller, ubar = u_hover - Kd (x - x_hover);
4 check it is lqr_hover's flight (the plugin's Kd, SLICOT's) to 1e-12 in the final state, and write
  the six plots with Flight.save.

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/homework4.py [--out FOLDER]
"""
import argparse
import sys

import numpy as np
import scipy.linalg

import hummingbird as hb


class HoverLqr:
    """ubar = u_hover - Kd (x - x_hover), with yaw's difference wrapped to (-pi, pi]."""

    def __init__(self, Kd, x_hover, u_hover):
        self.Kd, self.x_hover, self.u_hover = Kd, x_hover, u_hover

    def update(self, t, x, ref):
        e = x - self.x_hover
        e[3] = np.remainder(e[3], 2 * np.pi)
        if e[3] > np.pi:
            e[3] -= 2 * np.pi
        return self.u_hover - self.Kd @ e


def design(a):
    """Kd = (R + Bd' P Bd)^-1 Bd' P Ad with P from SciPy's DARE solver."""
    P = scipy.linalg.solve_discrete_are(a.Ad, a.Bd, a.Qd, a.Rd)
    return np.linalg.solve(a.Rd + a.Bd.T @ P @ a.Bd, a.Bd.T @ P @ a.Ad)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="output/homework4_python", help="where the flight and plots go")
    args = parser.parse_args()

    scene = hb.load_scene("scenes/hover.yaml")
    a = hb.analyze(scene)
    Kd = design(a)
    print("Kd (SciPy) - Kd (lqr_hover's SLICOT): max |difference| = %.3g" % np.abs(Kd - a.Kd).max())
    eig = np.abs(np.linalg.eigvals(a.Ad - a.Bd @ Kd)).max()
    print("largest |eigenvalue| of Ad - Bd Kd: %.6f" % eig)

    mine = hb.fly(scene, HoverLqr(Kd, a.hover.x, a.hover.u))
    plugin = hb.fly(scene)  # controller.plugin: lqr_hover
    final = np.abs(mine.x[-1] - plugin.x[-1]).max()
    whole = np.abs(mine.x - plugin.x).max()
    print("final state: Python controller - lqr_hover: max |difference| = %.3g (whole flight %.3g)" % (final, whole))
    written = mine.save(args.out, plots=True)
    print("wrote %s/state.csv, summary.json%s" % (args.out, ", plots/ (the six plots)" if written["plots"] else ""))
    for w in written["warnings"]:
        print("warning:", w)
    ok = mine.ok and plugin.ok and eig < 1 and final <= 1e-12 and written["plots"]
    if not ok:
        print("homework4: FAILED (expected the same flight as lqr_hover to 1e-12, and the plots)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
