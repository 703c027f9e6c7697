# analyze, compare, Simulation and sweep against the library's other front end, the CLI.
import json
import os

import numpy as np
import pytest

import hummingbird as hb
from conftest import LqrHover


def test_analyze_equals_the_cli(hover_analysis, cli):
    # Would fail if a matrix crossed transposed or from another design than `hummingbird analyze`'s.
    j = json.loads(cli("analyze", hb.shipped("scenes/hover.yaml"), "--json").stdout)
    a = hover_analysis
    assert a.Kd.shape == (4, 12) and a.Ad.shape == (12, 12) and a.Bd.shape == (12, 4)
    assert json.dumps(a.to_dict(), sort_keys=True) == json.dumps(j, sort_keys=True)
    for name in ["W", "W_inv", "Ac", "Bc", "Ad", "Bd", "Kd", "Qd", "Rd"]:
        assert np.array_equal(getattr(a, name), np.array(j[name])), name  # JSON prints round-trip digits
    assert a.det_W == j["det_W"] and a.dt == j["dt"]
    assert np.array_equal(a.hover.u, j["hover"]["u"]) and np.array_equal(a.hover.sigma, j["hover"]["sigma"])
    bad = a.Kd.copy()
    bad[0, 0] = np.nextafter(bad[0, 0], np.inf)
    assert not np.array_equal(bad, np.array(j["Kd"]))  # the comparison can fail
    assert np.linalg.det(a.W) == pytest.approx(a.det_W, rel=1e-12)
    assert np.allclose(a.W @ a.W_inv, np.eye(4), atol=1e-12)
    assert a.hover.u[3] > 0 and np.allclose(a.hover.u[:3], 0) and a.hover.feasible
    assert np.allclose(a.W @ a.hover.s, a.hover.u, rtol=1e-12)
    # Kd stabilizes (Ad - Bd Kd): the check can fail with Kd = 0 (a double integrator).
    assert np.abs(np.linalg.eigvals(a.Ad - a.Bd @ a.Kd)).max() < 1
    assert np.abs(np.linalg.eigvals(a.Ad)).max() >= 1


def test_compare_passes_and_can_fail(hover_analysis):
    c = hb.compare("scenes/hover.yaml", mode="replay")
    assert c.passed and c.status == "completed" and c.errors.shape[1] == 4
    assert max(c.max_error.values()) < 1e-6
    tight = hb.compare("scenes/hover.yaml", mode="replay", tolerance=1e-300)
    assert not tight.passed
    class HoverLqr(LqrHover):  # a class: compare makes one per side
        def __init__(self):
            super().__init__(hover_analysis)

    closed = hb.compare("scenes/hover.yaml", HoverLqr, mode="closed-loop")
    assert closed.passed, closed.max_error
    plugin = hb.compare("scenes/hover.yaml", mode="closed-loop")
    for k in plugin.max_error:
        assert closed.max_error[k] == pytest.approx(plugin.max_error[k], rel=1e-6, abs=1e-13)
    with pytest.raises(hb.InputError):
        hb.compare("scenes/hover.yaml", mode="sideways")


def test_simulation_steps_equal_the_flight(hover_flight, hover_analysis):
    # Would fail if a step held ubar other than the flight loop does, or reset() left state behind.
    sim = hb.Simulation("scenes/hover.yaml")
    c = LqrHover(hover_analysis)
    for episode in range(2):
        x = sim.reset()
        xs = [x]
        while not sim.done:
            x, info = sim.step(c.update(sim.t, x, None))
            xs.append(x)
        assert info["truncated"] and not info["terminated"] and info["outcome"] == "completed"
        xs = np.array(xs)
        assert xs.shape == hover_flight.x.shape
        assert np.abs(xs - hover_flight.x).max() < 1e-12
    with pytest.raises(RuntimeError, match="reset"):
        sim.step([0, 0, 0, 1])


def test_simulation_ends_on_a_crash():
    sim = hb.Simulation("scenes/hover.yaml")
    sim.reset(seed=3)
    info = {}
    while not sim.done:
        _, info = sim.step([0, 0, 0, 0])  # rotors off: it falls
    assert info["terminated"] or info["truncated"]
    assert sim.t > 0


def test_small_sweep(tmp_path):
    r = hb.sweep("sweeps/tiny.yaml", jobs=2, progress=False, out=str(tmp_path / "tiny"))
    assert isinstance(r, dict) or hasattr(r, "columns")
    assert list(r["index"]) == list(range(9))
    assert r["initial_state.theta_deg[2]"].dtype == np.float64
    assert set(r["status"]) == {"completed"}
    assert os.path.exists(tmp_path / "tiny" / "results.csv")
    d = {"name": "two", "scene": "scenes/hover.yaml",
         "vary": [{"key": "initial_state.theta_deg[1]", "grid": {"from": 0, "to": 10, "count": 2}}],
         "success": {"position": 0.5, "angle": 0.2, "by": 5}}
    r2 = hb.sweep(d, jobs=1, progress=False, out=str(tmp_path / "two"))
    assert list(r2["initial_state.theta_deg[1]"]) == [0.0, 10.0]
    with pytest.raises(ValueError, match="cannot be swept"):
        hb.sweep("sweeps/tiny.yaml", controller=LqrHover)


def test_ctrl_c_stops_a_sweep_and_a_comparison(tmp_path):
    # Would hang for minutes (or return) if the watching thread did not turn SIGINT into a stop.
    import signal
    import threading
    import time
    for call in (lambda: hb.sweep("sweeps/roa_tilt.yaml", jobs=2, progress=False, out=str(tmp_path / "roa")),
                 lambda: hb.compare("scenes/hover.yaml", mode="closed-loop", tolerance=1)):
        timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            call()
            time.sleep(5)  # a call that ended before the signal: the sleep gets it
        timer.join()
        assert time.monotonic() - start < 5
    assert hb.compare("scenes/hover.yaml", mode="replay").passed  # no stop request left behind
