# Type stubs of the hummingbird module (the compiled hummingbird._hummingbird), for editors and
# type checkers. Units and frames: docs/python.md and each function's docstring.
import os
from typing import Any, Dict, Optional, Protocol, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Array = npt.NDArray[np.float64]
PathLike = Union[str, "os.PathLike[str]"]

class Error(Exception): ...

class InputError(Error, ValueError):
    file: str
    key: str
    line: int
    column: int
    expected: str

class PluginLoadError(Error): ...
class OutputError(Error, OSError): ...

class Reference(Tuple[Array, Array, Array, Array, Array, float, float, float]):
    o: Array
    v: Array
    a: Array
    jerk: Array
    snap: Array
    yaw: float
    yaw_rate: float
    yaw_acceleration: float

class ControllerLike(Protocol):
    def update(self, t: float, x: Array, ref: Reference) -> Sequence[float]: ...

class Scene:
    def __init__(self, path: PathLike) -> None: ...
    def set(self, key: str, value: Union[float, int, bool, str]) -> None: ...
    def copy(self) -> "Scene": ...
    @property
    def path(self) -> str: ...
    @property
    def yaml(self) -> str: ...
    @property
    def duration(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def samples(self) -> int: ...
    @property
    def controller(self) -> str: ...
    @property
    def x0(self) -> Array: ...

SceneArg = Union[Scene, PathLike]
ControllerArg = Union[None, PathLike, ControllerLike, type]

class Flight:
    t: Array
    x: Array
    y: Array
    ubar: Array
    u: Array
    s: Array
    sigma: Array
    summary: Dict[str, Any]
    @property
    def outcome(self) -> str: ...
    @property
    def message(self) -> str: ...
    @property
    def ok(self) -> bool: ...
    @property
    def controller(self) -> str: ...
    def save(self, folder: str, frames: bool = False, movie: bool = False, plots: bool = True) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def __len__(self) -> int: ...

class HoverPoint:
    x: Array
    u: Array
    s: Array
    sigma: Array
    feasible: bool

class Analysis:
    W: Array
    W_inv: Array
    det_W: float
    hover: HoverPoint
    Ac: Array
    Bc: Array
    Ad: Array
    Bd: Array
    Kd: Array
    P: Array
    Qd: Array
    Rd: Array
    dt: float
    def to_dict(self) -> Dict[str, Any]: ...

class Comparison:
    mode: str
    status: str
    message: str
    tolerance: float
    passed: bool
    max_error: Dict[str, float]
    t_max_error: Dict[str, float]
    t: Array
    errors: Array

class Simulation:
    def __init__(self, scene: SceneArg) -> None: ...
    def reset(self, seed: Optional[int] = None) -> Array: ...
    def step(self, ubar: Sequence[float]) -> Tuple[Array, Dict[str, Any]]: ...
    @property
    def t(self) -> float: ...
    @property
    def done(self) -> bool: ...
    @property
    def x(self) -> Array: ...
    @property
    def dt(self) -> float: ...
    @property
    def index(self) -> int: ...

def load_scene(path: PathLike) -> Scene: ...
def parse_scene(yaml_text: str, path: str = "<string>") -> Scene: ...
def shipped(path: str) -> str: ...
def home() -> str: ...
def fly(scene: SceneArg, controller: ControllerArg = None, duration: Optional[float] = None,
        frames: bool = False) -> Flight: ...
def analyze(scene: SceneArg) -> Analysis: ...
def compare(scene: SceneArg, controller: ControllerArg = None, mode: str = "replay",
            tolerance: float = 1e-6) -> Comparison: ...
def sweep(sweep: Union[PathLike, Dict[str, Any]], *, jobs: int = 0, progress: bool = True,
          out: Optional[str] = None, resume: bool = False, keep: str = "failures", force: bool = False,
          controller: None = None) -> Any: ...
