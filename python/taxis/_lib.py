"""Finding libtaxis and declaring the C functions the package calls (ctypes).

The library is looked for, in this order:

1. ``TAXIS_LIBRARY``: the path of a ``libtaxis.so`` (an error if it does not load);
2. the library installed beside the package by ``cmake --install`` (the path
   recorded in ``_installed.py``), or a ``libtaxis.so*`` inside the package folder;
3. pkg-config's ``taxis`` (its ``libdir``);
4. the ``build/`` folder of the taxis source tree that holds this package or the
   current directory;
5. the dynamic loader's own search (``LD_LIBRARY_PATH``, ``ldconfig``).

ctypes releases the GIL around every foreign call, so a step of the
simulation runs while other Python threads go on.
"""

import ctypes
import glob
import os
import re
import shutil
import subprocess
from ctypes import (CFUNCTYPE, POINTER, Structure, c_char_p, c_double, c_int,
                    c_long, c_size_t, c_uint8, c_void_p)

LIBNAME = "libtaxis.so"

# enum taxis_status (taxis/status.h)
OK = 0
INTERRUPTED = 1
ERROR = -1
E_KEY = -2
E_VALUE = -3
E_NOMEM = -4
E_IO = -5
E_HOOK = -6

ERRLEN = 4096


class LibraryNotFound(ImportError):
    """libtaxis could not be found or loaded (the message lists where it looked)."""


def _here():
    return os.path.dirname(os.path.abspath(__file__))


def _source_trees():
    """Folders that may be the root of a taxis source tree: the package's and
    the current directory's, and their parents."""
    seen = []
    for start in (_here(), os.getcwd()):
        d = start
        while True:
            if d not in seen:
                seen.append(d)
            parent = os.path.dirname(d)
            if parent == d:
                break
            d = parent
    return [d for d in seen if os.path.isfile(os.path.join(d, "include", "taxis", "sim.h"))]


def _pkg_config_libdir():
    exe = shutil.which("pkg-config")
    if not exe:
        return None
    try:
        out = subprocess.run([exe, "--variable=libdir", "taxis"], capture_output=True, text=True,
                             timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 and out.stdout.strip() else None


def candidates():
    """Where the library is looked for, in order: (how, path) pairs."""
    found = []
    env = os.environ.get("TAXIS_LIBRARY")
    if env:
        return [("TAXIS_LIBRARY", env)]
    try:
        from . import _installed  # written by cmake --install
        found.append(("installed", os.path.normpath(os.path.join(_here(), _installed.LIBRARY))))
    except ImportError:
        pass
    found += [("package", p) for p in sorted(glob.glob(os.path.join(_here(), LIBNAME + "*")))]
    libdir = _pkg_config_libdir()
    if libdir:
        found.append(("pkg-config", os.path.join(libdir, LIBNAME)))
    for root in _source_trees():
        found.append(("source tree", os.path.join(root, "build", LIBNAME)))
    found.append(("loader", LIBNAME))
    return found


def _passive_openmp():
    """OpenMP's idle threads sleep rather than spin, as in the taxis command
    (src/model/waitpolicy.h), unless the user chose (OMP_WAIT_POLICY or
    GOMP_SPINCOUNT set): the runtime reads it when it is loaded, with
    libtaxis. Spinning threads between the parallel loops of a step cost
    several times the step's CPU time, and more wall time on a busy machine."""
    if "OMP_WAIT_POLICY" not in os.environ and "GOMP_SPINCOUNT" not in os.environ:
        os.environ["OMP_WAIT_POLICY"] = "PASSIVE"


def _load():
    _passive_openmp()
    tried = []
    for how, path in candidates():
        if how != "loader" and how != "TAXIS_LIBRARY" and not os.path.exists(path):
            tried.append(f"{how}: {path} (absent)")
            continue
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            if how == "TAXIS_LIBRARY":
                raise LibraryNotFound(f"TAXIS_LIBRARY={path}: {e}") from None
            tried.append(f"{how}: {path} ({e})")
    raise LibraryNotFound("libtaxis not found; set TAXIS_LIBRARY to the path of libtaxis.so. Tried:\n  "
                          + "\n  ".join(tried))


lib, path = _load()


# ---- structs of the public headers that the package reads ----------------

class StepStats(Structure):
    """struct taxis_step_stats (taxis/sim.h): one row of series.csv."""
    _fields_ = [("step", c_long), ("time", c_double), ("structures", c_long), ("active", c_long),
                ("mass", c_double), ("max_density", c_double), ("signal_total", c_double),
                ("cfl", c_double), ("clamped", c_long)]


class Structure_(Structure):
    """struct taxis_structure (taxis/detect.h)."""
    _fields_ = [("id", c_int), ("members", c_int), ("cx", c_double), ("cy", c_double),
                ("area", c_double), ("mean_weight", c_double), ("max_weight", c_double),
                ("birth_step", c_long)]


class Event(Structure):
    """struct taxis_event (taxis/detect.h)."""
    _fields_ = [("step", c_long), ("kind", c_int), ("id", c_int), ("other", c_int)]


# taxis_velocity_fn (taxis/sim.h)
VELOCITY_FN = CFUNCTYPE(c_int, c_void_p, POINTER(c_double), POINTER(c_double), c_void_p)

DPTR = POINTER(c_double)
IPTR = POINTER(c_int)


def _declare(name, restype, *argtypes, required=True):
    """Give a C function its prototype; a function the library lacks is None
    (the feature that needs it says so when used)."""
    try:
        f = getattr(lib, name)
    except AttributeError:
        if required:
            raise LibraryNotFound(f"{path} has no {name}(): it is older than this package") from None
        return None
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


def missing(name):
    """An error for a C function this build of libtaxis does not export."""
    return NotImplementedError(f"{path} has no {name}(): build a newer libtaxis")


# the scene (taxis/scene.h)
scene_create = _declare("taxis_scene_create", c_void_p, c_char_p, c_char_p, c_size_t)
scene_copy = _declare("taxis_scene_copy", c_void_p, c_void_p)
scene_free = _declare("taxis_scene_free", None, c_void_p)
scene_set = _declare("taxis_scene_set", c_int, c_void_p, c_char_p, c_char_p, c_char_p, c_size_t)
scene_get = _declare("taxis_scene_get", c_int, c_void_p, c_char_p, c_char_p, c_size_t)
scene_validate = _declare("taxis_scene_validate", c_int, c_void_p, c_char_p, c_size_t)
scene_to_yaml = _declare("taxis_scene_to_yaml", c_void_p, c_void_p)
free = _declare("taxis_free", None, c_void_p)
scene_key_count = _declare("taxis_scene_key_count", c_int)
scene_key_name = _declare("taxis_scene_key_name", c_char_p, c_int)
scene_key_type = _declare("taxis_scene_key_type", c_char_p, c_int)
scene_key_doc = _declare("taxis_scene_key_doc", c_char_p, c_int)
status_string = _declare("taxis_status_string", c_char_p, c_int)

# the simulation (taxis/sim.h)
sim_create = _declare("taxis_sim_create", c_void_p, c_void_p, c_char_p, c_size_t)
sim_free = _declare("taxis_sim_free", None, c_void_p)
sim_prepare = _declare("taxis_sim_prepare", c_int, c_void_p, c_char_p, c_size_t)
sim_step = _declare("taxis_sim_step", c_int, c_void_p, c_char_p, c_size_t)
sim_scene = _declare("taxis_sim_scene", c_void_p, c_void_p)
sim_agent_count = _declare("taxis_sim_agent_count", c_size_t, c_void_p)
sim_steps_done = _declare("taxis_sim_steps_done", c_long, c_void_p)
sim_time = _declare("taxis_sim_time", c_double, c_void_p)
sim_positions = _declare("taxis_sim_positions", None, c_void_p, POINTER(DPTR), POINTER(DPTR))
sim_density = _declare("taxis_sim_density", DPTR, c_void_p)
sim_zone_radius = _declare("taxis_sim_zone_radius", DPTR, c_void_p)
sim_chemotactic_velocity = _declare("taxis_sim_chemotactic_velocity", None, c_void_p, POINTER(DPTR),
                                    POINTER(DPTR))
sim_diffusion_velocity = _declare("taxis_sim_diffusion_velocity", None, c_void_p, POINTER(DPTR),
                                  POINTER(DPTR))
sim_signal = _declare("taxis_sim_signal", DPTR, c_void_p, POINTER(c_int))
sim_detect = _declare("taxis_sim_detect", c_void_p, c_void_p)
sim_stats = _declare("taxis_sim_stats", POINTER(StepStats), c_void_p)
sim_warning = _declare("taxis_sim_warning", c_char_p, c_void_p)
sim_phase_seconds = _declare("taxis_sim_phase_seconds", DPTR, c_void_p)
sim_add_velocity = _declare("taxis_sim_add_velocity", c_int, c_void_p, VELOCITY_FN, c_void_p)

# detection (taxis/detect.h)
detect_states = _declare("taxis_detect_states", IPTR, c_void_p)
detect_structure_of = _declare("taxis_detect_structure_of", IPTR, c_void_p)
detect_link_count = _declare("taxis_detect_link_count", c_size_t, c_void_p)
detect_links = _declare("taxis_detect_links", None, c_void_p, IPTR, IPTR, DPTR)
detect_structure_count = _declare("taxis_detect_structure_count", c_size_t, c_void_p)
detect_structures = _declare("taxis_detect_structures", POINTER(Structure_), c_void_p)
detect_event_count = _declare("taxis_detect_event_count", c_size_t, c_void_p)
detect_events = _declare("taxis_detect_events", POINTER(Event), c_void_p)
event_name = _declare("taxis_event_name", c_char_p, c_int)

# checkpoints (taxis/checkpoint.h)
checkpoint_save = _declare("taxis_checkpoint_save", c_int, c_void_p, c_char_p, c_char_p, c_size_t)
checkpoint_load = _declare("taxis_checkpoint_load", c_void_p, c_char_p, c_void_p, c_char_p, c_size_t)
checkpoint_step = _declare("taxis_checkpoint_step", c_long, c_char_p, c_char_p, c_size_t)

# drawing (taxis/render.h): absent from a TAXIS_CORE_ONLY build
renderer_for_scene = _declare("taxis_renderer_for_scene", c_void_p, c_void_p, c_char_p, c_size_t,
                              required=False)
renderer_free = _declare("taxis_renderer_free", None, c_void_p, required=False)
renderer_size = _declare("taxis_renderer_size", None, c_void_p, POINTER(c_int), POINTER(c_int),
                         required=False)
render_sim = _declare("taxis_render_sim", c_int, c_void_p, c_void_p, c_void_p, c_char_p, c_size_t,
                      required=False)


def errbuf():
    return ctypes.create_string_buffer(ERRLEN)


def text(buf):
    """A C string (bytes or a buffer) as str."""
    if isinstance(buf, bytes):
        return buf.decode("utf-8", "replace")
    return buf.value.decode("utf-8", "replace")


def encode(s):
    return None if s is None else os.fsencode(s) if isinstance(s, os.PathLike) else str(s).encode()


def _openmp():
    """The OpenMP runtime libtaxis was linked with (libgomp for GCC, libomp
    for clang), to set its thread count; None if there is none."""
    names = []
    try:
        with open("/proc/self/maps") as f:
            for line in f:
                p = line.split()[-1]
                if re.search(r"/lib(gomp|omp|iomp5)\.so", p) and p not in names:
                    names.append(p)
    except OSError:
        pass
    for name in names + ["libgomp.so.1", "libomp.so.5", "libomp.so"]:
        try:
            rt = ctypes.CDLL(name)
            rt.omp_set_num_threads.argtypes = [c_int]
            rt.omp_set_num_threads.restype = None
            rt.omp_get_max_threads.argtypes = []
            rt.omp_get_max_threads.restype = c_int
        except (OSError, AttributeError):
            continue
        return rt
    return None


openmp = _openmp()


def command():
    """The `taxis` command of the same build as the library: TAXIS_COMMAND,
    else beside the library (a build folder), else PREFIX/bin of an installed
    one, else the first on PATH."""
    env = os.environ.get("TAXIS_COMMAND")
    if env:
        return env
    libdir = os.path.dirname(os.path.realpath(path)) if os.path.sep in path else None
    if libdir:
        for rel in ("taxis", "../bin/taxis", "../../bin/taxis"):
            p = os.path.normpath(os.path.join(libdir, rel))
            if os.path.isfile(p) and os.access(p, os.X_OK):
                return p
    p = shutil.which("taxis")
    if p:
        return p
    raise FileNotFoundError("the taxis command was not found beside " + path
                            + " nor on PATH; set TAXIS_COMMAND")
