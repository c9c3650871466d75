"""taxis.Scene: typed keys, the library's validation and messages, YAML."""
import math

import pytest

import taxis
from conftest import DEFAULT


def test_defaults_and_file(tmp_path):
    d = taxis.Scene()
    assert d["agents.count"] == 2500 and isinstance(d["agents.count"], int)
    assert d["agents.mass"] == 4e-4 and isinstance(d["agents.mass"], float)
    assert d["detection.enabled"] is False
    p = tmp_path / "mine.yaml"
    p.write_text("agents:\n  count: 900\n  h_min: 0.07\ndetection:\n  enabled: true\n"
                 "render:\n  layers: [particles, signal]\n")
    s = taxis.Scene(p, set={"agents.count": 600})
    assert s["agents.count"] == 600                 # set= after the file
    assert s["detection.enabled"] is True and s["agents.h_min"] == 0.07
    assert s["render.layers"] == ["signal", "particles"]
    assert s["name"] == "mine"                      # the file's base name
    assert s.path == str(p) and s.sets == [("agents.count", "600")]


def test_set_typed_values():
    s = taxis.Scene()
    s["agents.diffusivity"] = 0.1
    s["detection.enabled"] = True
    s["render.layers"] = ["particles", "links"]
    s["time.steps"] = 12.0            # an integral float is an integer
    assert s["agents.diffusivity"] == 0.1
    assert s["detection.enabled"] is True
    assert s["render.layers"] == ["links", "particles"]   # drawing order
    assert s["time.steps"] == 12
    s["agents.sensitivity"] = 1 / 3   # a real goes through text and back exactly
    assert s["agents.sensitivity"] == 1 / 3


def test_misspelt_key_raises_scene_error_naming_it():
    with pytest.raises(taxis.SceneError) as e:
        taxis.Scene(DEFAULT, set={"agents.cuont": 600})
    assert "agents.cuont" in str(e.value)
    assert "count" in str(e.value)                # the did-you-mean
    assert e.value.key == "agents.cuont"
    assert e.value.status == taxis.E_KEY
    assert isinstance(e.value, ValueError) and isinstance(e.value, KeyError)
    with pytest.raises(taxis.SceneError, match="agents.cuont"):
        taxis.Scene()["agents.cuont"]
    assert taxis.Scene().get("agents.cuont", 7) == 7 and "agents.cuont" not in taxis.Scene()


def test_error_in_a_file_names_file_line_and_key(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("agents:\n  count: 100\n  diffusivty: 0.1\n")
    with pytest.raises(taxis.SceneError) as e:
        taxis.Scene(p)
    msg = str(e.value)
    assert msg.startswith(f"{p}:3: ") and "diffusivty" in msg and "diffusivity" in msg
    assert e.value.file == str(p) and e.value.line == 3


def test_rejected_value_leaves_the_scene_unchanged():
    s = taxis.Scene(set={"agents.count": 700})
    with pytest.raises(taxis.SceneError) as e:
        s["agents.count"] = -1
    assert e.value.key == "agents.count" and e.value.status == taxis.E_VALUE
    assert "agents.count" in str(e.value)
    with pytest.raises(taxis.SceneError):
        s["domain.boundary"] = "torus"
    assert s["agents.count"] == 700 and s["domain.boundary"] == "periodic"
    assert s.sets == [("agents.count", "700")]


def test_every_key_reads_and_sets_back_unchanged():
    s = taxis.Scene(DEFAULT)
    before = s.to_yaml()
    for k in taxis.keys():
        v = s[k]
        s[k] = v
        assert s[k] == v or (isinstance(v, float) and math.isnan(v)), k
    assert s.to_yaml() == before
    assert len(s) == len(taxis.keys()) > 60


def test_yaml_round_trip_and_copy(tmp_path):
    s = taxis.Scene(DEFAULT, set={"agents.count": 321, "signal.patches": 40})
    p = tmp_path / "again.yaml"
    s.save(p)
    t = taxis.Scene(p)
    assert t == s and t.to_yaml() == s.to_yaml()
    c = s.copy()
    c["agents.count"] = 5
    assert s["agents.count"] == 321 and c != s


def test_repr_shows_what_differs_from_the_defaults():
    s = taxis.Scene(set={"agents.count": 600, "signal.patches": 50})
    r = repr(s)
    assert "'agents.count': 600" in r and "'signal.patches': 50" in r
    assert "agents.mass" not in r
    assert repr(taxis.Scene()) == "taxis.Scene()"
    assert s.diff() == {"agents.count": (600, 2500), "signal.patches": (50, 100)}


def test_cross_key_check_runs_after_the_sets():
    # figure.steps of default.yaml reach step 300: fewer steps is refused...
    with pytest.raises(taxis.SceneError, match="figure.steps"):
        taxis.Scene(DEFAULT, set={"time.steps": 20})
    # ...unless the same set= fixes it
    assert taxis.Scene(DEFAULT, set={"time.steps": 20, "figure.steps": []})["figure.steps"] == []


def test_key_docs_and_types():
    assert taxis.key_type("agents.count") == "int"
    assert taxis.key_type("agents.mass") == "real"
    assert taxis.key_type("detection.enabled") == "bool"
    assert taxis.key_type("render.layers") == "list"
    assert taxis.key_doc("agents.count")
    with pytest.raises(taxis.SceneError):
        taxis.key_doc("agents.nope")
