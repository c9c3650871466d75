"""Sim.render: the command's frames, as arrays."""
import numpy as np
import pytest

import taxis
from conftest import DEFAULT, SMALL, command_run

FRAMES = {**SMALL, "time.steps": "10", "render.enabled": "true", "render.every": "10",
          "render.width": "160", "render.height": "128", "render.png": "true"}


def test_render_equals_the_commands_frame(tmp_path):
    out = command_run(tmp_path / "run", sets=FRAMES)
    sim = taxis.Sim(taxis.Scene(DEFAULT, set=FRAMES))
    first = sim.render()
    assert first.shape == (128, 160, 3) and first.dtype == np.uint8
    assert np.array_equal(first, taxis.read_png(out / "frames" / "000000.png"))
    sim.step(10)
    img = sim.render()
    frame = taxis.read_png(out / "frames" / "000010.png")
    assert np.array_equal(img, frame)
    assert not np.array_equal(img, first)       # the agents moved: another frame


def test_render_size_layers_and_png(tmp_path):
    sim = taxis.Sim(taxis.Scene(DEFAULT, set=SMALL))
    sim.step(3)
    img = sim.render(width=96, height=64)
    assert img.shape == (64, 96, 3) and img.std() > 0
    dots = sim.render(width=96, height=64, layers=["particles"])
    assert dots.shape == img.shape and not np.array_equal(dots, img)
    again = sim.render(width=96, height=64)         # the kept renderer draws the same
    assert np.array_equal(again, img)
    p = tmp_path / "f.png"
    saved = sim.save_png(p, width=96, height=64)
    assert np.array_equal(taxis.read_png(p), saved) and np.array_equal(saved, img)
    with pytest.raises(taxis.SceneError, match="render.layers"):
        sim.render(layers=["particels"])
