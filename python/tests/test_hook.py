"""Sim.add_velocity: a behaviour in NumPy over the library's velocity hook."""
import numpy as np
import pytest

import taxis
from conftest import DEFAULT, SMALL, wrap

DT = 1e-3


def still(**more):
    """Agents that do not move by themselves: no diffusion (Da = 0), no
    chemotaxis (chi = 0)."""
    return taxis.Scene(DEFAULT, set={**SMALL, "agents.diffusivity": 0, "agents.sensitivity": 0, **more})


def test_constant_drift_moves_agents_by_half_dt_a_step():
    plain = taxis.Sim(still())
    drift = taxis.Sim(still())
    drift.add_velocity(lambda sim: np.tile([0.5, 0.0], (sim.count, 1)))
    x0 = drift.positions
    for k in range(1, 6):
        plain.step()
        drift.step()
        assert not plain.velocity_chemotaxis.any() and not plain.velocity_diffusion.any()
        assert np.array_equal(plain.positions, x0)      # nothing else moves them
        d = wrap(drift.positions - plain.positions)
        assert np.allclose(d[:, 0], 0.5 * DT * k, rtol=0, atol=1e-15), k
        assert np.array_equal(d[:, 1], np.zeros(drift.count))


def test_the_move_is_dt_times_v_plus_a_plus_b():
    sim = taxis.Sim(taxis.Scene(DEFAULT, set=SMALL))
    b = np.array([0.3, -0.2])
    sim.add_velocity(lambda s: b)   # broadcast to (N, 2)
    sim.step(5)
    before = sim.positions
    sim.step()
    moved = wrap(sim.positions - before)
    want = DT * (sim.velocity_chemotaxis + sim.velocity_diffusion + b)
    assert np.allclose(moved, want, rtol=0, atol=1e-15)


def test_the_callback_sees_the_state_before_the_move():
    sim = taxis.Sim(taxis.Scene(DEFAULT, set=SMALL))
    seen = []

    def look(s):
        seen.append((s.steps, s.positions, s.density))
        return np.zeros((s.count, 2))

    sim.add_velocity(look)
    sim.step(3)
    before = sim.positions
    density = None
    sim.step()
    steps, pos, density = seen[-1]
    assert len(seen) == 4
    assert np.array_equal(pos, before)          # before this step's move
    assert np.array_equal(density, sim.density)  # this step's densities


def test_hooks_add_in_order_and_sum():
    one = taxis.Sim(taxis.Scene(DEFAULT, set=SMALL))
    one.add_velocity(lambda s: np.array([0.25, 0.1]))
    two = taxis.Sim(taxis.Scene(DEFAULT, set=SMALL))
    two.add_velocity(lambda s: np.array([0.125, 0.05]))
    two.add_velocity(lambda s: np.array([0.125, 0.05]))
    one.step(10)
    two.step(10)
    assert np.array_equal(one.positions, two.positions)


def test_a_raising_callback_stops_step_with_its_exception():
    calls = []

    def flaky(s):
        calls.append(s.steps)
        if len(calls) == 3:
            raise ValueError("no behaviour at the third step")
        return np.array([0.5, 0.0])

    sim = taxis.Sim(still())
    sim.add_velocity(flaky)
    ref = taxis.Sim(still())
    with pytest.raises(ValueError, match="third step"):
        sim.step(10)
    # that step was completed without the added velocity: 2 steps of drift
    assert sim.steps == 3
    ref.step(3)
    d = wrap(sim.positions - ref.positions)
    assert np.allclose(d[:, 0], 2 * 0.5 * DT, rtol=0, atol=1e-15)
    sim.step(2)      # and it goes on
    assert sim.steps == 5
    ref.step(2)
    d = wrap(sim.positions - ref.positions)
    assert np.allclose(d[:, 0], 4 * 0.5 * DT, rtol=0, atol=1e-15)


def test_a_wrong_shape_is_an_error():
    sim = taxis.Sim(still())
    sim.add_velocity(lambda s: np.zeros((3, 2)))
    with pytest.raises(ValueError):
        sim.step()


def test_a_numpy_behaviour_toward_the_centre():
    scene = taxis.Scene(DEFAULT, set={**SMALL, "agents.count": 300})
    sim, ref = taxis.Sim(scene), taxis.Sim(scene)

    def toward_centre(s, speed=2.0):
        p = s.positions
        r = np.hypot(p[:, 0], p[:, 1])[:, None]
        return -speed * p / np.maximum(r, 1e-9)

    sim.add_velocity(toward_centre)
    sim.step(30)
    ref.step(30)
    # 30 steps at speed 2: each agent 0.06 nearer the centre than without
    r = np.hypot(*sim.positions.T).mean()
    r_ref = np.hypot(*ref.positions.T).mean()
    assert r < r_ref - 0.05, (r, r_ref)


def test_threads_are_those_asked_for_inside_the_step(monkeypatch):
    # A step runs on at most the threads asked for; with TAXIS_ADAPT=off and
    # enough agents (two grains of 1024) on exactly those, hook included.
    from taxis import _lib
    monkeypatch.setenv("TAXIS_ADAPT", "off")
    seen = []
    for threads in (1, 2):
        sim = taxis.Sim(still(**{"agents.count": 4096}), threads=threads)
        sim.add_velocity(lambda s: seen.append(_lib.openmp.omp_get_max_threads()) or [0.0, 0.0])
        sim.step(2)
    assert seen == [1, 1, 2, 2]


def test_threads_cap_the_steps_team():
    # the library picks each step's team (never slower than one thread), at
    # most the threads asked for; the caller's own count is left as it was
    from taxis import _lib
    outside = _lib.openmp.omp_get_max_threads()
    seen = {}
    for threads in (1, 2):
        sim = taxis.Sim(still(), threads=threads)
        sim.add_velocity(lambda s: seen.setdefault(threads, []).append(
            _lib.openmp.omp_get_max_threads()) or [0.0, 0.0])
        sim.step(3)
    assert seen[1] == [1, 1, 1] and all(1 <= t <= 2 for t in seen[2])
    assert _lib.openmp.omp_get_max_threads() == outside


def test_sigint_with_a_hook_ends_on_a_whole_step_with_its_velocity():
    import os
    import signal
    import threading
    scene = taxis.Scene(DEFAULT, set={"agents.count": 20000, "detection.enabled": False,
                                      "time.cfl_action": "clamp", "render.enabled": False,
                                      "figure.steps": []})

    def drift(s):
        return np.array([0.25, 0.0])

    sim = taxis.Sim(scene, threads=1)
    sim.add_velocity(drift)
    threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        sim.step(200)
    n = sim.steps
    assert 0 < n < 200
    ref = taxis.Sim(scene, threads=1)
    ref.add_velocity(drift)
    ref.step(n)
    assert np.array_equal(ref.positions, sim.positions)   # every step with its drift
