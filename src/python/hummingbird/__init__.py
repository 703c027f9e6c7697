"""Hummingbird: the AscTec Hummingbird quadrotor of AE483 Homework 2, flown in Simbody.

    import hummingbird as hb
    scene = hb.load_scene("scenes/hover.yaml")
    flight = hb.fly(scene)                 # the scene's controller; flight.x is (N, 12)
    flight = hb.fly(scene, MyController()) # any object with update(t, x, ref) -> 4 numbers
    a = hb.analyze(scene)                  # W, det_W, hover, Ac, Bc, Ad, Bd, Kd
    c = hb.compare(scene, mode="closed-loop")
    results = hb.sweep("sweeps/tiny.yaml", jobs=2)
    sim = hb.Simulation(scene); x = sim.reset(); x, info = sim.step(ubar)

Every function binds libhummingbird's C++ API (src/api/hummingbird/api.h); docs/python.md has it all.
"""
from typing import Any, NamedTuple

from ._hummingbird import (  # noqa: F401
    Analysis,
    Comparison,
    Error,
    Flight,
    HoverPoint,
    InputError,
    OutputError,
    PluginLoadError,
    Scene,
    Simulation,
    __version__,
    analyze,
    compare,
    fly,
    home,
    load_scene,
    parse_scene,
    shipped,
    sweep,
)


class Reference(NamedTuple):
    """The flight's reference at time t, as update(t, x, ref) receives it (frame 0, z down, SI units).

    o, v, a, jerk, snap: numpy arrays of 3 (m, m/s, m/s^2, m/s^3, m/s^4); yaw (rad), yaw_rate
    (rad/s), yaw_acceleration (rad/s^2). Hover at the origin with yaw 0 when the scene has no
    reference: section (docs/references.md).
    """

    o: Any
    v: Any
    a: Any
    jerk: Any
    snap: Any
    yaw: float
    yaw_rate: float
    yaw_acceleration: float


__all__ = [
    "Reference",
    "Analysis", "Comparison", "Error", "Flight", "HoverPoint", "InputError", "OutputError",
    "PluginLoadError", "Scene", "Simulation", "analyze", "compare", "fly", "home", "load_scene",
    "parse_scene", "shipped", "sweep",
]
