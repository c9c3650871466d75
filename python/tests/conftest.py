"""Shared fixtures: the source tree, the command, small scenes run both ways.

Run against a build with (tests/python.cmake does):
    TAXIS_LIBRARY=build/libtaxis.so TAXIS_COMMAND=build/taxis PYTHONPATH=python \
        python3 -m pytest python/tests
"""
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import taxis

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = str(ROOT / "scenes" / "default.yaml")

# A small, quick version of the default scene (detection on): no frames, no
# movie, no montage; every key a string as --set takes it.
SMALL = {
    "agents.count": "400",
    "time.steps": "50",
    "render.enabled": "false",
    "video.enabled": "false",
    "figure.steps": "",
    "figure.plots": "false",
}


@pytest.fixture
def root():
    return ROOT


def command_run(out, scene=DEFAULT, sets=None, extra=()):
    """`taxis run SCENE --out OUT --set K=V ... --quiet`: the command itself."""
    argv = [taxis.command_path(), "run", str(scene), "--out", str(out), "--quiet", *extra]
    for k, v in (sets or {}).items():
        argv += ["--set", f"{k}={v}"]
    p = subprocess.run(argv, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return Path(out)


def read_csv(path):
    return taxis.read_table(path, frame=False)


def wrap(d, a=0.5):
    """A periodic difference folded into [-a, a)."""
    return (np.asarray(d) + a) % (2 * a) - a
