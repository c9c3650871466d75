"""taxis.run, taxis.sweep, taxis.load_run: the command's folders and tables."""
import filecmp

import numpy as np
import pytest

import taxis
from conftest import DEFAULT, SMALL, command_run, read_csv

QUICK = {**SMALL, "time.steps": 12, "output.dump_every": 6}


def test_run_writes_the_commands_folder_and_returns_the_series(tmp_path):
    series = taxis.run(DEFAULT, out=tmp_path / "py", set=QUICK, frame=False)
    assert isinstance(series, np.recarray) and len(series) == 12
    assert list(series.step) == list(range(1, 13))
    assert series.dtype.names[:7] == ("step", "time", "structures", "active", "mass", "max_density",
                                      "signal_total")
    ref = command_run(tmp_path / "cmd", sets={k: str(v) for k, v in QUICK.items()})
    for f in ("series.csv", "structures.csv", "scene.resolved.yaml", "particles/000012.csv",
              "links/000006.csv", "checkpoint"):
        assert filecmp.cmp(tmp_path / "py" / f, ref / f, shallow=False), f


def test_run_a_scene_object_and_refusals(tmp_path):
    scene = taxis.Scene(DEFAULT, set=QUICK)
    scene["agents.count"] = 200
    s = taxis.run(scene, out=tmp_path / "a", frame=False)
    assert len(s) == 12
    assert taxis.load_run(tmp_path / "a").scene == scene
    with pytest.raises(taxis.SceneError, match="--force"):
        taxis.run(scene, out=tmp_path / "a")
    assert len(taxis.run(scene, out=tmp_path / "a", force=True, frame=False)) == 12
    with pytest.raises(taxis.SceneError, match="agents.cuont"):
        taxis.run(DEFAULT, out=tmp_path / "b", set={"agents.cuont": 1})
    assert not (tmp_path / "b").exists()
    # a scene of the defaults only has no file: run from its YAML
    d = taxis.Scene(set={"agents.count": 100, "time.steps": 5, "render.enabled": False})
    assert len(taxis.run(d, out=tmp_path / "c", frame=False)) == 5


def test_load_run(tmp_path):
    taxis.run(DEFAULT, out=tmp_path / "r", set={**QUICK, "render.enabled": True, "render.every": 6,
                                                "render.width": 64, "render.height": 64})
    run = taxis.load_run(tmp_path / "r", frame=False)
    assert len(run.series) == 12 and run.dump_steps == [0, 6, 12]
    p = run.particles(12)
    assert p.dtype.names == ("id", "x", "y", "u", "h", "vx", "vy", "ax", "ay", "state", "structure")
    assert len(p) == 400 and p.id.dtype == np.int64 and p.x.dtype == np.float64
    assert run.links(6).dtype.names == ("i", "j", "weight")
    assert sorted(run.frames) == [0, 6, 12] and run.frame(6).shape == (64, 64, 3)
    assert run.structures is not None and run.events is not None
    assert run.scene["time.steps"] == 12
    sim = taxis.Sim(run.scene)
    sim.step(12)
    assert np.array_equal(sim.positions, np.c_[p.x, p.y])
    assert "12 steps" in repr(run)


def test_three_point_sweep(tmp_path):
    spec = {"scene": DEFAULT, "set": {**QUICK, "agents.count": 200},
            "vary": {"agents.diffusivity": [1e-3, 1e-2, 1e-1]}, "seeds": [1]}
    res = taxis.sweep(spec, out=tmp_path / "s", jobs=2, frame=False)
    assert len(res) == 3 and list(res.status) == ["ok"] * 3
    assert list(res.run) == ["0000", "0001", "0002"]
    assert list(res["agents.diffusivity"]) == [1e-3, 1e-2, 1e-1]
    assert (tmp_path / "s" / "sweep.resolved.yaml").is_file()
    # each run is taxis run's with the same keys
    one = taxis.run(DEFAULT, out=tmp_path / "one", frame=False,
                    set={**QUICK, "agents.count": 200, "agents.diffusivity": 1e-2, "time.seed": 1})
    assert res.structures[1] == one.structures[-1] and res.max_density[1] == one.max_density[-1]
    again = taxis.sweep(tmp_path / "s" / "sweep.resolved.yaml", out=tmp_path / "s", frame=False)
    assert np.array_equal(again.structures, res.structures)  # resumed: nothing to run
    with pytest.raises(taxis.SceneError):
        taxis.sweep({"scene": DEFAULT, "vary": {"agents.nope": [1]}}, out=tmp_path / "bad")


def test_tables_as_dataframes_when_pandas_is_there(tmp_path):
    pd = pytest.importorskip("pandas")
    s = taxis.run(DEFAULT, out=tmp_path / "r", set=QUICK)
    assert isinstance(s, pd.DataFrame) and len(s) == 12
