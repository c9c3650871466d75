#!/usr/bin/env python3
"""Why a preference moves the joins' measures, or does not (README.md).

    /usr/bin/python3 scenes/behaviour/diagnose.py PREFER [SEED] [PERCEPTION]

Runs scenes/behaviour/none.yaml with behaviour.prefer = PREFER (strength
0.5; PERCEPTION 0: the zone radius) through the Python package (NumPy)
and, for the joins from no structure after step 60, prints: how long the
agent was free before it joined; the distance joins.csv gives (from where
it became free, or stood at step 0, to the joined centroid); the distance
from where detection last saw it free to that centroid; how many
structures it perceived there and whether it joined the nearest; and the
free agents' median speed |V + A|, to set against behaviour.strength.
Joins here are changes of an agent's structure id from -1, so a rename by
a merge is not told apart (joins.csv leaves those out): the figures are
for comparing preferences, not for reproducing joins.csv to the digit.
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
import taxis  # noqa: E402

prefer = sys.argv[1] if len(sys.argv) > 1 else "none"
seed = int(sys.argv[2]) if len(sys.argv) > 2 else 11
perception = float(sys.argv[3]) if len(sys.argv) > 3 else 0.2
sim = taxis.Sim(os.path.join(os.path.dirname(__file__), "none.yaml"),
                set={"render.enabled": "false", "video.enabled": "false", "figure.steps": "",
                     "output.dump_every": "0", "behaviour.prefer": prefer, "time.seed": str(seed),
                     "behaviour.perception": str(perception)})
a = float(sim.scene["domain.half_width"])
L = 2 * a
radius = perception if perception > 0 else 0.12  # the zone radius is at least h_min


def shortest(cx, cy, p):
    """Distance from p to (cx, cy), minimum image on the torus."""
    return math.hypot((cx - p[0] + a) % L - a, (cy - p[1] + a) % L - a)


n = sim.count
prev = np.full(n, -1)
anchor = sim.positions
last_free = anchor.copy()
free_since = np.zeros(n, int)
joins, speeds = [], []
for step in range(1, 301):
    seen_at = sim.positions  # what this step's detection sees
    sim.step()
    of = sim.structure_of
    centroids = {int(s.id): (s.cx, s.cy) for s in sim.structures}
    if step > 60:
        for i in np.nonzero((prev < 0) & (of >= 0))[0]:
            if int(of[i]) not in centroids:
                continue
            cx, cy = centroids[int(of[i])]
            near = [shortest(x, y, last_free[i]) for x, y in centroids.values()]
            d_last = shortest(cx, cy, last_free[i])
            joins.append((step - free_since[i], shortest(cx, cy, anchor[i]), d_last,
                          sum(d <= radius for d in near), d_last <= min(near)))
        free = prev < 0
        if free.any():
            v = sim.velocity_chemotaxis + sim.velocity_diffusion
            speeds.append(np.median(np.hypot(v[free, 0], v[free, 1])))
    last_free[of < 0] = seen_at[of < 0]
    left = (prev >= 0) & (of < 0)
    anchor[left] = sim.positions[left]
    free_since[left] = step
    joined = (of >= 0) & (of != prev)
    anchor[joined] = sim.positions[joined]
    prev = of.copy()
j = np.array(joins, float)
print(f"{prefer}, seed {seed}, perception {perception}: {len(j)} joins from no structure after step 60")
print(f"  steps free before the join: median {np.median(j[:, 0]):.0f}, mean {j[:, 0].mean():.1f}")
print(f"  distance from where it set out (joins.csv): mean {j[:, 1].mean():.4f}")
print(f"  distance from where it was last free: mean {j[:, 2].mean():.4f}")
print(f"  structures perceived there: mean {j[:, 3].mean():.2f}, more than one {(j[:, 3] > 1).mean():.2f}")
print(f"  joined the nearest from there: {j[:, 4].mean():.2f}")
print(f"  free agents' median |V + A|: {np.median(speeds):.3f} (behaviour.strength: 0.5)")
