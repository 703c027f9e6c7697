#!/usr/bin/env python3
"""The cost of a Python controller: a 10 s hover flight (scenes/hover.yaml, 1001 samples) flown with
lqr_hover written in Python (Kd from hummingbird.analyze) against the same flight with the C++ plugin.

Paired runs in one process, alternating which goes first; prints each side's median wall time and the
ratio of the medians (target: at most 1.5). The two flights are checked to agree to 1e-12.

Run: PYTHONPATH=build/python /usr/bin/python3 tests/bench/python_controller.py [--runs 10]
"""
import argparse
import statistics
import time

import numpy as np

import hummingbird as hb


class LqrHover:
    def __init__(self, a):
        self.Kd, self.x_hover, self.u_hover = a.Kd, a.hover.x, a.hover.u

    def update(self, t, x, ref):
        e = x - self.x_hover
        e[3] = (e[3] + np.pi) % (2 * np.pi) - np.pi
        return self.u_hover - self.Kd @ e


def timed(scene, controller):
    start = time.perf_counter()
    f = hb.fly(scene, controller)
    return time.perf_counter() - start, f


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10)
    args = parser.parse_args()
    scene = hb.load_scene("scenes/hover.yaml")
    python = LqrHover(hb.analyze(scene))
    timed(scene, None), timed(scene, python)  # warm up: plugin loaded, caches filled
    plugin_s, python_s = [], []
    for i in range(args.runs):
        order = [(None, plugin_s), (python, python_s)]
        for controller, times in order if i % 2 == 0 else order[::-1]:
            dt, f = timed(scene, controller)
            times.append(dt)
    assert np.abs(timed(scene, python)[1].x - timed(scene, None)[1].x).max() < 1e-12
    p, q = statistics.median(plugin_s), statistics.median(python_s)
    print("10 s hover, %d paired runs: C++ plugin %.1f ms, Python controller %.1f ms (medians); ratio %.3f"
          % (args.runs, 1e3 * p, 1e3 * q, q / p))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
