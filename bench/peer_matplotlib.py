#!/usr/bin/env python3
"""peer_matplotlib.py RUN_DIR OUT_DIR [WIDTH HEIGHT]: the matplotlib peer of
`taxis run`'s frames, for bench/peer_matplotlib.sh.

Draws, for every particle dump of RUN_DIR (particles/NNNNNN.csv with its
links/NNNNNN.csv), what a taxis frame shows: a heatmap over the domain (the
agents' counts on the patch grid: the signal is not dumped, and the values
do not change the cost of drawing them), the links as line segments shaded
by weight, the agents as discs coloured by structure, the step and structure
count as a title and a colorbar, at WIDTH x HEIGHT pixels (1920 x 1080 by
default) into OUT_DIR/NNNNNN.png. The Agg backend, numpy and matplotlib's
collections (LineCollection, scatter): the usual fast way to draw many
primitives with matplotlib. Prints the seconds spent drawing and saving.
"""
import csv
import os
import re
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402


def resolved(run_dir):
    """half width, patches, periodic and particle radius of the run"""
    text = open(os.path.join(run_dir, "scene.resolved.yaml")).read()

    def get(key, default):
        m = re.search(r"^\s*" + key + r":\s*([^\s#]+)", text, re.M)
        return m.group(1) if m else default

    return (float(get("half_width", "1")), int(get("patches", "100")),
            get("boundary", "periodic") == "periodic", float(get("particle_radius", "0.004")))


def read_csv(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        rows = [row for row in r]
    return head, rows


def main():
    run_dir, out_dir = sys.argv[1], sys.argv[2]
    W = int(sys.argv[3]) if len(sys.argv) > 3 else 1920
    H = int(sys.argv[4]) if len(sys.argv) > 4 else 1080
    a, P, periodic, radius = resolved(run_dir)
    os.makedirs(out_dir, exist_ok=True)
    dumps = sorted(f for f in os.listdir(os.path.join(run_dir, "particles")) if f.endswith(".csv"))
    dpi = 100
    t_draw = 0.0
    for name in dumps:
        head, rows = read_csv(os.path.join(run_dir, "particles", name))
        col = {h: k for k, h in enumerate(head)}
        pts = np.array([[float(r[col["x"]]), float(r[col["y"]])] for r in rows])
        struct = np.array([int(r[col["structure"]]) for r in rows])
        links = np.zeros((0, 3))
        lpath = os.path.join(run_dir, "links", name)
        if os.path.exists(lpath):
            _, lrows = read_csv(lpath)
            if lrows:
                links = np.array([[float(v) for v in r[:3]] for r in lrows])
        t0 = time.perf_counter()
        fig = plt.figure(figsize=(W / dpi, H / dpi), dpi=dpi)
        side = (H - 60) / H
        ax = fig.add_axes([0.5 - 0.5 * side * H / W, 0.02, side * H / W, side])
        cax = fig.add_axes([0.5 + 0.5 * side * H / W + 0.01, 0.1, 0.012, side - 0.2])
        counts, _, _ = np.histogram2d(pts[:, 0], pts[:, 1], bins=P, range=[[-a, a], [-a, a]])
        im = ax.imshow(counts.T + 0.01, origin="lower", extent=(-a, a, -a, a), cmap="magma",
                       norm=LogNorm(vmin=0.01, vmax=300), interpolation="nearest")
        fig.colorbar(im, cax=cax, label="agents a patch (log)")
        if len(links):
            i = links[:, 0].astype(int)
            j = links[:, 1].astype(int)
            w = links[:, 2]
            p0 = pts[i]
            d = pts[j] - p0
            if periodic:
                d -= 2 * a * np.round(d / (2 * a))
            segs = np.stack([p0, p0 + d], axis=1)
            shade = 0.2 + 0.8 * w / w.max() if w.max() > 0 else np.full(len(w), 0.2)
            ax.add_collection(LineCollection(segs, colors=plt.cm.Greys(shade), linewidths=1.0))
        # a disc of `radius` domain units: its area in points^2
        px_per_unit = side * H / (2 * a)
        s = (2 * radius * px_per_unit * 72 / dpi) ** 2
        ax.scatter(pts[:, 0], pts[:, 1], s=s, c=plt.cm.tab20((struct % 20) / 19.0), linewidths=0.5,
                   edgecolors="k", zorder=3)
        ax.set_xlim(-a, a)
        ax.set_ylim(-a, a)
        ax.set_xticks([])
        ax.set_yticks([])
        step = int(name.split(".")[0])
        ax.set_title("step %d    structures: %d" % (step, len(set(struct[struct >= 0]))))
        fig.savefig(os.path.join(out_dir, name.replace(".csv", ".png")), dpi=dpi)
        plt.close(fig)
        t_draw += time.perf_counter() - t0
    print("%d frames drawn and saved by matplotlib in %.2f s (%.3f s a frame)" %
          (len(dumps), t_draw, t_draw / max(len(dumps), 1)))


if __name__ == "__main__":
    main()
