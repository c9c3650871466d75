"""taxis.run, taxis.sweep and taxis.load_run: the command's runs and their folders."""

import csv
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import warnings

import numpy as np

from . import _lib
from .errors import SceneError, SimError
from .scene import Scene

__all__ = ["run", "sweep", "load_run", "Run", "read_table", "read_png"]


# ---- tables ----------------------------------------------------------------

def _pandas():
    try:
        import pandas
    except ImportError:
        return None
    return pandas


def _column(values):
    """One CSV column as the narrowest of int64, float64 (empty: NaN) and str."""
    try:
        return np.array([int(v) for v in values], dtype=np.int64)
    except ValueError:
        pass
    try:
        return np.array([float(v) if v != "" else np.nan for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


def read_table(path, frame=None, text=()):
    """A CSV file of a run (header row, then one row a record) as a pandas
    DataFrame when pandas is importable (frame=None) or asked for
    (frame=True), else as a NumPy record array (frame=False, or no pandas):
    integer columns int64, numeric float64 (an empty cell NaN), others and
    those named in text str."""
    pd = _pandas() if frame is not False else None
    if frame and pd is None:
        raise ImportError("frame=True needs pandas")
    if pd is not None:
        return pd.read_csv(path, dtype={c: str for c in text})
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return np.recarray(0, dtype=[])
    header, body = rows[0], rows[1:]
    cols = []
    for k in range(len(header)):
        vals = [r[k] if k < len(r) else "" for r in body]
        if header[k] in text:
            cols.append(np.array(vals, dtype=str))
        else:
            cols.append(_column(vals) if body else np.zeros(0))
    return np.rec.fromarrays(cols, names=header)


# ---- PNG -------------------------------------------------------------------

def read_png(path):
    """A PNG (a frame, a figure) as an (H, W, 3) uint8 array (with Pillow,
    which matplotlib brings)."""
    from PIL import Image
    with Image.open(os.fspath(path)) as im:
        return np.asarray(im.convert("RGB")).copy()


# ---- the command -----------------------------------------------------------

def _set_args(sets):
    from .scene import _key_index, _to_text, key_type
    args = []
    for k, v in (sets.items() if hasattr(sets, "items") else sets or ()):
        kind = key_type(k) if _key_index(k) is not None else "text"
        args += ["--set", f"{k}={_to_text(v, kind)}"]
    return args


def _message(stderr):
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    msg = "\n".join(lines[-5:]) if lines else ""
    return re.sub(r"^taxis: ", "", msg)


def _drive(argv, quiet):
    """Run the command; SIGINT (Ctrl-C, a notebook's interrupt) is passed on
    to it, so that it finalises its files (exit 130), then raised here."""
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        out, err = proc.communicate()
    except KeyboardInterrupt:
        proc.send_signal(signal.SIGINT)
        proc.communicate()
        raise
    if proc.returncode == 130:
        raise KeyboardInterrupt(_message(err))
    if not quiet:
        if out:
            sys.stdout.write(out)
        if err:
            sys.stderr.write(err)
    return proc.returncode, err


def run(scene, out=None, force=False, set=None, threads=None, quiet=True, frame=None):
    """Run a scene with the `taxis` command (the same build as the library):
    the same folder and files as ``taxis run SCENE --out OUT [--force]
    [--set K=V]... [--threads N]``. Returns the run's series (series.csv) as a
    DataFrame or a record array (read_table); ``load_run(out)`` reads the rest.

    scene: a path, or a taxis.Scene (one read from a file is run from that
    file with the keys set since as --set, so that scene.resolved.yaml is the
    command's; one of the defaults from its YAML in a temporary folder).
    out: the run's folder (default out/<scene name>, as the command's).
    A bad scene raises SceneError, a failed run SimError, an interrupted one
    KeyboardInterrupt (after the command finalised its files)."""
    argv = [_lib.command(), "run"]
    tmp = None
    sets = list((set or {}).items())
    resolved = scene.copy() if isinstance(scene, Scene) else Scene(scene)
    resolved.update(sets)  # a bad key or value: SceneError before anything runs
    if isinstance(scene, Scene):
        if scene.path:
            argv.append(scene.path)
            argv += sum((["--set", f"{k}={v}"] for k, v in scene.sets), [])
        else:
            tmp = tempfile.TemporaryDirectory(prefix="taxis-")
            p = os.path.join(tmp.name, f"{scene['name']}.yaml")
            scene.save(p)
            argv.append(p)
    else:
        argv.append(os.fspath(scene))
    argv += _set_args(sets)
    if out is None:
        out = os.path.join("out", resolved["name"])
    argv += ["--out", os.fspath(out)]
    if force:
        argv.append("--force")
    if threads:
        argv += ["--threads", str(int(threads))]
    if quiet:
        argv.append("--quiet")
    try:
        rc, err = _drive(argv, quiet)
    finally:
        if tmp:
            tmp.cleanup()
    if rc == 2:
        raise SceneError(_message(err), status=_lib.E_VALUE)
    if rc != 0:
        raise SimError(_message(err) or f"taxis run exited {rc}")
    return read_table(os.path.join(out, "series.csv"), frame)


def _sweep_file(spec, folder):
    """A sweep given as a dict ({"scene": path, "set": {...}, "vary": {...},
    "seeds": [...]}) as a sweep file in folder (JSON is YAML), the scene's
    path made absolute."""
    spec = dict(spec)
    if "scene" not in spec:
        raise SceneError("sweep: the dict names no scene")
    spec["scene"] = os.path.abspath(os.fspath(spec["scene"]))
    p = os.path.join(folder, spec.pop("name", "sweep") + ".yaml")
    with open(p, "w") as f:
        json.dump(spec, f, indent=1)
    return p


def sweep(path, out=None, jobs=None, set=None, quiet=True, frame=None):
    """Run a sweep with the `taxis` command, as ``taxis sweep SWEEP --out OUT
    [--jobs N] [--set K=V]...`` (same folders and files; into an existing OUT
    it resumes). Returns results.csv (one row a run) as a DataFrame or a
    record array.

    path: a sweep file, or a dict with its keys (scene, set, vary, seeds;
    "name" names the file and so the default OUT, out/<name>). Some runs
    failing is a warning (their rows say why); a bad sweep file raises
    SceneError; an interrupted sweep KeyboardInterrupt."""
    tmp = None
    if isinstance(path, dict):
        tmp = tempfile.TemporaryDirectory(prefix="taxis-sweep-")
        name = path.get("name", "sweep")
        path = _sweep_file(path, tmp.name)
        if out is None:
            out = os.path.join("out", name)
    path = os.fspath(path)
    if out is None:
        out = os.path.join("out", os.path.splitext(os.path.basename(path))[0])
    argv = [_lib.command(), "sweep", path, "--out", os.fspath(out)] + _set_args(set)
    if jobs:
        argv += ["--jobs", str(int(jobs))]
    if quiet:
        argv.append("--quiet")
    try:
        rc, err = _drive(argv, quiet)
    finally:
        if tmp:
            tmp.cleanup()
    if rc == 2:
        raise SceneError(_message(err), status=_lib.E_VALUE)
    results = os.path.join(out, "results.csv")
    if rc != 0:
        if not os.path.isfile(results):
            raise SimError(_message(err) or f"taxis sweep exited {rc}")
        warnings.warn(f"taxis sweep: some runs failed: {_message(err)}", RuntimeWarning, stacklevel=2)
    return read_table(results, frame, text=("run",))  # run: the folder's name, 0000


# ---- a run's folder --------------------------------------------------------

def _table_property(name, doc):
    """A Run property reading the run's table `name` once."""
    return property(lambda run: run._table(name), doc=f"{name}: {doc}")


class Run:
    """A run's folder (``taxis run``'s, or a sweep's ``runs/RUN``), read
    lazily: ``series``, ``structures``, ``events``, ``joins`` (tables as
    read_table gives them; None when the run wrote no such file), ``scene``
    (its scene.resolved.yaml), ``dump_steps`` and ``particles(step)`` /
    ``links(step)`` (the dumps), ``frames`` (step -> path) and
    ``frame(step)`` (an image array), ``checkpoint`` and ``sim()`` (a Sim
    going on from it)."""

    def __init__(self, folder, frame=None):
        self.dir = os.fspath(folder)
        self._frame = frame
        if not os.path.isfile(os.path.join(self.dir, "scene.resolved.yaml")):
            raise FileNotFoundError(f"{self.dir}: not a run's folder (no scene.resolved.yaml)")
        self._cache = {}

    def _table(self, name):
        if name not in self._cache:
            p = os.path.join(self.dir, name)
            self._cache[name] = read_table(p, self._frame) if os.path.isfile(p) else None
        return self._cache[name]

    series = _table_property("series.csv", "one row a step.")
    structures = _table_property("structures.csv", "one row a structure a dumped step.")
    events = _table_property("events.csv", "births, deaths, merges and splits.")
    joins = _table_property("joins.csv", "an agent entering a structure (None if not written).")

    @property
    def scene(self):
        """The scene as run (scene.resolved.yaml)."""
        return Scene(os.path.join(self.dir, "scene.resolved.yaml"))

    def _numbered(self, sub, ext):
        d = os.path.join(self.dir, sub)
        if not os.path.isdir(d):
            return {}
        out = {}
        for f in os.listdir(d):
            m = re.fullmatch(r"(\d{6})\." + ext, f)
            if m:
                out[int(m[1])] = os.path.join(d, f)
        return dict(sorted(out.items()))

    @property
    def dump_steps(self):
        """The steps with a particle dump."""
        return list(self._numbered("particles", "csv"))

    def particles(self, step):
        """particles/NNNNNN.csv: id, x, y, u, h, vx, vy, ax, ay, state, structure."""
        return read_table(os.path.join(self.dir, "particles", f"{int(step):06d}.csv"), self._frame)

    def links(self, step):
        """links/NNNNNN.csv: i, j, weight."""
        return read_table(os.path.join(self.dir, "links", f"{int(step):06d}.csv"), self._frame)

    @property
    def frames(self):
        """{step: path} of frames/NNNNNN.png."""
        return self._numbered("frames", "png")

    def frame(self, step):
        """A frame as an (H, W, 3) uint8 array."""
        return read_png(os.path.join(self.dir, "frames", f"{int(step):06d}.png"))

    @property
    def checkpoint(self):
        """The checkpoint's path (None if there is none)."""
        p = os.path.join(self.dir, "checkpoint")
        return p if os.path.isfile(p) else None

    def sim(self, threads=None):
        """A Sim from the run's checkpoint, at the step it recorded."""
        from .sim import Sim
        if not self.checkpoint:
            raise FileNotFoundError(f"{self.dir}: no checkpoint")
        return Sim.load(self.checkpoint, os.path.join(self.dir, "scene.resolved.yaml"), threads)

    def __repr__(self):
        s = self.series
        n = len(s) if s is not None else 0
        return f"<taxis.Run {self.dir!r}: {n} steps in series.csv, {len(self.dump_steps)} dumps>"


def load_run(folder, frame=None):
    """A run's folder as a Run (see Run)."""
    return Run(folder, frame)
