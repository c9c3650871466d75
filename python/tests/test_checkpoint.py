"""Sim.save / Sim.load: the command's checkpoint file, both ways."""
import numpy as np
import pytest

import taxis
from conftest import DEFAULT, SMALL, command_run


def test_save_load_round_trip_goes_on_bit_for_bit(tmp_path):
    scene = taxis.Scene(DEFAULT, set=SMALL)
    sim = taxis.Sim(scene)
    sim.step(20)
    p = tmp_path / "ck"
    sim.save(p)
    back = taxis.Sim.load(p, scene)
    assert back.steps == 20 and back.count == sim.count
    assert np.array_equal(back.positions, sim.positions)
    sim.step(30)      # past time.steps = 50 too
    back.step(30)
    for name in ("positions", "density", "signal", "structure_of"):
        assert np.array_equal(getattr(back, name), getattr(sim, name)), name
    assert np.array_equal(back.links, sim.links)
    sim.save(p)
    assert taxis.Sim.load(p, scene).steps == 50


def test_load_the_commands_checkpoint(tmp_path):
    out = command_run(tmp_path / "run", sets={**SMALL, "time.steps": "20"})
    run = taxis.load_run(out)
    sim = run.sim()                     # scene.resolved.yaml beside it
    assert sim.steps == 20
    straight = taxis.Sim(taxis.Scene(DEFAULT, set=SMALL))
    straight.step(30)
    sim.step(10)
    assert np.array_equal(sim.positions, straight.positions)
    assert np.array_equal(sim.density, straight.density)


def test_another_scene_is_refused(tmp_path):
    sim = taxis.Sim(taxis.Scene(DEFAULT, set=SMALL))
    sim.step(2)
    sim.save(tmp_path / "ck")
    with pytest.raises(taxis.SimError, match="scene"):
        taxis.Sim.load(tmp_path / "ck", taxis.Scene(DEFAULT, set={**SMALL, "agents.mass": 5e-4}))
    with pytest.raises(taxis.SimError, match="scene.resolved.yaml"):
        taxis.Sim.load(tmp_path / "ck")
    (tmp_path / "junk").write_bytes(b"not a checkpoint")
    with pytest.raises(taxis.SimError):
        taxis.Sim.load(tmp_path / "junk", sim.scene)
