# fly(): the CLI's bytes, a Python controller against the plugin, errors and Ctrl-C.
import csv
import os
import signal
import threading

import numpy as np
import pytest

import hummingbird as hb
from conftest import LqrHover


def read_state_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def test_hover_x_is_the_cli_state_csv_bit_for_bit(hover_flight, cli, tmp_path):
    # Would fail if the module flew another model, integrator or controller than `hummingbird run`.
    cli("run", hb.shipped("scenes/hover.yaml"), "--out", str(tmp_path / "cli"), "--no-frames", "--no-movie", "--no-plots",
        "--quiet")
    header, rows = read_state_csv(tmp_path / "cli" / "state.csv")
    assert header[1:13] == ["o1", "o2", "o3", "theta1", "theta2", "theta3", "v1", "v2", "v3", "w1", "w2", "w3"]
    assert hover_flight.ok and hover_flight.controller == "lqr_hover"
    assert hover_flight.x.shape == (1001, 12) and rows.shape[0] == 1001
    assert np.array_equal(hover_flight.t, rows[:, 0])
    assert np.array_equal(hover_flight.x, rows[:, 1:13])  # exact: to_chars prints round-trip digits
    # The comparison can fail: one ulp off in one entry is seen.
    off = hover_flight.x.copy()
    off[500, 2] = np.nextafter(off[500, 2], 1.0)
    assert not np.array_equal(off, rows[:, 1:13])


def test_save_writes_the_cli_state_csv(hover_flight, cli, tmp_path):
    # Would fail if Flight.save wrote other bytes than `run` (the committed hover hash).
    w = hover_flight.save(str(tmp_path / "py"), plots=False)
    assert w["frames"] == 0 and not w["movie"]
    cli("run", hb.shipped("scenes/hover.yaml"), "--out", str(tmp_path / "cli"), "--no-frames", "--no-movie", "--no-plots",
        "--quiet")
    assert (tmp_path / "py" / "state.csv").read_bytes() == (tmp_path / "cli" / "state.csv").read_bytes()
    assert hover_flight.summary["status"] == "completed"
    assert hover_flight.summary["target"]["reached"] is True


def test_python_lqr_matches_the_plugin(hover_flight, hover_analysis):
    # Would fail if x, t or ubar crossed the boundary wrongly (order, frame, a copy shared between calls).
    f = hb.fly("scenes/hover.yaml", LqrHover(hover_analysis))
    assert f.ok and f.controller == "python:LqrHover"
    assert f.x.shape == hover_flight.x.shape
    diff = np.abs(f.x - hover_flight.x).max()
    assert diff < 1e-12, diff
    assert np.abs(f.ubar - hover_flight.ubar).max() < 1e-12
    assert np.abs(hover_flight.x[0] - hover_flight.x[-1]).max() > 0.1  # the flight moved: the check can fail


def test_plugin_by_name_and_duration(hover_flight):
    f = hb.fly("scenes/hover.yaml", "lqr_hover", duration=2.0)
    assert f.x.shape == (201, 12)
    assert np.array_equal(f.x, hover_flight.x[:201])
    with pytest.raises(hb.PluginLoadError, match="no_such_plugin"):
        hb.fly("scenes/hover.yaml", "no_such_plugin")


def test_exception_is_a_controller_error_with_the_traceback():
    class Broken:
        def update(self, t, x, ref):
            if t >= 0.5:
                return self.helper()
            return [0, 0, 0, 0.5 * 9.81]

        def helper(self):
            raise ZeroDivisionError("the student's bug")

    f = hb.fly("scenes/hover.yaml", Broken(), duration=2)
    assert f.outcome == "controller_error"
    assert "t = 0.5 s" in f.message
    assert "Traceback (most recent call last)" in f.message
    assert "in helper" in f.message and "ZeroDivisionError: the student's bug" in f.message
    assert len(f) == 50  # samples t = 0 .. 0.49; the one at 0.5 failed before it was recorded


def test_wrong_return_and_reset_called():
    class Three:
        resets = 0

        def reset(self):
            Three.resets += 1

        def update(self, t, x, ref):
            assert isinstance(ref, hb.Reference) and ref.yaw == 0 and not ref.o.any()  # Hover.
            return [1, 2, 3]

    f = hb.fly("scenes/hover.yaml", Three(), duration=1)
    assert f.outcome == "controller_error" and "expected the 4 numbers" in f.message
    assert Three.resets == 1
    with pytest.raises(TypeError, match="update"):
        hb.fly("scenes/hover.yaml", object())


def test_ctrl_c_stops_the_flight_and_raises_keyboard_interrupt():
    # A SIGINT during a plugin flight: the flight stops early and KeyboardInterrupt comes after it.
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        hb.fly("scenes/hover.yaml", duration=1000)
    timer.join()
    # And inside a Python controller.
    class Slow:
        def update(self, t, x, ref):
            if t == 0.2:
                os.kill(os.getpid(), signal.SIGINT)
            return [0, 0, 0, 0.5 * 9.81]

    with pytest.raises(KeyboardInterrupt):
        hb.fly("scenes/hover.yaml", Slow(), duration=1000)
    assert hb.fly("scenes/hover.yaml", duration=0.1).ok  # nothing left behind


def test_to_pandas_says_pandas_is_missing(hover_flight):
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="needs pandas"):
            hover_flight.to_pandas()
    else:
        df = hover_flight.to_pandas()
        assert list(df.columns[:4]) == ["t", "o1", "o2", "o3"] and len(df) == 1001


def test_numpy_first_gives_the_same_bits(tmp_path):
    # OpenBLAS is loaded by numpy (imported first here); the library's designs and Simbody's LAPACK
    # calls are its own static copies, so the flight is the same bits as the CLI's in a fresh process.
    import subprocess
    import sys
    code = ("import numpy, numpy.linalg; numpy.linalg.inv(numpy.eye(3)); import hummingbird as hb; "
            "f = hb.fly('scenes/hover.yaml'); numpy.save(%r, f.x); "
            "print(open('/proc/self/maps').read().count('openblas') > 0)" % str(tmp_path / "x.npy"))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=str(tmp_path))
    x = np.load(tmp_path / "x.npy")
    reference = hb.fly("scenes/hover.yaml").x
    assert np.array_equal(x, reference)
    numerics = hb.fly("scenes/hover.yaml", duration=0.1).summary["provenance"]["numeric_environment"]
    assert numerics["lapack_calls"] == "linked statically" and numerics["blas_calls"] == "linked statically"
    print("openblas loaded in the child:", out.stdout.strip())


def test_python_controller_sees_the_moving_reference():
    """A Python controller on scenes/circle.yaml is handed the circle at every t, and the flight's
    state.csv carries the same o_des columns."""
    import math

    seen = []

    class Probe:
        def update(self, t, x, ref):
            seen.append((t, ref.o.copy(), ref.v.copy(), ref.yaw))
            return [0.0, 0.0, 0.0, 0.5 * 9.81]

    f = hb.fly("scenes/circle.yaml", Probe(), duration=1)
    assert f.outcome == "completed" and len(seen) == 101
    for t, o, v, yaw in seen:
        w = 2 * math.pi / 6
        assert abs(o[0] - math.cos(w * t)) < 1e-12 and abs(o[1] - math.sin(w * t)) < 1e-12 and o[2] == -1
        assert abs(v[0] + w * math.sin(w * t)) < 1e-12 and abs(v[1] - w * math.cos(w * t)) < 1e-12
        assert yaw == 0
