#!/usr/bin/env python3
"""Compile and cache the numba kernels of the rig (run by scripts/setup.sh).

The kernels are compiled with ``cache=True`` into ``__pycache__`` next to their sources the
first time they run; doing it here, once, spares the first `turbo-rig rig` (and the first
test run) the compile before the simulator's first chunk. Runs the simulator's chunk
stepper (no ROS) for a few milliseconds with every integrator on the paper's rotor: the
same kernels, with the same argument types, as the rig's simulator node; then the
analyzer's window kernels (:func:`turbo_rig.analysis.live_window.warm_up`).
"""
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    sys.path.insert(0, ROOT)
    from turbo_rig.config.schema import SOLVER_METHODS
    from turbo_rig.ros.sim_core import SimCore
    t0 = time.monotonic()
    cfg = os.path.join(ROOT, 'config', 'paper_turbocharger.yaml')
    for method in SOLVER_METHODS:
        core = SimCore(cfg, 5000.0, method=method, rtol=1e-6, atol=1e-8)
        core.settle(0.002)
        res = core.step(0.002, core.speed * 1.01, core.feed)
        if res.status != 0:
            print('warm_numba: %s chunk failed: %s' % (method, res.message), file=sys.stderr)
            return 1
    from turbo_rig.analysis.live_window import warm_up
    warm_up()                       # the analyzer's window kernels (spectra, motion type)
    print('warm_numba: kernels compiled and cached (%s; analyzer window) in %.0f s'
          % (', '.join(SOLVER_METHODS), time.monotonic() - t0))
    return 0


if __name__ == '__main__':
    sys.exit(main())
