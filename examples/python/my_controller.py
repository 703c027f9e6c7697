#!/usr/bin/env python3
"""A controller of your own, in Python: edit MyController.update, then run this file.

1 fly it on the hover scene (Simbody, the mixer's bound, the same flight `hummingbird run` flies);
2 compare it closed loop against the hand-derived ODEs of homework problem 2;
3 sweep it over initial roll angles, one flight at a time (hummingbird.sweep flies plugins on threads
  of its own and refuses a Python controller, so a Python loop over fly does the sweep).

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/my_controller.py [--out FOLDER]
"""
import argparse
import sys

import numpy as np

import hummingbird as hb


class MyController:
    """A PD hover controller on position and attitude; ubar = (u1, u2, u3 in N m, u4 in N)."""

    def __init__(self, scene_path="scenes/hover.yaml"):
        a = hb.analyze(scene_path)
        self.u_hover = a.hover.u          # (0, 0, 0, m g)
        self.m_g = a.hover.u[3]
        self.reset()

    def reset(self):
        """Called once before each flight: clear any memory here."""
        self.samples = 0

    def update(self, t, x, ref):
        """x = (o, theta, v, w): o in m (frame 0, z down), theta = (yaw, pitch, roll) in rad,
        v in m/s (frame 0), w in rad/s (frame 1). ref: the flight's reference (None for now)."""
        self.samples += 1
        o, theta, v, w = x[0:3], x[3:6], x[6:9], x[9:12]
        # Tilt toward the origin: the thrust (along -z of frame 1) leans to -x with positive pitch and to
        # +y with positive roll, so a desired pitch and roll from the position error, then attitude PD.
        pitch_des = np.clip(0.3 * o[0] + 0.5 * v[0], -0.3, 0.3)
        roll_des = np.clip(-(0.3 * o[1] + 0.5 * v[1]), -0.3, 0.3)
        u1 = -0.2 * (theta[2] - roll_des) - 0.04 * w[0]
        u2 = -0.2 * (theta[1] - pitch_des) - 0.04 * w[1]
        u3 = -0.02 * theta[0] - 0.005 * w[2]
        u4 = self.m_g + 4.0 * o[2] + 3.0 * v[2]  # z down: below the target, push harder
        return [u1, u2, u3, u4]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="output/my_controller", help="where the flight is written")
    args = parser.parse_args()

    scene = hb.load_scene("scenes/hover.yaml")
    flight = hb.fly(scene, MyController())
    print("flight: %s, final |o| = %.4f m" % (flight.outcome, np.linalg.norm(flight.x[-1, 0:3])))
    flight.save(args.out, plots=False)

    c = hb.compare(scene, MyController, mode="closed-loop")
    print("closed-loop comparison: %s, max errors %s" % ("passed" if c.passed else "FAILED",
                                                          {k: "%.2g" % v for k, v in c.max_error.items()}))

    print("sweep of the initial roll (one flight at a time):")
    settled = 0
    for roll in (-30, -15, 0, 15, 30):
        s = scene.copy()
        s.set("initial_state.theta_deg[2]", roll)
        s.set("simulation.duration", 5)
        f = hb.fly(s, MyController())
        err = np.linalg.norm(f.x[-1, 0:3])
        settled += f.ok and err < 0.1
        print("  roll %+3d deg: %s, final |o| = %.4f m" % (roll, f.outcome, err))
    ok = flight.ok and c.passed and settled == 5
    print("my_controller: %s" % ("OK" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
