"""taxis.Sim: a simulation in this process, stepped and read from Python."""

import contextlib
import ctypes
import os
import signal
import threading

import numpy as np

from . import _lib
from .errors import SceneError, SimError
from .scene import Scene

__all__ = ["Sim"]

LINK_DTYPE = np.dtype([("i", np.int32), ("j", np.int32), ("weight", np.float64)])
STRUCTURE_DTYPE = np.dtype([("id", np.int32), ("members", np.int32), ("cx", np.float64),
                            ("cy", np.float64), ("area", np.float64), ("mean_weight", np.float64),
                            ("max_weight", np.float64), ("birth_step", np.int64)])
EVENT_DTYPE = np.dtype([("step", np.int64), ("kind", "U5"), ("id", np.int32), ("other", np.int32)])
PHASES = ("neighbours", "detect", "produce", "diffuse", "gradient", "evaporate", "move")


def _array(ptr, n, dtype=np.float64):
    """A copy of n values at ptr (an empty array for a NULL pointer)."""
    if not ptr or n == 0:
        return np.zeros(0, dtype)
    return np.ctypeslib.as_array(ptr, (n,)).astype(dtype, copy=True)


class _Interrupts:
    """SIGINT during step(): remembered, and raised as KeyboardInterrupt once
    the step in progress has ended, so that the state is always a whole step
    (with every hook's velocity added). Only where SIGINT has Python's
    default handler, and in the main thread (where Python handles signals)."""

    def __init__(self):
        self.seen = False
        self.saved = None

    def _record(self, signum, frame):
        self.seen = True

    def __enter__(self):
        self.seen = False
        self.saved = None
        if (threading.current_thread() is threading.main_thread()
                and signal.getsignal(signal.SIGINT) is signal.default_int_handler):
            self.saved = signal.signal(signal.SIGINT, self._record)
        return self

    def check(self):
        if self.seen:
            self.seen = False
            raise KeyboardInterrupt

    def __exit__(self, *exc):
        if self.saved is not None:
            signal.signal(signal.SIGINT, self.saved)
            self.saved = None
        return False


class Sim:
    """A simulation of a scene, run by libtaxis in this process.

    ``Sim(scene)`` places the agents (agents.init from time.seed) and computes
    the zones and densities of step 0; ``step(n)`` runs n steps. After
    ``step(n)`` the state is, bit for bit, the command's after step n (what
    ``taxis run`` dumps at step n). ``time.steps`` bounds nothing here: step
    as long as you like.

    scene: a ``taxis.Scene``, a scene file's path, or None (the defaults);
    set: keys to set on it first, as ``Scene(path, set=...)``.
    threads: at most this many OpenMP threads for the steps (None: the
    library's default, ``OMP_NUM_THREADS`` or every core; the library picks
    each step's team within it); the results are the same bits with any
    number.

    Every array property (``positions``, ``density``, ``signal``, ...) is a
    new NumPy array, a copy of the state when it is read: it stays valid
    and unchanged whatever the simulation does next. One thread at a time
    steps or reads a Sim (a lock keeps the others waiting); ``step()``
    releases the GIL, so other Python threads run meanwhile. Free the
    library's memory early with ``close()`` or ``with taxis.Sim(...) as sim``.
    """

    def __init__(self, scene=None, threads=None, set=None):
        self._blank(threads)
        if not isinstance(scene, Scene):
            scene = Scene(scene, set=set)
        elif set:
            scene = scene.copy()
            scene.update(set)
        self._origin = (scene.path, scene.sets)
        err = self._err
        with self._threads():  # the simulation sizes its buffers for this many
            ptr = _lib.sim_create(scene._ptr, err, _lib.ERRLEN)
        if not ptr:
            raise SceneError(_lib.text(err), status=_lib.ERROR)
        self._ptr = ptr
        with self._threads():
            rc = _lib.sim_prepare(ptr, err, _lib.ERRLEN)
        if rc != _lib.OK:
            msg = _lib.text(err)
            self.close()
            raise SimError(msg)

    def _blank(self, threads):
        self._ptr = None
        self._renderers = {}
        self._hooks = []
        self._hook_error = None
        self._failed = None
        self._lock = threading.RLock()
        self._interrupts = _Interrupts()
        self._err = _lib.errbuf()
        self._origin = (None, [])
        self.threads = threads

    @classmethod
    def load(cls, path, scene=None, threads=None):
        """A simulation from a checkpoint file, the command's (a run folder's
        ``checkpoint``) or ``Sim.save``'s, at the step it recorded.

        scene: the scene it was written for (a Scene or a path); None: the
        ``scene.resolved.yaml`` beside the file. A checkpoint of another
        scene (any key but time.steps), of another build, or damaged, is
        refused (SimError)."""
        path = os.fspath(path)
        if scene is None:
            beside = os.path.join(os.path.dirname(os.path.abspath(path)), "scene.resolved.yaml")
            if not os.path.isfile(beside):
                raise SimError(f"{path}: no scene.resolved.yaml beside it: pass scene=")
            scene = Scene(beside)
        elif not isinstance(scene, Scene):
            scene = Scene(scene)
        err = _lib.errbuf()
        step = _lib.checkpoint_step(_lib.encode(path), err, _lib.ERRLEN)
        if step < 0:
            raise SimError(_lib.text(err))
        if step > scene["time.steps"]:  # a Sim steps past time.steps; the hash leaves it out
            scene = scene.copy()
            scene["time.steps"] = step
        self = cls.__new__(cls)
        self._blank(threads)
        self._origin = (scene.path, scene.sets)
        with self._threads():
            ptr = _lib.checkpoint_load(_lib.encode(path), scene._ptr, err, _lib.ERRLEN)
        if not ptr:
            raise SimError(_lib.text(err))
        self._ptr = ptr
        return self

    def save(self, path):
        """Write the whole state to a checkpoint file (the command's format,
        written atomically): ``Sim.load(path, scene)`` goes on from it, bit
        for bit as if never stopped. Hooks are not saved: add them again."""
        with self._lock:
            self._check()
            if _lib.checkpoint_save(self._ptr, _lib.encode(path), self._err, _lib.ERRLEN) != _lib.OK:
                raise SimError(_lib.text(self._err))

    # ---- life ------------------------------------------------------------------

    def close(self):
        """Free the library's memory now (the Sim is then unusable)."""
        with self._lock:
            for r in self._renderers.values():
                _lib.renderer_free(r)
            self._renderers.clear()
            if self._ptr:
                _lib.sim_free(self._ptr)
                self._ptr = None
            self._hooks = []

    def __del__(self):
        if getattr(self, "_ptr", None) is not None:
            self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _check(self):
        if not self._ptr:
            raise SimError("this Sim was closed")

    @contextlib.contextmanager
    def _threads(self):
        rt = _lib.openmp
        if self.threads is None or rt is None:
            yield
            return
        before = rt.omp_get_max_threads()
        rt.omp_set_num_threads(int(self.threads))
        try:
            yield
        finally:
            rt.omp_set_num_threads(before)

    # ---- stepping --------------------------------------------------------------

    def step(self, n=1):
        """Run n steps (the eight phases of docs/MODEL.md section 5 each).

        The GIL is released inside each step. Ctrl-C (SIGINT) raises
        KeyboardInterrupt once the step in progress has ended: the state is
        then a whole step, and can be stepped on. A callback of add_velocity
        that raises stops here with its exception (that step was completed
        without the hooks' velocities). A failing step (a CFL stop, a
        non-finite value) raises SimError; the Sim is then not to be stepped
        again. Returns self."""
        n = int(n)
        if n < 0:
            raise ValueError("step(n): n >= 0")
        step = _lib.sim_step
        err = self._err
        with self._lock:
            self._check()
            if self._failed:
                raise SimError(f"this Sim failed ({self._failed}) and cannot be stepped")
            ptr = self._ptr
            with self._threads(), self._interrupts as sigint:
                for _ in range(n):
                    rc = step(ptr, err, _lib.ERRLEN)
                    if rc != _lib.OK:
                        self._step_failed(rc)
                    sigint.check()
        return self

    def _step_failed(self, rc):
        msg = _lib.text(self._err)
        if rc == _lib.E_HOOK:  # a whole step without the hooks' velocities: may go on
            e, self._hook_error = self._hook_error, None
            raise e if e is not None else SimError(msg)
        self._failed = msg or f"status {rc}"
        raise SimError(msg)

    def add_velocity(self, fn):
        """Add a behaviour: fn(sim) returns an (N, 2) array (or anything that
        broadcasts to it, e.g. a constant (2,) drift), added to every agent's
        velocity each step, after the chemotactic and diffusion velocities V
        and A and before the move (the move is dt (V + A + b)). fn reads the
        sim as it is then: positions before the move, densities, zones, V, A
        and structures of this step. Callbacks run in the order added. One
        that raises stops step() with its exception. Returns fn."""
        add = _lib.sim_add_velocity
        if add is None:
            raise _lib.missing("taxis_sim_add_velocity")
        with self._lock:
            self._check()
            n = self.count
            shape = (n,)

            def trampoline(_sim, bx, by, _data):
                try:
                    v = np.asarray(fn(self), dtype=np.float64)
                    v = np.broadcast_to(v, (n, 2))
                    np.ctypeslib.as_array(bx, shape)[:] += v[:, 0]
                    np.ctypeslib.as_array(by, shape)[:] += v[:, 1]
                    return 0
                except BaseException as e:  # noqa: B036 (KeyboardInterrupt too: raised by step)
                    self._hook_error = e
                    return 1

            cb = _lib.VELOCITY_FN(trampoline)
            if add(self._ptr, cb, None) != _lib.OK:
                raise SimError("taxis_sim_add_velocity failed (out of memory)")
            self._hooks.append((fn, cb))  # the C side keeps only the pointer
        return fn

    # ---- the state -------------------------------------------------------------

    @property
    def count(self):
        """N, the number of agents (fixed for the run)."""
        self._check()
        return int(_lib.sim_agent_count(self._ptr))

    @property
    def steps(self):
        """The steps done (0 after creation)."""
        self._check()
        return int(_lib.sim_steps_done(self._ptr))

    @property
    def time(self):
        """steps * dt."""
        self._check()
        return float(_lib.sim_time(self._ptr))

    @property
    def scene(self):
        """A copy of the scene as run (agents.count set to an init file's
        agents): changing it changes nothing here."""
        self._check()
        ptr = _lib.scene_copy(_lib.sim_scene(self._ptr))
        return Scene._adopt(ptr, *self._origin)

    def _pair(self, getter):
        with self._lock:
            self._check()
            a, b = _lib.DPTR(), _lib.DPTR()
            getter(self._ptr, ctypes.byref(a), ctypes.byref(b))
            n = self.count
            out = np.empty((n, 2))
            if n:
                out[:, 0] = np.ctypeslib.as_array(a, (n,))
                out[:, 1] = np.ctypeslib.as_array(b, (n,))
            return out

    @property
    def positions(self):
        """(N, 2) float64: x_i, y_i after the last step's move, in [-a, a]."""
        return self._pair(_lib.sim_positions)

    @property
    def velocity_chemotaxis(self):
        """(N, 2): the chemotactic velocity V_i of the last step (zero before
        the first): the dump's vx, vy."""
        return self._pair(_lib.sim_chemotactic_velocity)

    @property
    def velocity_diffusion(self):
        """(N, 2): the diffusion velocity A_i of the last step: the dump's ax, ay."""
        return self._pair(_lib.sim_diffusion_velocity)

    def _one(self, getter):
        with self._lock:
            self._check()
            return _array(getter(self._ptr), self.count)

    @property
    def density(self):
        """(N,): the SPH density u_i of the last step's phase 1, at the
        positions before its move (the dump's u)."""
        return self._one(_lib.sim_density)

    @property
    def zone_radius(self):
        """(N,): the zone radius h_i of the last step (the dump's h)."""
        return self._one(_lib.sim_zone_radius)

    @property
    def signal(self):
        """(P, P): the signal s on the patches after the last step, indexed
        [iy, ix], row 0 at y = -a (``imshow(..., origin="lower")``)."""
        with self._lock:
            self._check()
            p = ctypes.c_int()
            ptr = _lib.sim_signal(self._ptr, ctypes.byref(p))
            return _array(ptr, p.value * p.value).reshape(p.value, p.value)

    def _detect(self):
        self._check()
        return _lib.sim_detect(self._ptr)

    @property
    def detection(self):
        """Whether the scene runs detection (detection.enabled)."""
        with self._lock:
            return bool(self._detect())

    @property
    def states(self):
        """(N,) int32: each agent's detection state E_i (0 or 1); all 0
        without detection."""
        with self._lock:
            d = self._detect()
            if not d:
                return np.zeros(self.count, np.int32)
            return _array(_lib.detect_states(d), self.count, np.int32)

    @property
    def structure_of(self):
        """(N,) int32: the id of each agent's structure, -1 for none (all -1
        without detection)."""
        with self._lock:
            d = self._detect()
            if not d:
                return np.full(self.count, -1, np.int32)
            return _array(_lib.detect_structure_of(d), self.count, np.int32)

    @property
    def links(self):
        """The detection's links, each pair once (i < j, ordered by (i, j)):
        a record array of (i, j, weight)."""
        with self._lock:
            d = self._detect()
            n = int(_lib.detect_link_count(d)) if d else 0
            out = np.zeros(n, LINK_DTYPE)
            if n:
                li = np.empty(n, np.int32)
                lj = np.empty(n, np.int32)
                w = np.empty(n, np.float64)
                _lib.detect_links(d, li.ctypes.data_as(_lib.IPTR), lj.ctypes.data_as(_lib.IPTR),
                                  w.ctypes.data_as(_lib.DPTR))
                out["i"], out["j"], out["weight"] = li, lj, w
            return out.view(np.recarray)

    @property
    def structures(self):
        """The structures of the last step, ordered by id: a record array of
        (id, members, cx, cy, area, mean_weight, max_weight, birth_step), the
        columns of structures.csv."""
        with self._lock:
            d = self._detect()
            n = int(_lib.detect_structure_count(d)) if d else 0
            out = np.zeros(n, STRUCTURE_DTYPE)
            if n:
                st = _lib.detect_structures(d)
                for name in STRUCTURE_DTYPE.names:
                    out[name] = [getattr(st[k], name) for k in range(n)]
            return out.view(np.recarray)

    @property
    def events(self):
        """The births, deaths, merges and splits of the last step: a record
        array of (step, kind, id, other)."""
        with self._lock:
            d = self._detect()
            n = int(_lib.detect_event_count(d)) if d else 0
            out = np.zeros(n, EVENT_DTYPE)
            ev = _lib.detect_events(d) if n else None
            for k in range(n):
                e = ev[k]
                out[k] = (e.step, _lib.text(_lib.event_name(e.kind)), e.id, e.other)
            return out.view(np.recarray)

    @property
    def stats(self):
        """The last step's row of series.csv, as a dict: step, time,
        structures, active, mass, max_density, signal_total, cfl, clamped."""
        with self._lock:
            self._check()
            s = _lib.sim_stats(self._ptr).contents
            return {name: getattr(s, name) for name, _ in _lib.StepStats._fields_}

    @property
    def warning(self):
        """The warning a step left (time.cfl_action = warn), or ""."""
        self._check()
        return _lib.text(_lib.sim_warning(self._ptr) or b"")

    @property
    def phase_seconds(self):
        """Wall-clock seconds spent in each phase of every step so far."""
        with self._lock:
            self._check()
            p = _lib.sim_phase_seconds(self._ptr)
            return {name: p[k] for k, name in enumerate(PHASES)}

    # ---- drawing ---------------------------------------------------------------

    def _renderer(self, width, height, layers, keys):
        overrides = dict(keys or {})
        if width is not None:
            overrides["render.width"] = width
        if height is not None:
            overrides["render.height"] = height
        if layers is not None:
            overrides["render.layers"] = layers
        key = tuple(sorted((k, repr(v)) for k, v in overrides.items()))
        r = self._renderers.get(key)
        if r:
            return r
        if _lib.renderer_for_scene is None:
            raise _lib.missing("taxis_renderer_for_scene")
        scene = self.scene
        for k, v in overrides.items():
            scene[k] = v
        scene.validate()
        err = _lib.errbuf()
        r = _lib.renderer_for_scene(scene._ptr, err, _lib.ERRLEN)
        if not r:
            raise SimError(_lib.text(err))
        self._renderers[key] = r
        return r

    def render(self, width=None, height=None, layers=None, set=None):
        """The current state drawn as the command draws a frame: an (H, W, 3)
        uint8 array, row 0 at the top (the frame ``taxis run`` writes at this
        step, pixel for pixel). The scene's render.* keys apply (colours,
        scale, view, overlays), with width, height, layers (a list of names,
        or "signal,particles") and set={render key: value} over them. The
        renderer of each setting is kept for the next call (close() frees it)."""
        with self._lock:
            self._check()
            r = self._renderer(width, height, layers, set)
            w, h = ctypes.c_int(), ctypes.c_int()
            _lib.renderer_size(r, ctypes.byref(w), ctypes.byref(h))
            rgba = np.empty((h.value, w.value, 4), np.uint8)
            err = _lib.errbuf()
            rc = _lib.render_sim(r, self._ptr, rgba.ctypes.data, err, _lib.ERRLEN)
            if rc == _lib.E_NOMEM:
                raise MemoryError("taxis_render_sim")
            if rc != _lib.OK:
                raise SimError(_lib.text(err) or f"taxis_render_sim: status {rc}")
            return rgba[:, :, :3].copy()

    def save_png(self, path, width=None, height=None, layers=None, set=None):
        """render(...) written to path as an RGB PNG (with Pillow, which
        matplotlib brings). Returns the image array."""
        from PIL import Image
        img = self.render(width, height, layers, set)
        Image.fromarray(img, "RGB").save(os.fspath(path))
        return img

    def _repr_png_(self):
        """Jupyter shows a Sim as its frame."""
        import io
        try:
            import matplotlib.image
        except ImportError:
            return None
        buf = io.BytesIO()
        matplotlib.image.imsave(buf, self.render(), format="png")
        return buf.getvalue()

    def __repr__(self):
        if not self._ptr:
            return "<taxis.Sim (closed)>"
        src = self._origin[0] or "defaults"
        return f"<taxis.Sim {src!r}: {self.count} agents, step {self.steps}, t = {self.time:g}>"
