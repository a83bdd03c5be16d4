"""Craig-Bampton shaft reduction (``shaft.reduction``) against the full lumped beam.

Independent answers: static loads on the kept (boundary) DOFs are reproduced exactly (the
static constraint modes are the exact static response); the reduced frequencies bound the
full ones from above (Rayleigh-Ritz) and converge to them; the paper rotor's run-up from
rest matches the full model's within the rig's once-per-revolution budget; the modal
coordinates' atol factor acts on those states only. The compiled rhs against the
plain-numpy SI model on the reduced coordinates: tests/test_rhs_crosscheck.py.
"""
import copy

import numpy as np
import pytest
import scipy.linalg as sla

from turbo_rig.config import load_config
from turbo_rig.config.errors import ConfigError
from turbo_rig.model import build_model
from turbo_rig.model.rotor import assemble, dof
from turbo_rig.solvers.base import System
from turbo_rig.solvers.integrate import integrate

CONFIG = 'config/paper_turbocharger.yaml'


def _cfg(modes=2, factor=1e4, **shaft):
    cfg = copy.deepcopy(load_config(CONFIG))
    cfg['shaft']['reduction'] = {'modes': modes, 'modal_atol_factor': factor}
    cfg['shaft'].update(shaft)
    return load_config(cfg)


def _supported(cfg, rot, kb=1e7):
    """Full K with a spring kb (N/m) at every bearing x, y: the shaft on stiff supports."""
    K = rot.K_full.copy()
    for b in cfg['bearings']:
        for w in 'xy':
            K[dof(b['node'] - 1, w), dof(b['node'] - 1, w)] += kb
    return K


def test_kept_dofs_are_the_bearing_and_disk_dofs_plus_modes():
    red = assemble(_cfg(2))
    assert red.labels == ['x1', 'a1', 'y1', 'b1', 'x2', 'y2', 'x5', 'y5',
                          'x6', 'a6', 'y6', 'b6', 'mode1', 'mode2']
    assert red.kinds[-2:] == ['modal', 'modal']
    m = build_model(_cfg(2))
    assert m.n_states == 2 * (14 + 4)            # 14 rotor + 2 x 2 ring coordinates
    # a kept DOF's value is its coordinate: the probe row is one unit weight
    w = m.probe_rows(2, 'x') / m.length_scale
    assert np.flatnonzero(w).tolist() == [4] and w[4] == 1.0


def test_static_loads_on_kept_dofs_are_exact():
    """Forces and a moment at the bearings and a wheel: the reduced static deflection of
    every global DOF equals the full one (to rounding; 1e-14 measured, bound 1e-11).
    """
    cfg = _cfg(2)
    full, red = assemble(load_config(CONFIG)), assemble(cfg)
    K = _supported(cfg, full)
    f = np.zeros(full.n_full)
    f[dof(1, 'x')], f[dof(4, 'y')], f[dof(0, 'a')] = 3.0, -2.0, 0.5
    u = np.linalg.solve(K, f)
    T = red.T
    u_red = T @ np.linalg.solve(T.T @ K @ T, T.T @ f)
    assert np.abs(u_red - u).max() <= 1e-11 * np.abs(u).max()


@pytest.mark.parametrize('modes', [0, 2, 4])
def test_frequencies_bound_the_full_ones_from_above_and_converge(modes):
    """Rayleigh-Ritz: every reduced frequency of the supported, non-rotating shaft lies
    above the full one of the same rank; the lowest eight (four bending pairs) agree to
    4e-5 with no modes (static condensation, measured 3.3e-5) and to 1e-6 with two or
    four (measured 5e-7, 3.4e-7).
    """
    cfg = _cfg(modes)
    full, red = assemble(load_config(CONFIG)), assemble(cfg)
    K = _supported(cfg, full)
    w_full = np.sqrt(sla.eigh(K, full.M_full, eigvals_only=True))
    T = red.T
    w_red = np.sqrt(sla.eigh(T.T @ K @ T, red.M, eigvals_only=True))
    assert np.all(w_red >= w_full[:w_red.size] * (1 - 1e-12))
    rel = (w_red[:8] - w_full[:8]) / w_full[:8]
    assert rel.max() < (4e-5 if modes == 0 else 1e-6)
    assert 12 + modes == T.shape[1]


def test_run_up_from_rest_matches_the_full_model():
    """Paper rotor at omega_bar 10 from rest, 40 revolutions at rtol 1e-9: journal, ring
    and wheel centres once per revolution. Two modes: 3.3e-6 of C_i + C_o measured (the
    model error); the bound is the rig's once-per-revolution budget, 1e-5. Without the
    wheels' tilts kept (4 modes, journal and wheel translations only) it was 3.7e-4; no modes
    (static condensation) give 2.7e-4 and one mode 1.6e-4, so the test tells a reduction that
    misses dynamics (its check on no modes: above 1e-4).
    """
    def probes(cfg):
        m = build_model(cfg)
        s = m.system(omega_bar=10.0)
        T = s.period(s.p)
        tr = integrate(s, np.zeros(s.n), T * np.arange(41), rtol=1e-9, atol=1e-11,
                       method='bdf', event=False)
        assert tr.status == 0
        return m.centres(tr.y) / m.length_scale
    ref = probes(load_config(CONFIG))
    err = np.abs(probes(_cfg(2)) - ref).max()
    assert err < 1e-5, err
    assert np.abs(probes(_cfg(0)) - ref).max() > 1e-4   # the check can fail


def test_modal_atol_factor_scales_the_modal_states_only():
    m = build_model(_cfg(2, factor=1e4))
    s = m.system(omega_bar=10.0)
    a = s.atol_vector(1e-8)
    modal = [i for i, k in enumerate(m.rotor.kinds) if k == 'modal']
    big = sorted(modal + [m.nq + i for i in modal])
    assert np.flatnonzero(a != 1e-8).tolist() == big
    assert np.allclose(a[big], 1e-4, rtol=1e-15)
    # the integrators apply it: the same run as an explicit atol vector, bitwise
    T = s.period(s.p)
    y0 = np.zeros(s.n)
    plain = System(s.rhs, s.jac, s.p, s.n, s.event, s.param_index, s.period)
    r1 = integrate(s, y0, T * np.arange(3), rtol=5e-7, atol=1e-8, method='bdf')
    r2 = integrate(plain, y0, T * np.arange(3), rtol=5e-7, atol=a, method='bdf')
    assert np.array_equal(r1.y, r2.y)
    # factor 1: no scaling at all; no reduction: none
    assert build_model(_cfg(2, factor=1.0)).system(omega_bar=10.0).atol_scale is None
    assert build_model(load_config(CONFIG)).system(omega_bar=10.0).atol_scale is None


def test_bad_reductions_are_one_line_errors():
    with pytest.raises(ConfigError) as e:
        build_model(_cfg(13))
    assert e.value.field == 'shaft.reduction.modes' and '[0, 12]' in str(e.value)
    with pytest.raises(ConfigError) as e:
        _cfg(-1)
    assert e.value.field == 'shaft.reduction.modes'
    with pytest.raises(ConfigError) as e:
        _cfg(2, factor=0.5)
    assert e.value.field == 'shaft.reduction.modal_atol_factor'
    with pytest.raises(ConfigError) as e:
        build_model(_cfg(2, rigid=True))
    assert e.value.field == 'shaft.reduction'
    # no shaft mass (lumped): the interior nodes carry no inertia
    with pytest.raises(ConfigError) as e:
        build_model(_cfg(2, density=0.0))
    assert e.value.field == 'shaft.reduction' and 'no inertia' in str(e.value)


def test_periodic_orbit_and_floquet_multipliers_match_the_full_model():
    """The synchronous orbit at omega_bar 6.1 (two multipliers at |mu| 0.997, just below the
    Neimark-Sacker point at 6.175) by shooting on both models: orbit within 1e-6 and the
    four largest |mu| within 1e-5 (measured 2e-8 and 2e-7; the located onsets of omega_bar
    5.5..7 agree to 2e-5, docs/performance.md 2c).
    """
    from turbo_rig.solvers.floquet import multipliers
    from turbo_rig.solvers.integrate import flow
    from turbo_rig.solvers.shooting import shoot
    out = []
    for cfg in (load_config(CONFIG), _cfg(2)):
        m = build_model(cfg)
        s = m.system(omega_bar=6.1)
        T = s.period(s.p)
        st = integrate(s, np.zeros(s.n), T * np.arange(61), rtol=1e-8, atol=1e-10,
                       method='bdf', event=False)
        orb = shoot(s, st.y[-1], flow, flow_kw=dict(rtol=1e-9, atol=1e-11))
        assert orb.converged, orb.message
        mu = np.sort(np.abs(multipliers(orb.phi)))[::-1][:4]
        out.append((m.centres(orb.u) / m.length_scale, mu))
    (p_full, mu_full), (p_red, mu_red) = out
    assert np.abs(p_red - p_full).max() < 1e-6
    assert np.abs(mu_red - mu_full).max() < 1e-5
    assert 0.99 < mu_full[0] < 1.0


def test_rig_reduction_derives_the_model_config(tmp_path, capsys):
    """``turbo-rig rig --reduction MODES``: the model config with shaft.reduction set and
    the rest as written (the rig writes it into the run directory); a bad MODES is refused
    in one line naming --reduction and its range, before any node or folder exists.
    """
    from turbo_rig.cli import main
    from turbo_rig.config.load import load_yaml
    from turbo_rig.ros.rig import reduced_model
    raw = load_yaml(CONFIG)
    data = reduced_model(CONFIG, 2)
    assert data['shaft']['reduction'] == {'modes': 2}
    assert data['name'] == raw['name'] + '_reduced2'
    assert {k: v for k, v in data.items() if k not in ('shaft', 'name')} == \
        {k: v for k, v in raw.items() if k not in ('shaft', 'name')}
    assert {k: v for k, v in data['shaft'].items() if k != 'reduction'} == raw['shaft']
    assert build_model(load_config(data)).n_states == 36
    for bad, allowed in (('99', '[0, 12]'), ('-1', '[0, 800]')):
        out = tmp_path / ('run' + bad)
        assert main(['rig', '--reduction', bad, '--out', str(out)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and '--reduction' in err[0] and allowed in err[0], err
        assert not out.exists()
