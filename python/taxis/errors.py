"""The exceptions the package raises."""

import re


class TaxisError(Exception):
    """Base of taxis's own exceptions."""


class SceneError(TaxisError, ValueError, KeyError):
    """A scene key or value the library refused, with the library's message:
    ``file:line: key: what is wrong`` (``--set: key: ...`` for a value set by
    name), an unknown key with the nearest valid name ("did you mean ...").

    ``key`` is the dotted key at fault (None when the message names none),
    ``file`` and ``line`` where it was set (None when not from a file),
    ``status`` the library's status (``taxis.E_KEY``, ``taxis.E_VALUE``, ...).
    A SceneError is a ValueError, and a KeyError too, so that a Scene reads
    as a mapping (``scene.get(key, default)``, ``key in scene``).
    """

    _where = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+): (?P<key>[A-Za-z0-9_.]+): ")
    _set = re.compile(r"^--set: (?P<key>[A-Za-z0-9_.]+): ")

    def __init__(self, message, key=None, status=None):
        super().__init__(message)
        self.message = message
        self.status = status
        self.file = self.line = None
        m = self._where.match(message)
        if m:
            self.file, self.line, key = m["file"], int(m["line"]), key or m["key"]
        else:
            m = self._set.match(message)
            if m:
                key = key or m["key"]
        self.key = key

    def __str__(self):  # not KeyError's repr() of the message
        return self.message


class SimError(TaxisError, RuntimeError):
    """A step, a snapshot, a checkpoint or a frame failed; the message names
    the step and the agent or patch (the library's). After a failed step the
    simulation is not to be stepped again (``Sim.failed``)."""
