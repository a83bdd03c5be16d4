"""The simulator's revolution bookkeeping (keyphasor times) across chunks (no ROS needed)."""
import numpy as np
import pytest

from turbo_rig.ros.sim_core import chunk_angle, chunk_end, revolution_times


@pytest.mark.parametrize('w0, w1, chunk', [
    (3141.592653589793, 3141.592653589793, 0.02),     # 500 rev/s: every chunk end is a mark
    (1000.0, 3000.0, 0.013),
    (2500.0, 400.0, 0.0071),
])
def test_each_revolution_once_across_chunks(w0, w1, chunk):
    n = 40
    T = n * chunk
    rate = (w1 - w0) / T
    times, ks, phi, t = [], [], 0.0, 0.0
    for i in range(n):
        t1 = (i + 1) * chunk
        a, b = w0 + rate * t, w0 + rate * t1
        tt, kk = revolution_times(t, t1, phi, a, b)
        assert np.all((tt > t - 1e-15) & (tt <= t1 + 1e-15))
        times += list(tt)
        ks += list(kk)
        phi, t = chunk_angle(phi, a, b, t1 - t), t1
    phi_end = w0 * T + 0.5 * rate * T * T                   # closed form
    assert ks == list(range(1, int(np.floor(phi_end / (2 * np.pi) + 1e-9)) + 1))
    # the marks are where the closed-form angle is 2 pi k
    tk = np.array(times)
    assert np.allclose(w0 * tk + 0.5 * rate * tk * tk, 2 * np.pi * np.array(ks), atol=1e-7)
    assert np.all(np.diff(tk) > 0)


@pytest.mark.parametrize('chunk, n', [(0.02, 400), (0.013, 1000), (1e-4, 30000)])
def test_chunk_ends_stay_on_their_grid(chunk, n):
    """k chunks end at k * chunk as rounded once, not at the drifting sum of k chunks.

    The sum of 400 chunks of 0.02 s is 7.99999999999992 s: a run to 8.0 s then lost the
    samples and the analysis window due at 8.0 s (bench_rig --duration 8).
    """
    t, total = 0.0, 0.0
    for k in range(1, n + 1):
        t = chunk_end(t, chunk)
        assert t == k * chunk
        total += chunk
    assert abs(total - n * chunk) > 0.0      # what the old ends did: the sum drifts


def test_a_chunk_off_its_grid_runs_to_a_grid_point():
    """After a live change of the chunk, the run meets the new grid; no chunk is tiny."""
    assert chunk_end(0.1, 0.03) == pytest.approx(0.12, abs=1e-15)      # 2/3 of a chunk
    assert chunk_end(0.14, 0.03) == pytest.approx(0.18, abs=1e-15)     # 4/3 of a chunk
    assert chunk_end(0.12 - 1e-9, 0.03) == pytest.approx(0.15, abs=1e-15)
    for t in np.random.default_rng(1).uniform(0.0, 5.0, 200):
        t1 = chunk_end(t, 0.03)
        assert 0.5 * 0.03 <= t1 - t <= 1.5 * 0.03
        assert abs(t1 / 0.03 - round(t1 / 0.03)) < 1e-9


def test_bdf_chunks_follow_the_rosenbrock_trajectory():
    """Simulator core with method 'bdf': the Rosenbrock core's waveform on a speed ramp.

    Chunk by chunk, with dense output between the BDF steps; a bad method names the field.
    """
    from turbo_rig.config.errors import ConfigError
    from turbo_rig.ros.sim_core import SimCore
    cores = [SimCore('config/paper_turbocharger.yaml', 20000.0, speed0=1500.0, rtol=rt,
                     atol=rt * 1e-2, method=meth)
             for meth, rt in (('rodas5p', 1e-9), ('bdf', 1e-8))]
    for c in cores:
        c.settle(0.02)
    ys = [[], []]
    for k in range(4):
        for i, c in enumerate(cores):
            r = c.step(c.t + 0.005, 1500.0 + 500.0 * (k + 1), 1e5)
            assert r.status == 0
            ys[i].append(r.journal['compressor'])
    a, b = (np.concatenate(v) for v in ys)
    assert a.shape == b.shape and a.shape[0] > 300
    clearance = 1e-4                       # C_i + C_o, m
    assert np.max(np.abs(a - b)) < 1e-4 * clearance
    with pytest.raises(ConfigError, match='solver.method'):
        SimCore('config/paper_turbocharger.yaml', 20000.0, speed0=1500.0, method='euler')
