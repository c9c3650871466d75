#!/usr/bin/env python3
"""Analyse the particle dumps of a taxis run (Python 3 standard library only).

    analyze.py groups RUN_DIR [--link B] [--min M] [--steps S,S,...]
        Density clustering of every dump RUN_DIR/particles/NNNNNN.csv:
        friends-of-friends (grid hashing + union-find) with linking length B
        (default 0.01, half the mean spacing of 2500 agents in the unit
        square), minimum image on a periodic domain; a group is a component
        of >= M agents (default 10). Prints per dump: step, groups, agents in
        groups, largest group, and, when the run had detection on, the
        detected structures (>= 2 and >= M members), the active agents and
        the adjusted Rand index between the two partitions (agents outside
        any group / structure count as singletons).

    analyze.py discs RUN_DIR [--link B] [--min M] [--steps ...]
        The groups' shape and springs per dump, medians over the groups
        (ranges in brackets): R95, the radius about the centroid holding 95%
        of the members; flat, the interior flatness: the members' surface
        density in the annulus 0.4-0.6 R95 over that in the central disc
        r < 0.3 R95 (1 = flat, > 1 a hole or ring, < 1 a peak; groups with
        R95 < 1e-5, points, are counted apart); the stacked profile of all
        groups at r/R95 in tenths (surface density over its mean inside R95);
        and the springs about the centroid: kV = -sum(V.d)/sum(d.d) and
        kA = sum(A.d)/sum(d.d) (d the offset from the centroid at the
        positions before the dump's move, x - dt (V + A)), dt kV, and the
        balance |sum (V + A).d| / sum |V.d|. --list adds one line a group:
        members, centroid, R95, flatness, dt kV (to choose a render.view).

    analyze.py spread RUN_DIR
        Fig. 2 check: spread about the centroid, mean |x - xbar|^2, at every
        dump against the free-space heat-equation law
        spread(t) = spread(0) + 4 Da t; prints the measured growth, 4 Da t
        and their ratio. Da and dt are read from scene.resolved.yaml.

    analyze.py weights RUN_DIR [RUN_DIR...] [--link B] [--min M] [--steps ...]
        Fig. 5's evidence, one line a run and dump: the groups, the
        structures of >= M members and the ARI (as `groups` computes them
        from the dump), series.csv's own groups and ari of that step, the
        Spearman rank correlation between the structures' age (step -
        birth_step) and their mean link weight (structures.csv, >= M
        members; average ranks for ties), and the links' median weight
        and coefficient of variation (sd / mean, links/NNNNNN.csv).

    analyze.py summary RUN_DIR [RUN_DIR...] [--link B] [--min M] [--steps ...]
        One line per run: the group counts at the chosen steps (default all
        dumps), plus the largest Courant number in series.csv and the
        number of steps with clamped agents.
"""
import csv
import math
import os
import sys


def read_scene(run):
    """Minimal reader of scene.resolved.yaml: {"section.key": "value"}."""
    out = {}
    path = os.path.join(run, "scene.resolved.yaml")
    section = None
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].rstrip() if not line.lstrip().startswith("name") else line.rstrip()
            if not line.strip():
                continue
            if not line.startswith(" "):
                k, _, v = line.partition(":")
                section = k.strip()
                if v.strip():
                    out[section] = v.strip().strip('"')
            else:
                k, _, v = line.strip().partition(":")
                out[section + "." + k.strip()] = v.strip().strip('"')
    return out


def dumps(run):
    d = os.path.join(run, "particles")
    if not os.path.isdir(d):
        return []
    steps = []
    for name in os.listdir(d):
        if name.endswith(".csv") and name[:-4].isdigit():
            steps.append(int(name[:-4]))
    return sorted(steps)


def read_dump(run, step):
    rows = []
    with open(os.path.join(run, "particles", "%06d.csv" % step)) as f:
        for r in csv.DictReader(f):
            rows.append(r)
    return rows


def fof(xs, ys, b, half, periodic):
    """Friends-of-friends components: labels (root index) per point."""
    n = len(xs)
    parent = list(range(n))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    L = 2.0 * half
    ncell = max(1, int(L / b))
    cs = L / ncell
    grid = {}
    cells = []
    for i in range(n):
        cx = int((xs[i] + half) / cs)
        cy = int((ys[i] + half) / cs)
        cx = min(max(cx, 0), ncell - 1)
        cy = min(max(cy, 0), ncell - 1)
        cells.append((cx, cy))
        grid.setdefault((cx, cy), []).append(i)
    b2 = b * b
    for i in range(n):
        cx, cy = cells[i]
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                nx, ny = cx + dx, cy + dy
                if periodic:
                    nx %= ncell
                    ny %= ncell
                elif not (0 <= nx < ncell and 0 <= ny < ncell):
                    continue
                for j in grid.get((nx, ny), ()):
                    if j <= i:
                        continue
                    ddx = xs[i] - xs[j]
                    ddy = ys[i] - ys[j]
                    if periodic:
                        ddx -= L * round(ddx / L)
                        ddy -= L * round(ddy / L)
                    if ddx * ddx + ddy * ddy <= b2:
                        ri, rj = find(i), find(j)
                        if ri != rj:
                            parent[ri] = rj
    return [find(i) for i in range(n)]


def sizes(labels):
    s = {}
    for l in labels:
        s[l] = s.get(l, 0) + 1
    return s


def median(v):
    if not v:
        return float("nan")
    v = sorted(v)
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def comb2(k):
    return k * (k - 1) / 2.0


def ari(a, b):
    """Adjusted Rand index of two labelings of the same items."""
    n = len(a)
    cont = {}
    for x, y in zip(a, b):
        cont[(x, y)] = cont.get((x, y), 0) + 1
    sa = sizes(a)
    sb = sizes(b)
    index = sum(comb2(v) for v in cont.values())
    ia = sum(comb2(v) for v in sa.values())
    ib = sum(comb2(v) for v in sb.values())
    expected = ia * ib / comb2(n) if n > 1 else 0.0
    maxi = 0.5 * (ia + ib)
    if maxi == expected:
        return 1.0
    return (index - expected) / (maxi - expected)


# A group whose R95 is below this (a thousandth of a patch of the paper's
# 100 x 100 grid) is a point: no shape, no springs.
POINT = 1e-5


def percentile(v, q):
    v = sorted(v)
    if not v:
        return float("nan")
    k = min(len(v) - 1, max(0, int(math.ceil(q * len(v))) - 1))
    return v[k]


def disc_shape(px, py, vx, vy, ax, ay):
    """Shape and springs of one group from offsets (px, py) about its
    centroid and its velocities: R95, flatness, radii / R95, kV, kA, balance."""
    r = [math.hypot(a, b) for a, b in zip(px, py)]
    r95 = percentile(r, 0.95)
    res = {"r95": r95, "flat": float("nan"), "rho": [], "kv": float("nan"),
           "ka": float("nan"), "balance": float("nan")}
    if r95 < POINT:
        return res
    if r95 > 0:
        centre = sum(1 for x in r if x < 0.3 * r95) / (0.09 * math.pi)
        ring = sum(1 for x in r if 0.4 * r95 <= x < 0.6 * r95) / (0.2 * math.pi)
        res["flat"] = ring / centre if centre > 0 else float("inf")
        res["rho"] = [x / r95 for x in r]
    dd = sum(a * a + b * b for a, b in zip(px, py))
    vd = sum(a * c + b * d for a, b, c, d in zip(px, py, vx, vy))
    ad = sum(a * c + b * d for a, b, c, d in zip(px, py, ax, ay))
    vabs = sum(abs(a * c + b * d) for a, b, c, d in zip(px, py, vx, vy))
    res["kv"] = -vd / dd if dd > 0 else float("nan")
    res["ka"] = ad / dd if dd > 0 else float("nan")
    res["balance"] = abs(vd + ad) / vabs if vabs > 0 else float("nan")
    return res


def group_stats(run, step, b, m, scene):
    half = float(scene.get("domain.half_width", "0.5"))
    periodic = scene.get("domain.boundary", "periodic") == "periodic"
    rows = read_dump(run, step)
    xs = [float(r["x"]) for r in rows]
    ys = [float(r["y"]) for r in rows]
    lab = fof(xs, ys, b, half, periodic)
    sz = sizes(lab)
    groups = [k for k, v in sz.items() if v >= m]
    gset = set(groups)
    in_groups = sum(sz[k] for k in groups)
    largest = max(sz.values()) if sz else 0
    # partition for ARI: members of a group share its label, others singletons
    part_c = [lab[i] if lab[i] in gset else ("s", i) for i in range(len(rows))]
    # shape of the groups: peak / median density of the members (1 = flat
    # interior), rms radius about the group's centroid (minimum image)
    members = {}
    for i in range(len(rows)):
        if lab[i] in gset:
            members.setdefault(lab[i], []).append(i)
    peak, rad, shapes = [], [], []
    L = 2.0 * half
    dt = float(scene.get("time.dt", "1e-3"))
    for g, idx in members.items():
        us = sorted(float(rows[i]["u"]) for i in idx)
        peak.append(us[-1] / us[len(us) // 2])
        x0, y0 = xs[idx[0]], ys[idx[0]]
        dxs, dys = [], []
        for i in idx:
            dx, dy = xs[i] - x0, ys[i] - y0
            if periodic:
                dx -= L * round(dx / L)
                dy -= L * round(dy / L)
            dxs.append(dx)
            dys.append(dy)
        mx, my = sum(dxs) / len(idx), sum(dys) / len(idx)
        rad.append(math.sqrt(sum((a - mx) ** 2 + (b - my) ** 2 for a, b in zip(dxs, dys)) / len(idx)))
        # the springs act at the positions before the move: x - dt (V + A)
        vel = [[float(rows[i][k]) for i in idx] for k in ("vx", "vy", "ax", "ay")]
        bx = [d - dt * (v + a) for d, v, a in zip(dxs, vel[0], vel[2])]
        by = [d - dt * (v + a) for d, v, a in zip(dys, vel[1], vel[3])]
        cx, cy = sum(bx) / len(idx), sum(by) / len(idx)
        sh = disc_shape([a - cx for a in bx], [b - cy for b in by], *vel)
        # R95 and flatness at the dumped positions
        sh.update({k: v for k, v in disc_shape([a - mx for a in dxs], [b - my for b in dys],
                                                *vel).items() if k in ("r95", "flat", "rho")})
        gx, gy = x0 + mx, y0 + my
        if periodic:
            gx -= L * round(gx / L)
            gy -= L * round(gy / L)
        sh.update({"n": len(idx), "cx": gx, "cy": gy})
        shapes.append(sh)
    res = {"step": step, "groups": len(groups), "in_groups": in_groups,
           "largest": largest, "peak": median(peak), "radius": median(rad),
           "umax": max(float(r["u"]) for r in rows), "shapes": shapes}
    if scene.get("detection.enabled") == "true":
        st = [int(r["structure"]) for r in rows]
        ssz = sizes([s for s in st if s >= 0])
        res["structures"] = len(ssz)
        res["structures_m"] = sum(1 for v in ssz.values() if v >= m)
        res["active"] = sum(1 for r in rows if r["state"] == "1")
        part_d = [st[i] if st[i] >= 0 and ssz[st[i]] >= m else ("s", i)
                  for i in range(len(rows))]
        res["ari"] = ari(part_c, part_d)
    return res


def parse_opts(argv):
    opts = {"link": 0.01, "min": 10, "steps": None, "list": False}
    runs = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--link":
            opts["link"] = float(argv[i + 1]); i += 2
        elif a == "--min":
            opts["min"] = int(argv[i + 1]); i += 2
        elif a == "--list":
            opts["list"] = True; i += 1
        elif a == "--steps":
            opts["steps"] = [int(s) for s in argv[i + 1].split(",") if s]; i += 2
        else:
            runs.append(a); i += 1
    return opts, runs


def chosen_steps(run, opts):
    have = dumps(run)
    if opts["steps"] is None:
        return have
    return [s for s in opts["steps"] if s in have]


def series_info(run):
    cmax, nclamp, last = 0.0, 0, 0
    path = os.path.join(run, "series.csv")
    if not os.path.exists(path):
        return cmax, nclamp, last
    with open(path) as f:
        for r in csv.DictReader(f):
            last = int(r["step"])
            c = float(r.get("cfl", "0") or 0)
            if c > cmax:
                cmax = c
            if int(float(r.get("clamped", "0") or 0)) > 0:
                nclamp += 1
    return cmax, nclamp, last


def cmd_groups(argv):
    opts, runs = parse_opts(argv)
    for run in runs:
        scene = read_scene(run)
        print("# %s  (link %g, groups of >= %d agents)" % (run, opts["link"], opts["min"]))
        det = scene.get("detection.enabled") == "true"
        hdr = "step groups in_groups largest peak/median_u rms_radius max_u"
        if det:
            hdr += " structures structures>=%d active ari" % opts["min"]
        print(hdr)
        for s in chosen_steps(run, opts):
            r = group_stats(run, s, opts["link"], opts["min"], scene)
            line = "%d %d %d %d %.3g %.3g %.4g" % (r["step"], r["groups"], r["in_groups"], r["largest"],
                                                r["peak"], r["radius"], r["umax"])
            if det:
                line += " %d %d %d %.3f" % (r["structures"], r["structures_m"], r["active"], r["ari"])
            print(line)


def med_range(v, fmt):
    v = [x for x in v if x == x]
    if not v:
        return "-"
    return (fmt + " [" + fmt + ", " + fmt + "]") % (median(v), min(v), max(v))


def stacked_profile(shapes):
    """Surface density of all members at r/R95 in tenths, over the mean
    surface density inside R95 (a flat disc: 1 in every bin to 0.9)."""
    rho = [x for sh in shapes for x in sh["rho"]]
    if not rho:
        return []
    inside = sum(1 for x in rho if x <= 1.0) / math.pi
    out = []
    for k in range(10):
        lo, hi = 0.1 * k, 0.1 * (k + 1)
        c = sum(1 for x in rho if lo <= x < hi)
        out.append(c / (math.pi * (hi * hi - lo * lo)) / inside)
    return out


def cmd_discs(argv):
    opts, runs = parse_opts(argv)
    for run in runs:
        scene = read_scene(run)
        dt = float(scene.get("time.dt", "1e-3"))
        print("# %s  (link %g, groups of >= %d agents; medians [min, max] over the groups)"
              % (run, opts["link"], opts["min"]))
        print("step groups points R95 flat kV kA dt*kV balance | stacked profile at r/R95 = 0.05 .. 0.95")
        for s in chosen_steps(run, opts):
            r = group_stats(run, s, opts["link"], opts["min"], scene)
            sh = r["shapes"]
            pts = sum(1 for x in sh if not x["r95"] >= POINT)
            prof = stacked_profile(sh)
            print("%d %d %d %s %s %s %s %s %s | %s" % (
                s, r["groups"], pts, med_range([x["r95"] for x in sh], "%.2g"),
                med_range([x["flat"] for x in sh], "%.2f"),
                med_range([x["kv"] for x in sh], "%.3g"), med_range([x["ka"] for x in sh], "%.3g"),
                med_range([dt * x["kv"] for x in sh], "%.2g"),
                med_range([x["balance"] for x in sh], "%.2g"),
                " ".join("%.2f" % p for p in prof)))
            if opts["list"]:
                for x in sorted(sh, key=lambda x: -x["n"]):
                    print("  group n %d centre %.4f %.4f R95 %.3g flat %.2f dt*kV %.2g"
                          % (x["n"], x["cx"], x["cy"], x["r95"], x["flat"], dt * x["kv"]))


def cmd_summary(argv):
    opts, runs = parse_opts(argv)
    for run in runs:
        scene = read_scene(run)
        parts = []
        for s in chosen_steps(run, opts):
            r = group_stats(run, s, opts["link"], opts["min"], scene)
            parts.append("%d:%d" % (s, r["groups"]))
        cmax, nclamp, last = series_info(run)
        print("%s  groups %s  last_step %d  max_cfl %.3g  steps_clamped %d"
              % (run, " ".join(parts), last, cmax, nclamp))


def cmd_spread(argv):
    run = argv[0]
    scene = read_scene(run)
    da = float(scene["agents.diffusivity"])
    dt = float(scene["time.dt"])
    base = None
    print("# %s  Da %g dt %g" % (run, da, dt))
    print("step spread growth 4Da_t ratio")
    for s in dumps(run):
        rows = read_dump(run, s)
        xs = [float(r["x"]) for r in rows]
        ys = [float(r["y"]) for r in rows]
        n = len(xs)
        mx = sum(xs) / n
        my = sum(ys) / n
        sp = sum((x - mx) ** 2 + (y - my) ** 2 for x, y in zip(xs, ys)) / n
        if base is None:
            base = (s, sp)
        t = (s - base[0]) * dt
        law = 4.0 * da * t
        ratio = (sp - base[1]) / law if law > 0 else float("nan")
        print("%d %.6g %.6g %.6g %.4f" % (s, sp, sp - base[1], law, ratio))


def ranks(v):
    """Ranks 1..n of v, ties given their average rank."""
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0 + 1
        i = j + 1
    return r


def spearman(a, b):
    """Spearman's rank correlation (Pearson's of the ranks); nan below 3 items
    or when either side is constant."""
    if len(a) < 3:
        return float("nan")
    ra, rb = ranks(a), ranks(b)
    ma, mb = sum(ra) / len(ra), sum(rb) / len(rb)
    sab = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    saa = sum((x - ma) ** 2 for x in ra)
    sbb = sum((y - mb) ** 2 for y in rb)
    return sab / math.sqrt(saa * sbb) if saa > 0 and sbb > 0 else float("nan")


def cmd_weights(argv):
    opts, runs = parse_opts(argv)
    print("run step groups structures>=%d ari series_groups series_ari spearman_age_weight "
          "link_median link_cv" % opts["min"])
    for run in runs:
        scene = read_scene(run)
        series = {}
        with open(os.path.join(run, "series.csv")) as f:
            for r in csv.DictReader(f):
                series[int(r["step"])] = (r.get("groups", ""), r.get("ari", ""))
        rows = []
        with open(os.path.join(run, "structures.csv")) as f:
            rows = list(csv.DictReader(f))
        for s in chosen_steps(run, opts):
            g = group_stats(run, s, opts["link"], opts["min"], scene)
            st = [r for r in rows if int(r["step"]) == s and int(r["members"]) >= opts["min"]]
            rho = spearman([s - int(r["birth_step"]) for r in st], [float(r["mean_weight"]) for r in st])
            with open(os.path.join(run, "links", "%06d.csv" % s)) as f:
                w = sorted(float(r["weight"]) for r in csv.DictReader(f))
            mean = sum(w) / len(w) if w else float("nan")
            sd = math.sqrt(sum((x - mean) ** 2 for x in w) / len(w)) if w else float("nan")
            sg, sa = series.get(s, ("", ""))
            print("%s %d %d %d %.3f %s %s %.3f %.4g %.3f" % (
                run, s, g["groups"], g.get("structures_m", 0), g.get("ari", float("nan")), sg or "-",
                ("%.3f" % float(sa)) if sa else "-", rho, median(w), sd / mean if w and mean else float("nan")))


def main():
    cmds = {"weights": cmd_weights, "groups": cmd_groups, "discs": cmd_discs, "spread": cmd_spread, "summary": cmd_summary}
    if len(sys.argv) < 3 or sys.argv[1] not in cmds:
        print(__doc__)
        return 2
    cmds[sys.argv[1]](sys.argv[2:])
    return 0


if __name__ == "__main__":
    sys.exit(main())
