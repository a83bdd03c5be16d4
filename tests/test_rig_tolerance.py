"""The rig's integrator tolerances (config/rig.yaml) keep the once-per-revolution error
within the budget of issue 12: 1e-5 of C_i + C_o on the rotor and ring displacements, at
the paper rotor's 30,000 rpm, against a tight reference (Rodas5P, rtol 1e-11).

The same measurement as ``bench/bench_integrator.py`` (start state, settling, strobe
samples, 30 revolutions after 20). Measured here: 5.3e-6 at rtol 5e-7, atol 1e-8 (7.5e-6 at
7e-7, 1.1e-5 at 1e-6, 4.1e-5 at 2e-6). The bound 1e-5 is the budget itself, 1.9x above the
measured error; a CPU that rounds differently changes the BDF's step sequence, not the
order of its error, while loosening the rig's rtol to 1e-6 or more fails it.
"""
import os

import numpy as np
import yaml

from turbo_rig.config import load_config
from turbo_rig.model import build_model
from turbo_rig.solvers.integrate import integrate

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_rig_tolerances_meet_the_strobe_error_budget():
    with open(os.path.join(ROOT, 'config', 'rig.yaml')) as f:
        sim = yaml.safe_load(f)['turbo_rig_simulator']['ros__parameters']
    assert sim['method'] == 'bdf'
    m = build_model(load_config(os.path.join(ROOT, 'config', 'paper_turbocharger.yaml')))
    s = m.system(omega_bar=10.0)
    T = s.period(s.p)
    y0 = 1e-3 * np.sin(1.0 + np.arange(s.n))
    y0 = integrate(s, y0, T * np.arange(21), rtol=1e-8, atol=1e-10).y[-1]
    t = T * (20 + np.arange(31))
    ref = integrate(s, y0, t, rtol=1e-11, atol=1e-13)
    got = integrate(s, y0, t, rtol=float(sim['rtol']), atol=float(sim['atol']),
                    method='bdf', event=False)
    assert ref.status == 0 and got.status == 0
    err = float(np.max(np.abs(got.y[:, :m.nq] - ref.y[:, :m.nq])))
    assert err < 1e-5, err
