# load_scene / Scene.set: the sweep's key syntax and the scene's validation, errors with file/key/line.
import pytest

import hummingbird as hb


def test_set_changes_the_flight():
    s = hb.load_scene("scenes/hover.yaml")
    s.set("initial_state.theta_deg[1]", 30)
    s.set("simulation.duration", "2")
    assert s.duration == 2.0 and s.samples == 201
    assert abs(s.x0[4] - 0.5235987755982988) < 1e-15
    f = hb.fly(s)
    assert f.ok and abs(f.x[0, 4] - 0.5235987755982988) < 1e-15


def test_set_errors_name_file_key_and_line():
    s = hb.load_scene("scenes/hover.yaml")
    with pytest.raises(hb.InputError) as e:
        s.set("vehicle.m", -1)
    assert e.value.key == "vehicle.m" and e.value.file.endswith("hover.yaml")
    assert isinstance(e.value, ValueError) and isinstance(e.value, hb.Error)
    with pytest.raises(hb.InputError) as e:
        s.set("simulation.durration", 3)
    assert "durration" in str(e.value)
    assert s.duration == 10.0  # unchanged after a refused edit


def test_load_errors():
    with pytest.raises(hb.InputError) as e:
        hb.parse_scene("simulation:\n  duration: -1\n", "bad.yaml")
    assert e.value.file == "bad.yaml" and e.value.line == 2 and e.value.key == "simulation.duration"
    with pytest.raises(hb.InputError):
        hb.load_scene("/no/such/scene.yaml")


def test_output_error(hover_flight):
    with pytest.raises(hb.OutputError):
        hover_flight.save("/proc/no/such/folder", plots=False)
