# The pytest suite of the Python module: HB_BUILD (the build tree; default ../../build) gives the
# `hummingbird` executable the CLI comparisons fly, and its python/ folder must be on PYTHONPATH (ctest
# sets both). Without numpy or without the module the whole suite is skipped with a visible reason.
import os
import subprocess

import pytest

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("HB_BUILD", os.path.join(SOURCE, "build"))

np = pytest.importorskip("numpy", reason="numpy is not installed for this python (Debian: python3-numpy)")
hb = pytest.importorskip("hummingbird", reason="the hummingbird module is not built (needs pybind11-dev) "
                         "or build/python is not on PYTHONPATH")


@pytest.fixture(scope="session")
def cli():
    """Runs the hummingbird executable of the build tree; returns its CompletedProcess."""
    exe = os.path.join(BUILD, "hummingbird")

    def run(*args, check=True):
        return subprocess.run([exe, *args], capture_output=True, text=True, check=check)

    return run


@pytest.fixture(scope="session")
def hover_flight():
    return hb.fly(hb.load_scene("scenes/hover.yaml"))


@pytest.fixture(scope="session")
def hover_analysis():
    return hb.analyze("scenes/hover.yaml")


class LqrHover:
    """lqr_hover again in Python: ubar = u_hover - Kd (x - x_hover), yaw's difference wrapped."""

    def __init__(self, analysis):
        self.Kd = analysis.Kd
        self.x_hover = analysis.hover.x
        self.u_hover = analysis.hover.u

    def update(self, t, x, ref):
        e = x - self.x_hover
        e[3] = np.remainder(e[3], 2 * np.pi)
        if e[3] > np.pi:
            e[3] -= 2 * np.pi
        return self.u_hover - self.Kd @ e
