"""taxis.Scene: every parameter of a run, read and set by dotted key."""

import ctypes
import math
import numbers
import os
import re
from collections.abc import Mapping

from . import _lib
from .errors import SceneError

__all__ = ["Scene", "keys", "key_doc", "key_type"]


def _require(fn, name):
    if fn is None:
        raise _lib.missing(name)
    return fn


def keys():
    """Every scene key's dotted name, in the order a scene file is written."""
    n = _lib.scene_key_count()
    return [_lib.text(_lib.scene_key_name(i)) for i in range(n)]


def _index():
    return {k: i for i, k in enumerate(keys())}


_KEYS = None


def _key_index(key):
    global _KEYS
    if _KEYS is None:
        _KEYS = _index()
    return _KEYS.get(key)


def key_type(key):
    """The type of a key's value: "bool", "int", "real", "text", "choice",
    "list" (names), "reals", "disks" ([x, y, r] each) or "steps"."""
    i = _key_index(key)
    if i is None:
        # the library's message, with its "did you mean"
        Scene()[key]
    t = _lib.scene_key_type(i) if _lib.scene_key_type else None
    return _lib.text(t) if t else "text"


def key_doc(key):
    """One line on a key: its meaning, default and range."""
    i = _key_index(key)
    if i is None:
        Scene()[key]
    d = _lib.scene_key_doc(i) if _lib.scene_key_doc else None
    return _lib.text(d) if d else ""


# ---- values: the library's text <-> Python ---------------------------------

_number = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:inf|nan)", re.I)


def _to_python(text, kind):
    """The library's text of a value as a Python value of its key's type."""
    try:
        if kind == "bool":
            return {"true": True, "false": False}[text]
        if kind == "int":
            return int(text)
        if kind == "real":
            return float(text)
        if kind == "list":
            return [w.strip() for w in text.strip("[]").split(",") if w.strip()]
        if kind == "reals":
            nums = _number.findall(text)
            if not nums:
                return text  # a word (render.range: auto, render.view: all)
            return [float(x) for x in nums]
        if kind == "steps":
            return [int(x) for x in _number.findall(text)]
        if kind == "disks":
            nums = [float(x) for x in _number.findall(text)]
            return [tuple(nums[k:k + 3]) for k in range(0, len(nums) - len(nums) % 3, 3)]
    except (KeyError, ValueError):
        pass
    return text


def _num_text(v, kind=None):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        f = float(v)
        if kind in ("int", "steps") and math.isfinite(f) and f == int(f):
            return str(int(f))
        return repr(f)  # the shortest text that reads back as the same double
    return str(v)


def _to_text(value, kind):
    """A Python value as the text taxis_scene_set takes (as --set KEY=VALUE)."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool) or (kind == "bool" and type(value).__name__ == "bool_"):
        return "true" if value else "false"
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if hasattr(value, "tolist"):  # NumPy arrays and scalars
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        if kind == "disks":
            return ";".join(",".join(_num_text(c) for c in d) for d in value)
        return ",".join(_num_text(v, kind) for v in value)
    return _num_text(value, kind)


class Scene(Mapping):
    """A scene: every parameter of a run (docs/SCENE.md), by dotted key.

    ``Scene()`` holds the defaults; ``Scene("scenes/default.yaml")`` the keys
    of a file over them; ``set={"agents.count": 600}`` then sets keys as
    ``--set`` does (same parsing, bounds and messages), and the keys are then
    checked against each other. Any refusal raises ``taxis.SceneError``,
    whose message is the library's (``file:line: key: what is wrong``, with
    the nearest key for a misspelt one).

    ``scene["agents.count"]`` reads a typed value (bool, int, float, str,
    list); ``scene["agents.count"] = 600`` sets one (a rejected value leaves
    the scene as it was). It is a mapping: ``keys()``, ``items()``, ``in``,
    ``get``. ``to_yaml()`` gives the scene as the command writes it
    (``scene.resolved.yaml``); ``repr`` shows the keys that differ from
    the defaults.
    """

    __slots__ = ("_ptr", "_path", "_sets", "__weakref__")

    def __init__(self, path=None, set=None):
        self._ptr = None
        self._path = os.fspath(path) if path is not None else None
        self._sets = []
        create = _require(_lib.scene_create, "taxis_scene_create")
        err = _lib.errbuf()
        ptr = create(_lib.encode(self._path), err, _lib.ERRLEN)
        if not ptr:
            raise SceneError(_lib.text(err), status=_lib.ERROR)
        self._ptr = ptr
        if set:
            for k, v in set.items():
                self[k] = v
            self.validate()

    @classmethod
    def _adopt(cls, ptr, path=None, sets=()):
        """A Scene owning the scene at ptr (made by the library)."""
        s = cls.__new__(cls)
        s._ptr = ptr
        s._path = path
        s._sets = list(sets)
        return s

    def __del__(self):
        ptr = getattr(self, "_ptr", None)
        if ptr and _lib.scene_free:
            _lib.scene_free(ptr)
            self._ptr = None

    # ---- the mapping --------------------------------------------------------

    def __getitem__(self, key):
        if not isinstance(key, str):
            raise SceneError(f"{key!r}: a scene key is a dotted name (str)")
        get = _require(_lib.scene_get, "taxis_scene_get")
        size = 256
        while True:
            buf = ctypes.create_string_buffer(size)
            rc = get(self._ptr, key.encode(), buf, size)
            if rc == _lib.OK:
                break
            if rc == _lib.E_KEY:
                raise SceneError(self._unknown(key), key=key, status=rc)
            if size > (1 << 24):
                raise SceneError(f"{key}: value too long to read", key=key, status=rc)
            size *= 8
        return _to_python(_lib.text(buf), key_type(key))

    def _unknown(self, key):
        """The library's message for an unknown key (its "did you mean")."""
        err = _lib.errbuf()
        probe = _require(_lib.scene_copy, "taxis_scene_copy")(self._ptr)
        try:
            _lib.scene_set(probe, key.encode(), b"0", err, _lib.ERRLEN)
        finally:
            _lib.scene_free(probe)
        return _lib.text(err) or f"{key}: unknown key"

    def __setitem__(self, key, value):
        if not isinstance(key, str):
            raise SceneError(f"{key!r}: a scene key is a dotted name (str)")
        kind = key_type(key) if _key_index(key) is not None else "text"
        val = _to_text(value, kind)
        err = _lib.errbuf()
        rc = _require(_lib.scene_set, "taxis_scene_set")(self._ptr, key.encode(), val.encode(), err,
                                                          _lib.ERRLEN)
        if rc != _lib.OK:
            raise SceneError(_lib.text(err), key=key, status=rc)
        self._sets.append((key, val))

    def __iter__(self):
        return iter(keys())

    def __len__(self):
        return _lib.scene_key_count()

    def __contains__(self, key):
        return isinstance(key, str) and _key_index(key) is not None

    def update(self, other=(), **kw):
        """Set several keys (a mapping or (key, value) pairs), then check them
        against each other (validate)."""
        items = other.items() if isinstance(other, Mapping) else other
        for k, v in items:
            self[k] = v
        for k, v in kw.items():
            self[k] = v
        self.validate()

    # ---- whole scene -------------------------------------------------------

    def validate(self):
        """Check the keys against each other (discs inside the domain, the init
        file readable, figure.steps within time.steps, ...): SceneError if not."""
        err = _lib.errbuf()
        if _lib.scene_validate(self._ptr, err, _lib.ERRLEN) != _lib.OK:
            raise SceneError(_lib.text(err), status=_lib.E_VALUE)

    def copy(self):
        """An independent copy."""
        ptr = _require(_lib.scene_copy, "taxis_scene_copy")(self._ptr)
        if not ptr:
            raise MemoryError("taxis_scene_copy")
        return Scene._adopt(ptr, self._path, self._sets)

    def __copy__(self):
        return self.copy()

    def __deepcopy__(self, memo):
        return self.copy()

    def to_yaml(self):
        """The scene as YAML, every key, as ``scene.resolved.yaml`` holds it: a
        file that loads back to the same scene."""
        p = _require(_lib.scene_to_yaml, "taxis_scene_to_yaml")(self._ptr)
        if not p:
            raise MemoryError("taxis_scene_to_yaml")
        try:
            return ctypes.string_at(p).decode()
        finally:
            _lib.free(p)

    def save(self, path):
        """Write to_yaml() to path."""
        with open(path, "w") as f:
            f.write(self.to_yaml())

    @property
    def path(self):
        """The file the scene was read from (None: the defaults)."""
        return self._path

    @property
    def sets(self):
        """The keys set since the file was read, as (key, text) pairs in order:
        what ``--set`` would be given to repeat this scene from its file."""
        return list(self._sets)

    def diff(self, other=None):
        """{key: (mine, other's)} for the keys that differ from other (default:
        the defaults)."""
        other = Scene() if other is None else other
        out = {}
        for k in keys():
            a, b = self[k], other[k]
            if a != b and not (isinstance(a, float) and isinstance(b, float) and math.isnan(a)
                               and math.isnan(b)):
                out[k] = (a, b)
        return out

    def __eq__(self, other):
        if not isinstance(other, Scene):
            return NotImplemented
        return not self.diff(other)

    __hash__ = None

    def __repr__(self):
        changed = {k: v[0] for k, v in self.diff().items()}
        head = f"taxis.Scene({self._path!r}" if self._path else "taxis.Scene("
        if not changed:
            return head + ")"
        body = ",\n    ".join(f"{k!r}: {v!r}" for k, v in changed.items())
        sep = ", " if self._path else ""
        return f"{head}{sep}set={{\n    {body}}})"

    def doc(self, key=None):
        """One key's one-line description, or a table of them all."""
        if key is not None:
            return key_doc(key)
        return "\n".join(f"{k:32s} {key_doc(k)}" for k in keys())
