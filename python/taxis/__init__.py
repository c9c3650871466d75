"""taxis from Python: the agent-particle taxis model of libtaxis, driven from
NumPy and Jupyter.

    import taxis
    scene = taxis.Scene("scenes/default.yaml", set={"agents.count": 600})
    sim = taxis.Sim(scene)
    sim.step(50)              # bit for bit the command's state after step 50
    sim.positions             # (N, 2) float64 (a copy)
    img = sim.render(width=512, height=512)   # (H, W, 3) uint8
    series = taxis.run("scenes/default.yaml", out="out/x", set={"time.steps": 20})

Scene (parameters by dotted key), Sim (a simulation in this process),
run / sweep (the command's runs and sweeps), load_run (a run's folder),
SceneError / SimError. docs/PYTHON.md has the rest.

The package finds libtaxis at import (taxis.library_path): TAXIS_LIBRARY,
else the library installed beside it, else pkg-config's taxis, else the
build/ folder of the taxis source tree around it or the current directory.
"""

from . import _lib
from ._lib import (E_HOOK, E_IO, E_KEY, E_NOMEM, E_VALUE, ERROR, INTERRUPTED, OK,
                   LibraryNotFound)
from .errors import SceneError, SimError, TaxisError
from .runs import Run, load_run, read_png, read_table, run, sweep
from .scene import Scene, key_doc, key_type, keys
from .sim import Sim

__version__ = "0.1.0"

library_path = _lib.path


def command_path():
    """The `taxis` command that run() and sweep() drive."""
    return _lib.command()


__all__ = ["Scene", "Sim", "Run", "run", "sweep", "load_run", "read_table", "read_png", "keys",
           "key_doc", "key_type", "SceneError", "SimError", "TaxisError", "LibraryNotFound",
           "library_path", "command_path", "OK", "INTERRUPTED", "ERROR", "E_KEY", "E_VALUE",
           "E_NOMEM", "E_IO", "E_HOOK"]
