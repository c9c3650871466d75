#!/usr/bin/env python3
"""vtk_readback.py RUN_DIR: the VTK files of a taxis run, read with VTK's own
readers, hold the same numbers as its CSV dumps, to the bit.

For every dump listed in particles.pvd: the .vtu's points and point data
equal particles/NNNNNN.csv column for column (the agents' type with
differentiation, and no type array without it) (CSV values are written with
17 significant digits, so Python's float() gives back the very double);
its line cells and their weights equal links/NNNNNN.csv; every agent has a
vertex cell. The .vti spans the domain with P x P cells whose signal adds
up to the sidecar's signal_total. The .vtp's centroids and columns equal
structures.csv's rows of that step. Times in the .pvd files are step*dt.
Exits 1 with a message on the first mismatch."""
import csv
import json
import os
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkIOXML import (vtkXMLImageDataReader, vtkXMLPolyDataReader,
                                 vtkXMLUnstructuredGridReader)


def values(arr):
    """A VTK array's values as Python numbers (components interleaved)."""
    return [arr.GetValue(k) for k in range(arr.GetNumberOfValues())]


run = sys.argv[1]
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL:", msg, file=sys.stderr)


def read(reader_class, path):
    r = reader_class()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        fail(f"{path}: VTK reader error {r.GetErrorCode()}")
    return r.GetOutput()


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def same(what, got, want):
    """got, want: lists of Python numbers. Exact equality."""
    if len(got) != len(want):
        fail(f"{what}: {len(got)} values, CSV has {len(want)}")
        return
    for k, (g, w) in enumerate(zip(got, want)):
        if g != w:
            fail(f"{what}[{k}]: VTK {g!r} != CSV {w!r}")
            return


def collection(name):
    path = os.path.join(run, name + ".pvd")
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


scene_dt = None
with open(os.path.join(run, "scene.resolved.yaml")) as f:
    section = None
    for line in f:
        if not line.startswith(" "):
            section = line.strip().rstrip(":")
        elif section == "time" and line.strip().startswith("dt:"):
            scene_dt = float(line.split(":", 1)[1])

structures_csv = {}
if os.path.exists(os.path.join(run, "structures.csv")):
    for r in rows(os.path.join(run, "structures.csv")):
        structures_csv.setdefault(int(r["step"]), []).append(r)

particles = collection("particles")
if not particles:
    fail("particles.pvd lists no dump")
checked = 0
for time, rel in particles:
    step = int(os.path.basename(rel).split(".")[0])
    if time != step * scene_dt:
        fail(f"particles.pvd: time {time!r} of step {step} is not step*dt = {step * scene_dt!r}")
    grid = read(vtkXMLUnstructuredGridReader, os.path.join(run, rel))
    agents = rows(os.path.join(run, "particles", f"{step:06d}.csv"))
    n = len(agents)
    if grid.GetNumberOfPoints() != n:
        fail(f"{rel}: {grid.GetNumberOfPoints()} points, CSV has {n} agents")
        continue
    pts = values(grid.GetPoints().GetData())
    same(f"{rel} points x", pts[0::3], [float(a["x"]) for a in agents])
    same(f"{rel} points y", pts[1::3], [float(a["y"]) for a in agents])
    same(f"{rel} points z", pts[2::3], [0.0] * n)
    pd = grid.GetPointData()
    for col in ("x", "y", "u", "h", "vx", "vy", "ax", "ay"):
        same(f"{rel} {col}", values(pd.GetArray(col)), [float(a[col]) for a in agents])
    # type: with differentiation only, in both or in neither
    typed = "type" in agents[0] if agents else False
    if (pd.GetArray("type") is not None) != typed:
        fail(f"{rel}: a type array {'missing' if typed else 'without differentiation'}")
    for col in ("id", "state", "structure") + (("type",) if typed else ()):
        same(f"{rel} {col}", values(pd.GetArray(col)), [int(a[col]) for a in agents])
    # cells: a vertex an agent, then a line a link with its weight
    links = rows(os.path.join(run, "links", f"{step:06d}.csv"))
    types = values(grid.GetCellTypesArray())
    if types[:n] != [1] * n or types[n:] != [3] * len(links):
        fail(f"{rel}: cells are not {n} vertices then {len(links)} lines")
    conn = values(grid.GetCells().GetConnectivityArray())
    same(f"{rel} vertex cells", conn[:n], list(range(n)))
    same(f"{rel} link i", conn[n::2], [int(l["i"]) for l in links])
    same(f"{rel} link j", conn[n + 1::2], [int(l["j"]) for l in links])
    weight = values(grid.GetCellData().GetArray("weight"))
    same(f"{rel} link weights", weight[n:], [float(l["weight"]) for l in links])
    same(f"{rel} link flags", values(grid.GetCellData().GetArray("link")),
         [0] * n + [1] * len(links))

    side = json.load(open(os.path.join(run, "particles", f"{step:06d}.json")))
    if side["step"] != step or side["time"] != time or side["agents"] != n:
        fail(f"particles/{step:06d}.json: {side} does not match the dump")
    img = read(vtkXMLImageDataReader, os.path.join(run, "signal", f"{step:06d}.vti"))
    dims = img.GetDimensions()
    P = dims[0] - 1
    a = side["half_width"]
    sig = values(img.GetCellData().GetArray("signal"))
    bounds = img.GetBounds()
    if dims[1] - 1 != P or len(sig) != P * P or bounds[0] != -a or abs(bounds[1] - a) > 1e-12:
        fail(f"signal/{step:06d}.vti: dims {dims}, bounds {bounds}, {len(sig)} values")
    vol = (2 * a / P) ** 2
    total = sum(sig)
    if abs(total * vol - side["signal_total"]) > 1e-12 * max(1.0, abs(side["signal_total"])):
        fail(f"signal/{step:06d}.vti: total {total * vol!r} != {side['signal_total']!r}")

    vtp_path = os.path.join(run, "structures", f"{step:06d}.vtp")
    if os.path.exists(vtp_path):
        poly = read(vtkXMLPolyDataReader, vtp_path)
        want = structures_csv.get(step, [])
        if poly.GetNumberOfPoints() != len(want) or poly.GetNumberOfVerts() != len(want):
            fail(f"{vtp_path}: {poly.GetNumberOfPoints()} structures, CSV has {len(want)}")
        elif want:
            c = values(poly.GetPoints().GetData())
            same(f"{vtp_path} cx", c[0::3], [float(r["cx"]) for r in want])
            same(f"{vtp_path} cy", c[1::3], [float(r["cy"]) for r in want])
            for col in ("area", "mean_weight", "max_weight"):
                same(f"{vtp_path} {col}", values(poly.GetPointData().GetArray(col)),
                     [float(r[col]) for r in want])
            for col in ("id", "members", "birth_step"):
                same(f"{vtp_path} {col}", values(poly.GetPointData().GetArray(col)),
                     [int(r[col]) for r in want])
    checked += 1

for name in ("signal", "structures"):
    if os.path.exists(os.path.join(run, name + ".pvd")):
        times = [t for t, _ in collection(name)]
        if times != [t for t, _ in particles]:
            fail(f"{name}.pvd: times {times} differ from particles.pvd's")

if failures:
    sys.exit(1)
print(f"vtk_readback: {checked} dumps equal their CSV")
