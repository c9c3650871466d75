#!/usr/bin/env python3
"""The behaviour study's measures, from a sweep's folder (README.md).

    python3 scenes/behaviour/analyze.py SWEEP_DIR [--after 60]

For each run of SWEEP_DIR/results.csv, the joins of its joins.csv after
step --after: their number, the mean distance, age, members and density of
the structures joined, and the shares that were the closest / youngest /
least dense / smallest the agent perceived; then, for each preference and
strength, the mean over the seeds and each measure's change against
behaviour.prefer = none (or strength 0) on the same seeds. The measure a
preference should lower is marked: closer the distance, younger the age,
smaller the members, less_dense the density. Python 3 standard library only.
"""
import argparse
import csv
import os
import sys

MEASURES = ["distance", "structure_age", "structure_members", "structure_density"]
SHORT = {"distance": "distance", "structure_age": "age", "structure_members": "members",
         "structure_density": "density"}
FLAGS = ["closest", "youngest", "least_dense", "smallest"]
TARGET = {"closer": "distance", "younger": "structure_age", "smaller": "structure_members",
          "less_dense": "structure_density", "older": None, "none": None}


STEPS = [60, 100, 150, 200, 300]


def structures_at(path):
    """The structure count of series.csv at STEPS."""
    at = {}
    for r in csv.DictReader(open(path)):
        if int(r["step"]) in STEPS:
            at[int(r["step"])] = int(r["structures"])
    return at


def run_measures(path, after):
    rows = [r for r in csv.DictReader(open(path)) if int(r["step"]) > after]
    out = {"joins": len(rows)}
    for m in MEASURES + FLAGS:
        out[m] = sum(float(r[m]) for r in rows) / len(rows) if rows else float("nan")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep")
    ap.add_argument("--after", type=int, default=60)
    a = ap.parse_args()
    table = list(csv.DictReader(open(os.path.join(a.sweep, "results.csv"))))
    groups = {}
    for row in table:
        if row["status"] != "ok":
            print(f"run {row['run']}: {row['status']}, left out", file=sys.stderr)
            continue
        prefer = row.get("behaviour.prefer", "none")
        strength = row.get("behaviour.strength", "0.5")
        if prefer == "none" or float(strength) == 0:
            prefer, strength = "none", "0"
        m = run_measures(os.path.join(a.sweep, "runs", row["run"], "joins.csv"), a.after)
        m["structures"] = structures_at(os.path.join(a.sweep, "runs", row["run"], "series.csv"))
        groups.setdefault((prefer, strength), {})[row["seed"]] = m
    base = groups.get(("none", "0"), {})
    print(f"joins after step {a.after}, means over the seeds (change against none on the same seeds)")
    print(f"{'prefer':>10} {'strength':>8} {'seeds':>5} {'joins':>7} " +
          " ".join(f"{SHORT[m]:>17}" for m in MEASURES) + " " + " ".join(f"{f:>11}" for f in FLAGS))
    for (prefer, strength), by_seed in sorted(groups.items(), key=lambda k: (k[0][0] != "none", k[0])):
        seeds = sorted(by_seed)
        cells = []
        for m in MEASURES:
            v = sum(by_seed[s][m] for s in seeds) / len(seeds)
            common = [s for s in seeds if s in base]
            cell = f"{v:.4g}"
            if prefer != "none" and common:
                b = sum(base[s][m] for s in common) / len(common)
                mine = sum(by_seed[s][m] for s in common) / len(common)
                cell += f" ({100 * (mine - b) / b:+.1f}%)"
            if TARGET.get(prefer) == m:
                cell = "*" + cell
            cells.append(f"{cell:>17}")
        flags = [f"{sum(by_seed[s][f] for s in seeds) / len(seeds):>11.3f}" for f in FLAGS]
        joins = sum(by_seed[s]["joins"] for s in seeds) / len(seeds)
        print(f"{prefer:>10} {strength:>8} {len(seeds):>5} {joins:>7.0f} " + " ".join(cells) + " " +
              " ".join(flags))
    print("\nstructures at steps " + ", ".join(map(str, STEPS)) + ", means over the seeds")
    for (prefer, strength), by_seed in sorted(groups.items(), key=lambda k: (k[0][0] != "none", k[0])):
        seeds = sorted(by_seed)
        counts = [sum(by_seed[s]["structures"].get(k, 0) for s in seeds) / len(seeds) for k in STEPS]
        print(f"{prefer:>10} {strength:>8} " + " ".join(f"{c:6.1f}" for c in counts))


if __name__ == "__main__":
    main()
