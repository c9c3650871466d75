"""python_step.py: Sim.step()'s cost against the C loop's and the command's
on the paper's run (2500 agents, the default scene's keys, 1000 steps, no
frames), one thread (not a test).

    TAXIS_LIBRARY=build/libtaxis.so PYTHONPATH=python python3 bench/python_step.py build [ROUNDS] [STEPS]

Each round runs, one after the other: taxis_bench paper 1 STEPS (the C
loop), Sim.step(STEPS) (one call), STEPS calls of Sim.step(), the same with
a constant add_velocity callback, and `taxis run` of the same scene. It
prints each one's CPU seconds a step (user + system of the process doing
the stepping: on a loaded machine far steadier than wall time, which is
printed beside it), the medians over the rounds, and the load average.
"""
import os
import re
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

import taxis

build = sys.argv[1] if len(sys.argv) > 1 else "build"
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 1000
PAPER = {"render.enabled": False, "video.enabled": False, "time.cfl_action": "warn",
         "time.steps": steps, "figure.steps": [], "figure.plots": False}


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def c_loop():
    out = subprocess.run([os.path.join(build, "taxis_bench"), "paper", "1", str(steps)],
                         capture_output=True, text=True, check=True).stdout
    wall = float(re.search(r"\(([\d.]+) ms/step", out).group(1)) / 1e3
    cpu = float(re.search(r"cpu ([\d.]+) s", out).group(1)) / steps
    return cpu, wall


def python(calls, hook=False):
    sim = taxis.Sim(taxis.Scene(set=PAPER), threads=1)
    if hook:
        sim.add_velocity(lambda s: np.array([0.0, 0.0]))
    c0, t0 = time.process_time(), time.perf_counter()
    if calls == 1:
        sim.step(steps)
    else:
        for _ in range(steps):
            sim.step()
    return (time.process_time() - c0) / steps, (time.perf_counter() - t0) / steps


def command(scene_path, out):
    c0, t0 = child_cpu(), time.perf_counter()
    subprocess.run([taxis.command_path(), "run", scene_path, "--out", out, "--force", "--threads", "1",
                    "--quiet"], check=True)
    return (child_cpu() - c0) / steps, (time.perf_counter() - t0) / steps


cases = ["C loop (taxis_bench paper)", "Sim.step(n)", "n x Sim.step()", "n x Sim.step() + hook",
         "taxis run (whole command)"]
got = {c: [] for c in cases}
with tempfile.TemporaryDirectory() as tmp:
    scene_path = os.path.join(tmp, "paper.yaml")
    taxis.Scene(set=PAPER).save(scene_path)
    for r in range(rounds):
        got[cases[0]].append(c_loop())
        got[cases[1]].append(python(1))
        got[cases[2]].append(python(steps))
        got[cases[3]].append(python(steps, hook=True))
        got[cases[4]].append(command(scene_path, os.path.join(tmp, "run")))
        print(f"round {r + 1}: " + "  ".join(f"{1e3 * got[c][-1][0]:.3f}" for c in cases), flush=True)

base = np.median([g[0] for g in got[cases[0]]])
print(f"\n{steps} steps of 2500 agents, 1 thread, {rounds} rounds; load average "
      f"{' '.join(f'{x:.1f}' for x in os.getloadavg())}")
print(f"{'':30s} {'cpu ms/step':>12s} {'vs C loop':>10s} {'wall ms/step':>13s}")
for c in cases:
    cpu = np.median([g[0] for g in got[c]])
    wall = np.median([g[1] for g in got[c]])
    print(f"{c:30s} {1e3 * cpu:12.3f} {cpu / base:10.3f} {1e3 * wall:13.3f}")
