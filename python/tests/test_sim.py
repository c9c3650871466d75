"""taxis.Sim: the command's state bit for bit, arrays, errors, threads, the
GIL, SIGINT, memory."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import taxis
from conftest import DEFAULT, SMALL, command_run, read_csv


def small(**more):
    return taxis.Scene(DEFAULT, set={**SMALL, **more})


def test_step_50_equals_the_commands_dump_bit_for_bit(tmp_path):
    out = command_run(tmp_path / "run", sets={**SMALL, "output.dump_every": "50"})
    dump = read_csv(out / "particles" / "000050.csv")
    sim = taxis.Sim(small())
    sim.step(50)
    assert sim.steps == 50 and sim.time == 50 * 1e-3 and sim.count == 400
    p = sim.positions
    assert p.shape == (400, 2) and p.dtype == np.float64
    # exact equality, to the bit (the dump writes %.17g: it round-trips)
    assert np.array_equal(p[:, 0], dump.x) and np.array_equal(p[:, 1], dump.y)
    assert np.array_equal(sim.density, dump.u)
    assert np.array_equal(sim.zone_radius, dump.h)
    assert np.array_equal(sim.velocity_chemotaxis, np.c_[dump.vx, dump.vy])
    assert np.array_equal(sim.velocity_diffusion, np.c_[dump.ax, dump.ay])
    assert np.array_equal(sim.states, dump.state)
    assert np.array_equal(sim.structure_of, dump.structure)
    links = read_csv(out / "links" / "000050.csv")
    lk = sim.links
    assert len(lk) == len(links) > 0
    assert np.array_equal(lk.i, links.i) and np.array_equal(lk.j, links.j)
    assert np.array_equal(lk.weight, links.weight)
    series = read_csv(out / "series.csv")
    st = sim.stats
    row = series[series.step == 50][0]
    for k in ("structures", "active", "mass", "max_density", "signal_total", "cfl"):
        assert st[k] == row[k], k
    structures = read_csv(out / "structures.csv")
    mine = sim.structures
    theirs = structures[structures.step == 50]
    assert len(mine) == len(theirs) == st["structures"] > 0
    for k in ("id", "members", "cx", "cy", "area", "mean_weight", "max_weight", "birth_step"):
        assert np.array_equal(mine[k], theirs[k]), k


def test_steps_in_pieces_and_threads_give_the_same_bits():
    a = taxis.Sim(small(), threads=1)
    a.step(50)
    b = taxis.Sim(small(), threads=2)
    b.step(20).step(30)
    c = taxis.Sim(small())
    for _ in range(50):
        c.step()
    for s in (b, c):
        assert np.array_equal(a.positions, s.positions)
        assert np.array_equal(a.signal, s.signal)
        assert np.array_equal(a.density, s.density)


def test_arrays_are_copies():
    sim = taxis.Sim(small())
    p, u, s = sim.positions, sim.density, sim.signal
    p0, u0 = p.copy(), u.copy()
    sim.step(3)
    assert np.array_equal(p, p0) and np.array_equal(u, u0)
    assert not np.array_equal(sim.positions, p0)
    p[:] = 0  # ours to change: the simulation does not see it
    assert not np.array_equal(sim.positions, p)
    assert s.shape == (100, 100)


def test_state_before_any_step():
    sim = taxis.Sim(taxis.Scene(set={"agents.count": 100, "signal.patches": 10}))
    assert sim.steps == 0 and sim.count == 100
    assert np.all(sim.density > 0)             # step 0's phase 1
    assert not sim.velocity_chemotaxis.any()   # no step yet
    assert not sim.detection and not sim.states.any() and np.all(sim.structure_of == -1)
    assert len(sim.links) == 0 and len(sim.structures) == 0
    assert repr(sim).startswith("<taxis.Sim")


def test_a_failing_step_raises_sim_error_naming_the_step():
    scene = taxis.Scene(str(DEFAULT.replace("default.yaml", "paper/fig3-123.yaml")),
                        set={"time.cfl_action": "stop", "render.enabled": False,
                             "figure.steps": [], "output.dump_every": 0})
    sim = taxis.Sim(scene)
    with pytest.raises(taxis.SimError, match=r"step \d+"):
        sim.step(200)
    assert 0 < sim.steps < 200
    with pytest.raises(taxis.SimError, match="cannot be stepped"):
        sim.step()


def test_closed_and_context_manager():
    with taxis.Sim(small()) as sim:
        sim.step()
    with pytest.raises(taxis.SimError, match="closed"):
        sim.positions
    with pytest.raises(taxis.SceneError):
        taxis.Sim(DEFAULT, set={"agents.cuont": 1})


def big():
    # steps of 0.05-0.2 s; clamp: so many agents pass the Courant guard
    return taxis.Sim(taxis.Scene(DEFAULT, set={"agents.count": 20000, "detection.enabled": False,
                                              "time.cfl_action": "clamp", "render.enabled": False,
                                              "figure.steps": []}), threads=1)


def test_step_releases_the_gil():
    sim = big()
    t0 = time.perf_counter()
    sim.step(2)
    one = (time.perf_counter() - t0) / 2
    done = threading.Event()

    def work():
        try:
            sim.step(5)
        finally:
            done.set()

    counted = 0
    th = threading.Thread(target=work)
    th.start()
    while not done.is_set():
        counted += 1
        time.sleep(0)  # a Python loop that needs the GIL
    th.join()
    assert sim.steps == 7
    # several steps of ~one long: the loop ran all along (it would be stuck at
    # a handful of passes if step() held the GIL)
    assert one > 0.005 and counted > 100, (one, counted)


def test_sigint_raises_keyboard_interrupt_at_the_next_step():
    sim = big()
    threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        sim.step(200)
    n = sim.steps
    assert 0 < n < 200
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    # a whole step: the same state as n steps run straight, and it steps on
    ref = big()
    ref.step(n)
    assert np.array_equal(ref.positions, sim.positions)
    sim.step()
    ref.step()
    assert np.array_equal(ref.positions, sim.positions)


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def test_no_leak_over_ten_thousand_create_free_cycles():
    scene = taxis.Scene(set={"agents.count": 64, "signal.patches": 16, "detection.enabled": True})

    def cycle():
        s = scene.copy()
        s["agents.count"] = 64
        sim = taxis.Sim(s)
        sim.step()
        sim.positions, sim.links, sim.structures
        sim.close()

    for _ in range(1000):
        cycle()
    before = rss_kib()
    for _ in range(9000):
        cycle()
    grown = rss_kib() - before
    # a sim of 64 agents holds ~100 KiB (the 16 x 16 grid, neighbour lists,
    # detection): leaking one a cycle would grow by hundreds of MiB
    assert grown < 4096, f"{grown} KiB more after 9000 cycles"


def test_step_costs_the_commands_cpu_time(tmp_path):
    """No per-agent Python work, and OpenMP's idle threads sleep as in the
    command (spinning ones cost ~8x the CPU time on the paper's run)."""
    import resource
    import subprocess
    paper = {"render.enabled": False, "video.enabled": False, "time.cfl_action": "warn",
             "time.steps": 300, "figure.steps": [], "figure.plots": False}
    scene = taxis.Scene(set=paper)
    p = tmp_path / "paper.yaml"
    scene.save(p)

    def children():
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime

    c0 = children()
    subprocess.run([taxis.command_path(), "run", str(p), "--out", str(tmp_path / "r"), "--threads", "1",
                    "--quiet"], check=True)
    command = children() - c0
    sim = taxis.Sim(scene, threads=1)
    c0 = time.process_time()
    sim.step(300)
    mine = time.process_time() - c0
    assert mine < 1.5 * command + 0.05, (mine, command)
