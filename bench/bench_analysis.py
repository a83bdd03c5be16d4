"""
Throughput of the analysis layer (the live analyzer's per-window budget).

Run: .venv/bin/python bench/bench_analysis.py
Prints the time per call for a window of 64 revolutions x 64 samples (4096 samples) and
for motion classification on 32 (a live window), 64 and 512 Poincare samples.
"""
import time

import numpy as np

from turbo_rig.analysis import motion, onsets, spectra


def timeit(fn, n=20):
    fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n


def main():
    m, nrev = 64, 64
    th = 2 * np.pi * np.arange(m * nrev) / m
    omega, fs = 2 * np.pi * 500.0, 500.0 * m
    rng = np.random.default_rng(0)
    z = 0.3 * np.exp(1j * th) + 0.1 * np.exp(0.5j * th) + 1e-3 * rng.standard_normal(th.size)
    ring = 0.5 * z
    jxy = np.column_stack([z.real, z.imag]) * 1e-5
    rxy = np.column_stack([ring.real, ring.imag]) * 1e-5
    g = (np.sqrt(5) - 1) / 2
    rows = [
        ('amplitude_spectrum (4096)', lambda: spectra.amplitude_spectrum(z.real, fs, omega)),
        ('full_spectrum (4096)', lambda: spectra.full_spectrum(z.real, z.imag, fs, omega)),
        ('synchronous_1x (4096)', lambda: spectra.synchronous_1x(z.real, th)),
        ('subsynchronous_peaks (4096)', lambda: spectra.subsynchronous_peaks(z, fs, omega)),
        ('features_from_orbits (4096)', lambda: onsets.features_from_orbits(
            1.0, omega, fs, jxy + rxy, rxy, 2e-5, 8e-5, 0.4)),
        ('classify_motion period-2 (64)', lambda: motion.classify_motion(
            np.tile([[0.1, 0.2], [0.2, 0.1]], (32, 1)))),
        ('classify_motion quasi-periodic (64)', lambda: motion.classify_motion(
            np.column_stack([np.cos(2 * np.pi * g * np.arange(64)),
                             np.sin(2 * np.pi * g * np.arange(64))]))),
        ('classify_motion quasi-periodic (512)', lambda: motion.classify_motion(
            np.column_stack([np.cos(2 * np.pi * g * np.arange(512)),
                             np.sin(2 * np.pi * g * np.arange(512))]))),
        ('classify_motion chaotic (32, a live window)', lambda: motion.classify_motion(
            rng.standard_normal((32, 2)))),
        ('zero_one_test (32, a live window)', lambda: motion.zero_one_test(rng.random(32))),
        ('zero_one_test (2000)', lambda: motion.zero_one_test(rng.random(2000))),
    ]
    for name, fn in rows:
        print('%-44s %8.2f ms' % (name, 1e3 * timeit(fn)))


if __name__ == '__main__':
    main()
