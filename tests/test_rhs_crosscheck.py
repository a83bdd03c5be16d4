"""The compiled rhs (packed scaled data) equals the plain-numpy SI implementation."""
import copy

import numpy as np
import pytest

from turbo_rig.config import load_config
from turbo_rig.model import build_model
from turbo_rig.model.rhs_numpy import NumpyRotor


CASES = [('paper_turbocharger', None), ('jeffcott_frb', None), ('rigid_plain', None),
         ('paper_turbocharger', 2)]


@pytest.mark.parametrize('name,reduction', CASES)
def test_compiled_rhs_equals_numpy_si_model(name, reduction):
    """Beams, a rigid rotor and the Craig-Bampton shaft (``shaft.reduction``: the rhs's
    dense gyroscopic path, 196 nonzeros of AG; it fails when that term is dropped).
    """
    cfg = load_config('config/%s.yaml' % name)
    if reduction is not None:
        cfg = copy.deepcopy(cfg)
        cfg['shaft']['reduction'] = {'modes': reduction}
        cfg = load_config(cfg)
    model = build_model(cfg)
    wbar, fp = 6.5, 1.2e5
    system = model.system(omega_bar=wbar, feed_pressure=fp)
    ref = NumpyRotor(model, model.omega(wbar), fp)
    rng = np.random.default_rng(3)
    for t in (0.0, 0.41, 2.3):
        y = rng.normal(scale=0.03, size=system.n)
        a, b = system.f(t, y), ref.rhs_scaled(t, y)
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9 * np.abs(b).max())
