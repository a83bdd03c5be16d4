"""Poincare-sample analysis and motion type against sequences whose dynamics is known."""
import numpy as np
import pytest
from scipy.integrate import odeint

from turbo_rig.analysis import motion as mo
from turbo_rig.analysis import poincare as pc


def logistic(r, n, x0=0.3, skip=1000):
    x, out = x0, np.empty(n)
    for i in range(n + skip):
        x = r * x * (1 - x)
        if i >= skip:
            out[i - skip] = x
    return out


def henon(n, a=1.4, b=0.3, skip=500):
    x, y, out = 0.1, 0.1, np.empty((n, 2))
    for i in range(n + skip):
        x, y = 1 - a * x * x + y, b * x
        if i >= skip:
            out[i - skip] = (x, y)
    return out


def golden_torus(n, amp=0.1):
    """
    Quasi-periodic samples on a torus.

    Stroboscopic samples of a two-frequency motion with golden-ratio frequency ratio:
    1x plus a component at order g = (sqrt 5 - 1)/2, sampled once per revolution.
    """
    g = (np.sqrt(5) - 1) / 2
    th = 2 * np.pi * g * np.arange(n)
    return np.column_stack([0.3 + amp * np.cos(th) + 0.2 * amp * np.cos(2 * th),
                            0.1 + 0.8 * amp * np.sin(th)])


def test_detect_period_constructed_sequences_with_noise():
    rng = np.random.default_rng(3)
    base = np.array([[0.5, 0.2], [0.4, 0.1], [0.6, 0.3]])      # period 3
    s = np.tile(base, (40, 1)) + 2e-5 * rng.standard_normal((120, 2))
    assert pc.detect_period(s, tol=1e-3) == 3
    assert pc.detect_period(s, tol=1e-6) is None              # noise above tolerance
    one = np.tile([[0.5, 0.2]], (50, 1)) + 1e-6 * rng.standard_normal((50, 2))
    assert pc.detect_period(one, tol=1e-4) == 1
    # period 2 is not reported as 4 or 1
    two = np.tile([[1.0], [1.2]], (30, 1))
    assert pc.detect_period(two, rel_tol=1e-3) == 2
    labels, centres = pc.cluster(s, 1e-3)
    assert centres.shape == (3, 2) and np.allclose(np.sort(centres[:, 0]), [0.4, 0.5, 0.6],
                                                   atol=1e-4)


def test_logistic_map_period_and_zero_one_test():
    # r = 3.5: attracting period-4 cycle; r = 3.97: chaotic (Lyapunov > 0)
    p4 = logistic(3.5, 2000)
    assert pc.detect_period(p4, tol=1e-8) == 4
    k_reg, _ = mo.zero_one_test(p4)
    k_chaos, _ = mo.zero_one_test(logistic(3.97, 2000))
    assert abs(k_reg) < 0.1
    assert k_chaos > 0.9
    m = mo.classify_motion(p4)
    assert (m.kind, m.k) == ('period-k', 4)
    assert mo.classify_motion(logistic(3.97, 1000)).kind == 'chaotic'
    assert mo.classify_motion(henon(500)).kind == 'chaotic'


def test_quasi_periodic_golden_ratio():
    g = (np.sqrt(5) - 1) / 2
    for n in (64, 400):
        m = mo.classify_motion(golden_torus(n))
        assert m.kind == 'quasi-periodic', m.details
        # order g aliases to g - 1 = -0.382 cycles per revolution in the sample sequence
        assert abs(m.details['sequence_freq']) == pytest.approx(1 - g, abs=2e-3)
    assert mo.zero_one_test(golden_torus(2000)[:, 0])[0] < 0.1     # 0-1 test: regular
    # a rational rotation (period 5 on a circle) is periodic, not quasi-periodic
    th = 2 * np.pi * 2 / 5 * np.arange(100)
    m5 = mo.classify_motion(np.column_stack([np.cos(th), np.sin(th)]))
    assert (m5.kind, m5.k) == ('period-k', 5)


def test_quasi_periodic_on_two_curves_after_period_doubling():
    """A torus born from a period-2 orbit: samples alternate between two closed curves."""
    g = (np.sqrt(5) - 1) / 2
    n = np.arange(256)
    centre = np.where(n % 2 == 0, 1.0, -1.0)[:, None] * np.array([0.5, 0.2])
    s = centre + 0.05 * np.column_stack([np.cos(2 * np.pi * g * n), np.sin(2 * np.pi * g * n)])
    m = mo.classify_motion(s)
    assert (m.kind, m.k) == ('quasi-periodic', 2)
    assert mo.classify_motion(s[::2]).kind == 'quasi-periodic'


def test_near_resonant_torus_is_not_called_chaotic():
    """
    Keep a near-resonant torus from being called chaotic.

    64 samples with rotation number 0.1997 (near 1/5): five slowly drifting clusters; the
    0-1 test alone reads K = 0.97 here.
    """
    th = 2 * np.pi * 0.1997 * np.arange(64)
    s = np.column_stack([0.3 + 0.1 * np.cos(th), 0.1 + 0.08 * np.sin(th)])
    m = mo.classify_motion(s)
    assert m.kind == 'transient/unknown' and m.details['near_rational'] == (1, 5)
    assert 'line spectrum' in m.details['reason']


def test_transient_and_circle_tests():
    i = np.arange(60)
    conv = np.column_stack([1 + 0.7 ** i * np.cos(i), 0.7 ** i * np.sin(i)])
    assert mo.classify_motion(conv).kind == 'transient/unknown'
    cloud = np.random.default_rng(0).uniform(-1, 1, (500, 2))
    assert not pc.closed_curve_test(cloud)['closed']
    assert pc.closed_curve_test(golden_torus(300))['closed']


def test_stroboscopic_interpolation():
    t = np.linspace(0, 10, 2001)
    ts, y = pc.stroboscopic(t, np.sin(2 * np.pi * 0.3 * t), period=1.0, t0=0.25)
    assert np.allclose(ts, 0.25 + np.arange(10))
    assert np.allclose(y, np.sin(2 * np.pi * 0.3 * ts), atol=1e-8)


def test_lyapunov_linear_flow_and_logistic_map():
    lam = -0.3 + 0.0j
    step = lambda y, v: (y, np.exp(lam.real * 2.0) * v)             # noqa: E731
    assert mo.largest_lyapunov(step, [0.0], 2.0, 10).exponent == pytest.approx(-0.3)
    # logistic map at r = 4: lambda = ln 2 per iterate (conjugate to the tent map)
    step4 = lambda x, v: (4 * x * (1 - x), (4 - 8 * x) * v)         # noqa: E731
    res = mo.largest_lyapunov(step4, [0.1234], 1.0, 20000, n_transient=100)
    assert res.exponent == pytest.approx(np.log(2), abs=0.02)


def test_lyapunov_lorenz_benettin():
    """Lorenz (10, 28, 8/3): lambda_max = 0.9056 (Sprott). 400 time units, tolerance 0.04."""
    s, r, b = 10.0, 28.0, 8.0 / 3.0

    def f(u, t):
        x, y, z, dx, dy, dz = u
        return [s * (y - x), x * (r - z) - y, x * y - b * z,
                s * (dy - dx), (r - z) * dx - dy - x * dz, y * dx + x * dy - b * dz]

    def step(y, v):
        u = odeint(f, np.concatenate([y, v]), [0.0, 1.0], rtol=1e-9, atol=1e-9)[-1]
        return u[:3], u[3:]

    res = mo.largest_lyapunov(step, [1.0, 1.0, 20.0], 1.0, 400, n_transient=20)
    assert res.exponent == pytest.approx(0.906, abs=0.04)
    assert res.history.shape == (400,)


def test_lyapunov_spectrum_lorenz_sum_is_the_divergence():
    """
    Check the Lorenz Lyapunov spectrum.

    Lorenz: the exponents sum to the constant divergence -(sigma + 1 + beta) = -13.667,
    the middle one is 0 (flow direction), the largest 0.906.
    """
    s, r, b = 10.0, 28.0, 8.0 / 3.0

    def f(u, t):
        x, y, z = u[:3]
        q = u[3:].reshape(3, 3)
        jac = np.array([[-s, s, 0.0], [r - z, -1.0, -x], [y, x, -b]])
        return np.concatenate([[s * (y - x), x * (r - z) - y, x * y - b * z],
                               (jac @ q).ravel()])

    def step(y, q):
        u = odeint(f, np.concatenate([y, q.ravel()]), [0.0, 1.0], rtol=1e-9, atol=1e-9)[-1]
        return u[:3], u[3:].reshape(3, 3)

    lam, hist = mo.lyapunov_spectrum(step, [1.0, 1.0, 20.0], 1.0, 200, n_transient=10)
    assert lam.sum() == pytest.approx(-(s + 1 + b), abs=0.01)
    assert lam[0] == pytest.approx(0.906, abs=0.06)
    assert abs(lam[1]) < 0.03
    assert hist.shape == (200, 3)


@pytest.mark.parametrize('gamma, kind, k', [(0.28, 'period-k', 2), (0.29, 'period-k', 4),
                                            (0.37, 'period-k', 5), (0.50, 'chaotic', 0)])
def test_duffing_period_doubling_route(gamma, kind, k):
    """
    Classify the double-well Duffing oscillator's textbook route.

    x'' + 0.3 x' - x + x^3 = gamma cos(1.2 t) from (1, 0): period 2 (0.28), period 4 (0.29),
    period 5 (0.37), chaos (0.50).
    """
    w = 1.2
    period = 2 * np.pi / w

    def f(u, t):
        return [u[1], -0.3 * u[1] + u[0] - u[0] ** 3 + gamma * np.cos(w * t)]

    y = odeint(f, [1.0, 0.0], period * np.arange(500), rtol=1e-10, atol=1e-10)
    m = mo.classify_motion(y[250:])
    assert (m.kind, m.k) == (kind, k)


# ------------------------------------------------- against the previous implementation
# tests/analysis_reference.py: detect_period by a loop, closed_curve_test by qhull,
# sequence_peak with its spectrum twice, zero_one_test by FFT correlation, classify_motion
# projecting the samples three times and running the 0-1 test always.

def _reference():
    import os
    import sys
    sys.path.insert(0, os.path.dirname(__file__))
    import analysis_reference
    return analysis_reference


def _sample_sets():
    rng = np.random.default_rng(21)
    g = (np.sqrt(5) - 1) / 2
    th = 2 * np.pi * g * np.arange(128)
    torus2 = np.column_stack([np.where(np.arange(128) % 2, 1.0, -1.0) + 0.1 * np.cos(th),
                              0.1 * np.sin(th)])
    decay = np.column_stack([0.5 ** np.arange(40) * np.cos(np.arange(40)),
                             0.5 ** np.arange(40) * np.sin(np.arange(40))])
    return {
        'period-1': np.tile([[0.3, 0.1]], (32, 1)) + 1e-9 * rng.normal(size=(32, 2)),
        'period-3': np.tile([[0.3, 0.1], [0.2, -0.1], [-0.1, 0.0]], (11, 1)),
        'logistic period-4': logistic(3.5, 64),
        'golden torus 32': golden_torus(32), 'golden torus 33': golden_torus(33),
        'golden torus 512': golden_torus(512), 'torus on 2 curves': torus2,
        'henon 32': henon(32), 'henon 200': henon(200), 'logistic chaos': logistic(4.0, 300),
        'near resonance': np.column_stack([np.cos(2 * np.pi * 0.3334 * np.arange(64)),
                                           np.sin(2 * np.pi * 0.3334 * np.arange(64))]),
        'converging': decay, 'too few': henon(20), 'noise': rng.normal(size=(48, 2)),
        'line': np.column_stack([np.linspace(0, 1, 40) ** 2, np.zeros(40)]),
    }


def test_classify_motion_equals_the_previous_implementation():
    """The same kind and k everywhere; with details the same numbers: the 0-1 test's K and
    the hull's length ratio to rounding (another summation order), the sequence's refined
    peak to the bounded Brent minimiser's tolerance (tests/test_spectra.py); details=False
    (the live analyzer) gives the same kind and k without the work done only for details.
    """
    ref = _reference()
    kinds = set()
    for name, s in _sample_sets().items():
        a, b = mo.classify_motion(s), ref.classify_motion(s)
        c = mo.classify_motion(s, details=False)
        assert (a.kind, a.k) == (b.kind, b.k) == (c.kind, c.k), name
        kinds.add(a.kind)
        assert a.details.keys() == b.details.keys(), name
        for key, v in b.details.items():
            u = a.details[key]
            if isinstance(v, dict):
                assert u.keys() == v.keys()
                for kk in v:
                    assert u[kk] == pytest.approx(v[kk], rel=1e-12, abs=1e-14), (name, kk)
            elif isinstance(v, np.ndarray):
                np.testing.assert_array_equal(u, v)
            elif key == 'sequence_freq':        # a refined peak: the minimiser's tolerance
                tol = 4 * (1.5e-8 * abs(v) + 4 / 3 * 1e-6 / len(s))
                assert u == pytest.approx(v, abs=tol, nan_ok=True), name
            elif key == 'sequence_sharpness':   # its amplitude, flat at the peak
                assert u == pytest.approx(v, rel=1e-8), name
            elif isinstance(v, float):
                assert u == pytest.approx(v, rel=1e-12, abs=1e-14, nan_ok=True), (name, key)
            else:
                assert u == v, (name, key)
    assert kinds == set(mo.KINDS)


def test_zero_one_test_equals_the_fft_correlation():
    """Short records take the lagged sums directly, long ones the FFT correlation; the
    cached tables are those of the seed: K and K_c equal the previous code's to rounding.
    """
    ref = _reference()
    rng = np.random.default_rng(22)
    for n in (20, 32, 64, 100, 500, 2000):
        phi = rng.normal(size=n)
        for kw in ({}, {'seed': 3}, {'n_c': 20, 'ncut': 7}):
            k1, kc1 = mo.zero_one_test(phi, **kw)
            k2, kc2 = ref.zero_one_test(phi, **kw)
            assert k1 == pytest.approx(k2, abs=1e-12)
            np.testing.assert_allclose(kc1, kc2, rtol=0, atol=1e-12)
    g1, g2 = np.random.default_rng(5), np.random.default_rng(5)    # a Generator as seed
    assert mo.zero_one_test(phi, seed=g1)[0] == pytest.approx(
        ref.zero_one_test(phi, seed=g2)[0], abs=1e-12)


def test_detect_period_and_hull_equal_the_previous_code():
    ref = _reference()
    from scipy.spatial import ConvexHull
    for name, s in _sample_sets().items():
        for k_max in (1, 4, 16):
            assert pc.detect_period(s, k_max=k_max) == ref.detect_period(s, k_max=k_max)
    big = np.tile([[0.1, 0.2], [0.3, 0.1], [0.2, 0.2], [0.0, 0.1], [0.1, 0.1]], (20000, 1))
    assert pc.detect_period(big) == ref.detect_period(big) == 5          # the loop
    rng = np.random.default_rng(23)
    for n in (3, 4, 10, 32, 500):
        for p in (rng.normal(size=(n, 2)), rng.integers(0, 3, (n, 2)).astype(float),
                  np.column_stack([np.arange(n), 2.0 * np.arange(n)]),
                  np.column_stack([np.arange(n), 1e-14 * rng.normal(size=n)])):
            try:
                want = ConvexHull(p).area
            except Exception:
                want = 0.0
            assert pc.hull_perimeter(p) == pytest.approx(want, rel=1e-12, abs=0)
    assert pc.hull_perimeter(np.zeros((2, 2))) == 0.0
