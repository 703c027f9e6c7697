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

__all__ = [
    "Analysis", "Comparison", "Error", "Flight", "HoverPoint", "InputError", "OutputError",
    "PluginLoadError", "Scene", "Simulation", "analyze", "compare", "fly", "home", "load_scene",
    "parse_scene", "shipped", "sweep",
]
