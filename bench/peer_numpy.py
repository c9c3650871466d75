"""peer_numpy.py: taxis against a vectorised NumPy/SciPy version of its model
on collapsing dynamics (not a test).

    /usr/bin/python3 bench/peer_numpy.py TAXIS[:TAXIS...] [N] [STEPS] [ROUNDS]

The state: `taxis run` of N agents (default 10^5) with the model's defaults
(periodic, netlogo scheme, per-agent deposit, whose groups collapse:
docs/MODEL.md 3), agents.mass = 1/N, signal.gradient = difference and
time.cfl_action = clamp (the plain gradient drives the clamped agents onto
one point: docs/MODEL.md 2.5), for 300 steps; its last dump is the start of both. Then, ROUNDS times (default 3),
alternated: the NumPy step (cKDTree zones of nu + 1 agents, the cubic
kernel's density and gradient sums, the netlogo signal, V from the patch
centres within each zone (the difference form), the clamped Euler move) for STEPS steps (default
5), and `taxis run` from the dump for 5 and for 5 + TAXIS_STEPS steps
(environment, default 8 STEPS: the difference is that many steps without
the start-up, long enough that a few milliseconds of noise in either run
do not count) for each build given (colon-separated, e.g. main's and a
branch's, alternated). Prints seconds a step of each, medians, the ratios
and the load average.
"""
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.spatial import cKDTree

builds = (sys.argv[1] if len(sys.argv) > 1 else "build/taxis").split(":")
taxis = builds[0]
N = int(sys.argv[2]) if len(sys.argv) > 2 else 100000
STEPS = int(sys.argv[3]) if len(sys.argv) > 3 else 5
ROUNDS = int(sys.argv[4]) if len(sys.argv) > 4 else 3
TAXIS_STEPS = int(os.environ.get("TAXIS_STEPS", 8 * STEPS))
A, NU, P, DA, CHI, DS, ALPHA, BETA, DT = 0.5, 20, 100, 1e-2, 0.1, 0.2, 0.3, 0.1, 1e-3
M = 1.0 / N
DELTA = 2 * A / P
SIGMA = 40.0 / (7.0 * np.pi)
BLOCK = 4096  # agents whose patch windows are formed at once
SCENE = """name: peer
agents: {count: %d, mass: %r}
render: {enabled: false}
figure: {steps: []}
signal: {gradient: difference}
time: {steps: 300, cfl_action: clamp}
""" % (N, M)


def wrap(d):
    """Minimum image of a displacement on the torus of side 2A."""
    return d - 2 * A * np.round(d / (2 * A))


def cubic(q, h):
    """W and W' / r of the cubic kernel at q = r / h (W' / r = 0 at r = 0)."""
    c = SIGMA / h**2
    w = np.where(q <= 0.5, 1 - 6 * q**2 + 6 * q**3, 2 * (1 - q) ** 3) * c
    dw = np.where(q <= 0.5, -12 * q + 18 * q**2, -6 * (1 - q) ** 2) * c / h
    w = np.where(q <= 1, w, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        g = np.where((q > 0) & (q <= 1), dw / (q * h), 0.0)
    return w, g


def chemotaxis(x, y, h, px, py, s):
    """V_i = chi sum_p (s_p - s_p(i)) vol_p grad W(x_i - x_p, h_i) (docs/MODEL.md 2.5)."""
    k = min(int(np.ceil(h.max() / DELTA)), (P - 1) // 2)
    off = np.arange(-k, k + 1)
    cx = (px[:, None] + off[None, :]) % P
    cy = (py[:, None] + off[None, :]) % P
    ddx = wrap(x[:, None] - (-A + (cx + 0.5) * DELTA))[:, None, :]
    ddy = wrap(y[:, None] - (-A + (cy + 0.5) * DELTA))[:, :, None]
    r = np.sqrt(ddx**2 + ddy**2)
    _, gp = cubic(r / h[:, None, None], h[:, None, None])
    sp = (s[cy[:, :, None], cx[:, None, :]] - s[py, px][:, None, None]) * DELTA**2
    return CHI * (sp * gp * ddx).sum(axis=(1, 2)), CHI * (sp * gp * ddy).sum(axis=(1, 2))


def step(x, y, s):
    """One step of the model (docs/MODEL.md 5) on positions x, y and signal s."""
    pos = np.stack([x + A, y + A], axis=1) % (2 * A)
    dist, idx = cKDTree(pos, boxsize=2 * A).query(pos, k=NU + 1)
    h = dist[:, NU]
    q = dist / h[:, None]
    w, g = cubic(q, h[:, None])
    u = M * w.sum(axis=1)
    dx, dy = wrap(x[:, None] - x[idx]), wrap(y[:, None] - y[idx])
    gx, gy = M * (g * dx).sum(axis=1), M * (g * dy).sum(axis=1)
    # the signal: production agent by agent, diffusion to the 8 neighbours
    px = np.clip(((x + A) / DELTA).astype(int), 0, P - 1)
    py = np.clip(((y + A) / DELTA).astype(int), 0, P - 1)
    s = s + np.bincount(py * P + px, weights=ALPHA * u, minlength=P * P).reshape(P, P)
    nb = sum(np.roll(np.roll(s, i, 0), j, 1) for i in (-1, 0, 1) for j in (-1, 0, 1) if i or j)
    s = (1 - DS) * s + DS / 8 * nb
    # V from the patch centres within each zone, a window of patches around
    # the agent's own as wide as the widest zone of a block of agents
    vx, vy = np.empty(len(x)), np.empty(len(x))
    for b in range(0, len(x), BLOCK):
        e = slice(b, b + BLOCK)
        vx[e], vy[e] = chemotaxis(x[e], y[e], h[e], px[e], py[e], s)
    s = (1 - BETA) * s
    ax, ay = -DA / u * gx, -DA / u * gy
    mx, my = DT * (vx + ax), DT * (vy + ay)
    ln = np.hypot(mx, my)
    f = np.where(ln > h, h / np.maximum(ln, 1e-300), 1.0)
    return (x + f * mx + A) % (2 * A) - A, (y + f * my + A) % (2 * A) - A, s


def run_taxis(scene, out, steps, init=None, exe=None):
    # the peer counts no density groups: neither does taxis here
    args = [exe or taxis, "run", scene, "--out", out, "--force", "--quiet", "--set", "time.steps=%d" % steps,
            "--set", "output.groups_every=0"]
    if init:
        args += ["--set", "agents.init=file", "--set", "agents.init_file=" + init]
    t0 = time.perf_counter()
    subprocess.run(args, check=True)
    return time.perf_counter() - t0


def main():
    tmp = tempfile.mkdtemp(prefix="taxis-peer.")
    scene = os.path.join(tmp, "peer.yaml")
    with open(scene, "w") as f:
        f.write(SCENE)
    start = os.path.join(tmp, "start")
    subprocess.run([taxis, "run", scene, "--out", start, "--quiet", "--set", "output.dump_every=300"],
                   check=True)
    dump = os.path.join(start, "particles", "000300.csv")
    with open(dump) as f:
        cols = f.readline().strip().split(",")
    xy = np.loadtxt(dump, delimiter=",", skiprows=1, usecols=(cols.index("x"), cols.index("y")))
    init = os.path.join(tmp, "init.csv")
    np.savetxt(init, xy, delimiter=",", header="x,y", comments="", fmt="%.17g")
    tn, tt = [], {exe: [] for exe in builds}
    load0 = open("/proc/loadavg").read().split()[:3]
    for _ in range(ROUNDS):
        x, y, s = xy[:, 0].copy(), xy[:, 1].copy(), np.zeros((P, P))
        t0 = time.perf_counter()
        for _ in range(STEPS):
            x, y, s = step(x, y, s)
        tn.append((time.perf_counter() - t0) / STEPS)
        for exe in builds:
            a = run_taxis(scene, os.path.join(tmp, "a"), 5, init, exe)
            b = run_taxis(scene, os.path.join(tmp, "b"), 5 + TAXIS_STEPS, init, exe)
            tt[exe].append(max(b - a, 1e-9) / TAXIS_STEPS)
    n = float(np.median(tn))
    print("N %d from a collapsing state (300 steps of taxis), %d rounds, medians; NumPy %d steps, taxis %d:"
          % (N, ROUNDS, STEPS, TAXIS_STEPS))
    print("  numpy/scipy %.4f s a step (%s)" % (n, " ".join("%.4f" % v for v in tn)))
    for exe in builds:
        t = float(np.median(tt[exe]))
        print("  taxis       %.4f s a step (%s), ratio %.1f: %s"
              % (t, " ".join("%.4f" % v for v in tt[exe]), n / t, exe))
    print("  load average %s before, %s after" % (load0, open("/proc/loadavg").read().split()[:3]))
    subprocess.run(["rm", "-rf", tmp], check=False)


if __name__ == "__main__":
    main()
