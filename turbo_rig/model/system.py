"""RotorModel: a validated config turned into scaled matrices, the packed data vector ``p``
and compiled :class:`~turbo_rig.solvers.base.System` objects.

Scales (MODEL.md section 4): length L = C_i + C_o of the first floating-ring bearing (or the
clearance of the first plain bearing, or ``scales.length``), time t_s = sqrt(L / g_ref)
with g_ref = 9.81 m/s^2, so omega_bar = Omega t_s is the paper's dimensionless speed and
gravity reads -g/g_ref in scaled units. Slopes are scaled by L / l_ref with l_ref the rotor
span (node z range), or ``scales.slope_length``.
"""
import math
from dataclasses import dataclass

import numpy as np

from turbo_rig.config.errors import ConfigError
from turbo_rig.model import layout as L
from turbo_rig.model import rhs as crhs
from turbo_rig.model.films import film_coefficient
from turbo_rig.model.ring_speed import isothermal_ratio
from turbo_rig.model.rotor import assemble, dof
from turbo_rig.model.thermal_frb import thermal_tables
from turbo_rig.solvers.base import System

G_REF = 9.81  # m/s^2, reference gravity of the dimensionless speed and time


def _nz_range(*rows):
    """[lo, hi) index range holding every nonzero of the given equal-length rows (0, 0 if
    none): the compiled rhs loops over this range only (journal and disk selectors have
    one or few nonzeros).
    """
    nz = np.flatnonzero(np.any(np.vstack(rows) != 0.0, axis=0))
    return (0, 0) if nz.size == 0 else (int(nz[0]), int(nz[-1]) + 1)


@dataclass
class BearingInfo:
    """Per-bearing data in SI (for reports, coefficients and the ROS layer)."""

    name: str
    kind: str
    node: int               # 1-based node number
    journal_radius: float
    inner_clearance: float  # plain bearings: the film clearance
    outer_clearance: float  # nan for plain/linear
    inner_K: float          # film coefficient K = mu R L (R/C)^2 (L/D)^2, N s
    outer_K: float
    ring_mass: float
    ring_state: int         # state index of ring x, -1 if none
    spin_state: int         # state index of ring spin (dynamic model), -1 if none
    hole_area: float


class Layout:
    """State indices of the physical probes (journals, rings, disks)."""

    def __init__(self, model):
        self._m = model
        self.nq = model.nq
        self.nr = model.nr
        self.n_states = model.n_states

    def journal_xy(self, b):
        """Rotor-coordinate weights are general; returns (ix, iy) when the journal's x, y are
        themselves coordinates (flexible rotor without condensation), else raises.
        """
        node0 = self._m.bearings[b].node - 1
        return self._m.coord_index(dof(node0, 'x')), self._m.coord_index(dof(node0, 'y'))

    def ring_xy(self, b):
        """State indices (ix, iy) of ring b's displacement; velocities are + nq."""
        i = self._m.bearings[b].ring_state
        if i < 0:
            raise ValueError('bearing %d has no floating ring' % b)
        return i, i + 1


class RotorModel:
    """The assembled rotor-bearing model of one config (see module docstring)."""

    def __init__(self, cfg):
        self.cfg = cfg
        self.rotor = assemble(cfg)
        self.nr = self.rotor.nr
        self._scales()
        self._bearings()
        self.nq = self.nr + 2 * self.n_rings
        self.dynamic_rings = cfg['ring_speed']['model'] == 'dynamic'
        self.n_states = 2 * self.nq + (self.n_rings if self.dynamic_rings else 0)
        if self.dynamic_rings:
            k = 0
            for b in self.bearings:
                if b.kind == 'floating_ring':
                    b.spin_state = 2 * self.nq + k
                    k += 1
        self.thermal = thermal_tables(self) if cfg['ring_speed']['model'] == 'thermal' \
            else None
        self.ring_ratio = self._fixed_ratio()
        self.p0 = self._pack()
        self.layout = Layout(self)
        self.names = self._state_names()

    # ---------------------------------------------------------------- scales
    def _scales(self):
        cfg = self.cfg
        ls = cfg['scales']['length']
        if ls is None:
            for b in cfg['bearings']:
                if b['type'] == 'floating_ring':
                    ls = b['inner_film']['clearance'] + b['outer_film']['clearance']
                    break
                if b['type'] == 'plain':
                    ls = b['film']['clearance']
                    break
        if ls is None:
            ls = 1e-4
        self.length_scale = float(ls)
        self.time_scale = math.sqrt(self.length_scale / G_REF)
        z = self.rotor.z
        span = float(z[-1] - z[0]) if len(z) > 1 else 0.0
        lref = cfg['scales']['slope_length'] or (span if span > 0 else 0.1)
        self.slope_length = float(lref)
        # translations and modal coordinates (modes scaled to a largest translation of 1)
        # in units of the length scale, slopes in units of length scale / slope length
        self.S = np.array([self.length_scale / lref if k == 'slope' else self.length_scale
                           for k in self.rotor.kinds])

    def omega_bar(self, omega):
        """Dimensionless speed omega_bar = Omega sqrt(L / g_ref) for Omega in rad/s."""
        return np.asarray(omega) * self.time_scale

    def omega(self, omega_bar):
        """Shaft speed in rad/s for a dimensionless speed."""
        return np.asarray(omega_bar) / self.time_scale

    @staticmethod
    def rpm(omega):
        """rad/s -> rev/min."""
        return np.asarray(omega) * 60.0 / (2.0 * np.pi)

    # ---------------------------------------------------------------- bearings
    def _bearings(self):
        self.bearings = []
        self.n_rings = 0
        for b in self.cfg['bearings']:
            kind = b['type']
            info = BearingInfo(b['name'], kind, b['node'], b['journal_radius'] or float('nan'),
                               float('nan'), float('nan'), 0.0, 0.0, 0.0, -1, -1,
                               b['feed_hole_area'])
            if kind == 'floating_ring':
                fi, fo, ring = b['inner_film'], b['outer_film'], b['ring']
                info.inner_clearance = fi['clearance']
                info.outer_clearance = fo['clearance']
                info.inner_K = film_coefficient(b['journal_radius'], fi['length'],
                                                fi['clearance'], fi['viscosity'])
                info.outer_K = film_coefficient(ring['outer_radius'], fo['length'],
                                                fo['clearance'], fo['viscosity'])
                info.ring_mass = ring['mass']
                info.ring_state = self.nr + 2 * self.n_rings
                self.n_rings += 1
            elif kind == 'plain':
                f = b['film']
                info.inner_clearance = f['clearance']
                info.inner_K = film_coefficient(b['journal_radius'], f['length'],
                                                f['clearance'], f['viscosity'])
            self.bearings.append(info)

    def _fixed_ratio(self):
        rs = self.cfg['ring_speed']
        if rs['model'] == 'constant':
            return rs['ratio']
        if rs['model'] == 'thermal':
            # for reports only (the rhs reads the film tables): the mean ratio of the rings
            # at the operating speed and feed pressure
            op = self.cfg['operating']
            return float(np.mean(self.thermal.at(op['speed'], op['feed_pressure'])['ratio']))
        rings = [b for b in self.cfg['bearings'] if b['type'] == 'floating_ring']
        if not rings:
            return 0.0
        ratios = [isothermal_ratio(b, rs['torque']) for b in rings]
        # one ratio for all rings in the fixed-ratio models; identical bearings give one value
        return float(np.mean(ratios))

    def ring_ratio_isothermal(self, bearing):
        """Isothermal ring/journal speed ratio of a BearingInfo (floating ring)."""
        bc = next(b for b in self.cfg['bearings'] if b['name'] == bearing.name)
        return isothermal_ratio(bc, self.cfg['ring_speed']['torque'])

    def coord_index(self, global_dof):
        """Reduced-coordinate index whose T column is the unit vector of ``global_dof``."""
        T = self.rotor.T
        row = T[global_dof]
        hits = np.nonzero(np.abs(row) > 0)[0]
        if len(hits) == 1 and row[hits[0]] == 1.0 and np.count_nonzero(T[:, hits[0]]) == 1:
            return int(hits[0])
        raise ValueError('DOF %d is not an independent coordinate (rigid or condensed rotor);'
                         ' use probe_rows()' % global_dof)

    def probe_rows(self, node, which):
        """Row vector w (length nr) with physical DOF value = w . q_r (SI, m or rad) for a
        1-based node and DOF 'x', 'a', 'y', 'b' (works for rigid and condensed rotors).
        """
        return self.rotor.T[dof(node - 1, which)] * self.S

    # ---------------------------------------------------------------- packing
    def _pack(self):
        cfg = self.cfg
        nr, nq = self.nr, self.nq
        ts, ls = self.time_scale, self.length_scale
        R = self.rotor
        Sinv = 1.0 / self.S
        Minv = np.linalg.inv(R.M)
        B = (Sinv[:, None] * Minv) * ts ** 2          # S^-1 M^-1 t_s^2 (per newton)
        AK = (Sinv[:, None] * (Minv @ R.K) * self.S[None, :]) * ts ** 2
        AC = (Sinv[:, None] * (Minv @ R.C) * self.S[None, :]) * ts
        AG = (Sinv[:, None] * (Minv @ R.G) * self.S[None, :])
        g = cfg['gravity']
        ry_full = np.zeros(R.n_full)
        ry_full[2::4] = 1.0
        W_full = -g * (R.M_full @ ry_full)
        grav = np.zeros(nq)
        grav[:nr] = B @ (R.T.T @ W_full)
        for b in self.bearings:
            if b.ring_state >= 0:
                grav[b.ring_state + 1] = -g * ts ** 2 / ls
        nbear = len(self.bearings)
        bstride = L.B_VEC + 4 * nr
        imbs = cfg['imbalance']
        istride = L.I_VEC + 2 * nr
        lin_rows = []
        for b in cfg['bearings']:
            if b['type'] == 'linear':
                lin_rows.append(len(b['linear']['kxx']))
        rs = cfg['ring_speed']
        ntab = len(rs['table_speed']) if rs['model'] == 'table' else 0
        th = self.thermal
        nth = 0 if th is None else (2 + th.speeds.size + th.feed_pressures.size
                                    + self.n_rings * L.TH_COLS * th.speeds.size
                                    * th.feed_pressures.size)
        gi, gj = np.nonzero(AG)
        size = (L.HEADER + 3 * nr * nr + 1 + 3 * gi.size + nq + nbear * bstride
                + len(imbs) * istride + 4 * L.MAXK + 2 * ntab + nth
                + sum(9 * n for n in lin_rows) + 8)
        p = np.zeros(size)
        o = L.HEADER

        def put(arr):
            nonlocal o
            arr = np.ravel(arr)
            p[o:o + arr.size] = arr
            start = o
            o += arr.size
            return start

        p[L.H_NR], p[L.H_NB], p[L.H_NQ], p[L.H_NS] = nr, nbear, nq, self.n_states
        p[L.H_RING_MODEL] = L.RING_MODELS[rs['model']]
        p[L.H_O_AK] = put(AK.T)          # transposed: the rhs runs down the columns
        p[L.H_O_AC] = put(AC.T)
        p[L.H_O_AG] = put(AG.T)
        p[L.H_O_GSP] = put(np.concatenate([[gi.size], np.column_stack(
            [gi, gj, AG[gi, gj]]).ravel()]))
        p[L.H_O_GRAV] = put(grav)
        p[L.H_RING_RATIO] = self.ring_ratio
        p[L.H_LOAD] = 1.0
        p[L.H_ECC_LIMIT] = cfg['contact']['eccentricity_limit']
        p[L.H_TS] = ts
        p[L.H_LS] = ls
        p[L.H_NRING] = self.n_rings
        p[L.H_ECC_CLAMP] = 1e-6
        # bearings
        p[L.H_O_BEAR] = o
        p[L.H_BEAR_STRIDE] = bstride
        lin_blocks = []
        for k, (b, bc) in enumerate(zip(self.bearings, cfg['bearings'])):
            b0 = o + k * bstride
            p[b0 + L.B_TYPE] = L.BEARING_TYPES[b.kind]
            p[b0 + L.B_RING] = b.ring_state
            p[b0 + L.B_SPIN] = b.spin_state
            node0 = b.node - 1
            ix, iy = dof(node0, 'x'), dof(node0, 'y')
            rx = R.T[ix] * self.S / ls
            ryv = R.T[iy] * self.S / ls
            colx = B @ R.T[ix]
            coly = B @ R.T[iy]
            v = b0 + L.B_VEC
            p[v:v + nr], p[v + nr:v + 2 * nr] = rx, ryv
            p[v + 2 * nr:v + 3 * nr], p[v + 3 * nr:v + 4 * nr] = colx, coly
            p[b0 + L.B_RLO], p[b0 + L.B_RHI] = _nz_range(rx, ryv)
            p[b0 + L.B_CLO], p[b0 + L.B_CHI] = _nz_range(colx, coly)
            if b.kind == 'floating_ring':
                ring = bc['ring']
                fi, fo = bc['inner_film'], bc['outer_film']
                p[b0 + L.B_KIN] = ls / fi['clearance']
                p[b0 + L.B_KOUT] = ls / fo['clearance']
                p[b0 + L.B_FIN] = b.inner_K / ts
                p[b0 + L.B_FOUT] = b.outer_K / ts
                p[b0 + L.B_RACC] = ts ** 2 / (ring['mass'] * ls)
                p[b0 + L.B_RR] = ring['inner_radius'] / b.journal_radius
                p[b0 + L.B_HOLE] = b.hole_area
                p[b0 + L.B_IR] = ring['polar_inertia']
                p[b0 + L.B_KTI] = 2 * np.pi * fi['viscosity'] * ring['inner_radius'] ** 3 \
                    * fi['length'] / fi['clearance']
                p[b0 + L.B_KTO] = 2 * np.pi * fo['viscosity'] * ring['outer_radius'] ** 3 \
                    * fo['length'] / fo['clearance']
            elif b.kind == 'plain':
                p[b0 + L.B_KIN] = ls / bc['film']['clearance']
                p[b0 + L.B_FIN] = b.inner_K / ts
            else:
                lin_blocks.append((b0, bc['linear']))
        o += nbear * bstride
        # imbalance
        p[L.H_O_IMB] = o
        p[L.H_N_IMB] = len(imbs)
        p[L.H_IMB_STRIDE] = istride
        disks = {d['name']: d for d in cfg['disks']}
        self.imbalance_names = []
        for k, imb in enumerate(imbs):
            i0 = o + k * istride
            d = disks[imb['disk']]
            p[i0 + L.I_MASS] = d['mass']
            ratio = imb['eccentricity_ratio']
            if ratio is None:
                ratio = imb['eccentricity'] / ls
            p[i0 + L.I_ECC] = ratio
            p[i0 + L.I_PHASE] = imb['phase']
            node0 = d['node'] - 1
            v = i0 + L.I_VEC
            p[v:v + nr] = B @ R.T[dof(node0, 'x')]
            p[v + nr:v + 2 * nr] = B @ R.T[dof(node0, 'y')]
            p[i0 + L.I_LO], p[i0 + L.I_HI] = _nz_range(p[v:v + nr], p[v + nr:v + 2 * nr])
            self.imbalance_names.append(imb['disk'])
        o += len(imbs) * istride
        # profiles (constant by default)
        p[L.H_O_SPEED] = o
        p[L.H_N_SPEED] = 1
        p[o + L.MAXK] = self.omega_bar(cfg['operating']['speed'])
        o += 2 * L.MAXK
        p[L.H_O_FEED] = o
        p[L.H_N_FEED] = 1
        p[o + L.MAXK] = cfg['operating']['feed_pressure']
        o += 2 * L.MAXK
        p[L.H_O_RTAB] = o
        p[L.H_N_RTAB] = ntab
        if ntab:
            p[o:o + ntab] = np.asarray(rs['table_speed']) * ts
            p[o + ntab:o + 2 * ntab] = rs['table_ratio']
            o += 2 * ntab
        if th is not None:
            o = self._pack_thermal(p, o)
        p[L.H_O_LIN] = o
        for b0, lin in lin_blocks:
            n = len(lin['kxx'])
            p[b0 + L.B_O_LIN] = o
            p[b0 + L.B_N_LIN] = n
            for j, key in enumerate(('speeds', 'kxx', 'kxy', 'kyx', 'kyy',
                                     'cxx', 'cxy', 'cyx', 'cyy')):
                p[o + j * n:o + (j + 1) * n] = lin[key]
            o += 9 * n
        return p

    def _pack_thermal(self, p, o):
        """Write the thermal film tables (see layout.B_O_TH) at offset o; return the end."""
        th, ts, ls = self.thermal, self.time_scale, self.length_scale
        nw, npf = th.speeds.size, th.feed_pressures.size
        p[o], p[o + 1] = nw, npf
        p[o + 2:o + 2 + nw] = th.speeds * ts
        p[o + 2 + nw:o + 2 + nw + npf] = th.feed_pressures
        o += 2 + nw + npf
        ob, sb = int(p[L.H_O_BEAR]), int(p[L.H_BEAR_STRIDE])
        for k, b in enumerate(self.bearings):
            if b.kind != 'floating_ring':
                continue
            s = th.states[k]                     # arrays (npf, nw)
            bc = self.cfg['bearings'][k]
            ki = film_coefficient(b.journal_radius, bc['inner_film']['length'],
                                  s['C_inner'], s['mu_inner'])
            ko = film_coefficient(bc['ring']['outer_radius'], bc['outer_film']['length'],
                                  s['C_outer'], s['mu_outer'])
            p[ob + k * sb + L.B_O_TH] = o
            for col in (s['ratio'], ls / s['C_inner'], ls / s['C_outer'], ki / ts, ko / ts):
                p[o:o + nw * npf] = np.ravel(col)
                o += nw * npf
        return o

    def film_properties(self, speed, feed_pressure=None):
        """Per bearing at shaft speed(s) (rad/s) and feed pressure (Pa, default the operating
        one): dict of arrays 'ratio', 'inner_K', 'outer_K' (N s), 'inner_clearance',
        'outer_clearance' (m), as the rhs sees them (thermal: interpolated tables).
        """
        fp = self.cfg['operating']['feed_pressure'] if feed_pressure is None \
            else feed_pressure
        speed = np.atleast_1d(np.asarray(speed, dtype=float))
        p = self.p0
        ob, sb = int(p[L.H_O_BEAR]), int(p[L.H_BEAR_STRIDE])
        y = np.zeros(self.n_states)
        out = []
        for k, b in enumerate(self.bearings):
            d = {key: np.full(speed.size, np.nan) for key in
                 ('ratio', 'inner_K', 'outer_K', 'inner_clearance', 'outer_clearance')}
            if b.kind == 'floating_ring' and not self.dynamic_rings:
                for i, w in enumerate(self.omega_bar(speed)):
                    wr, kin, kout, fin, fout = crhs.film_scales(
                        float(w), float(fp), y, p, ob + k * sb, self.nq)
                    if w <= 0:     # the ratio's limit at rest: evaluate at a tiny speed
                        wr = crhs.film_scales(1e-200, float(fp), y, p, ob + k * sb,
                                              self.nq)[0]
                        w = 1e-200
                    d['ratio'][i] = wr / w
                    d['inner_clearance'][i] = self.length_scale / kin
                    d['outer_clearance'][i] = self.length_scale / kout
                    d['inner_K'][i] = fin * self.time_scale
                    d['outer_K'][i] = fout * self.time_scale
            elif b.kind != 'linear':     # constants (the dynamic model's ratio is a state)
                d['inner_K'][:] = b.inner_K
                d['outer_K'][:] = b.outer_K
                d['inner_clearance'][:] = b.inner_clearance
                d['outer_clearance'][:] = b.outer_clearance
            out.append(d)
        return out

    def film_temperatures(self, speed, feed_pressure):
        """Film temperatures (K) [inner_0, outer_0, inner_1, ...] in the order of
        :meth:`film_names` at shaft speed (rad/s) and feed pressure (Pa), interpolated in the
        thermal tables as the rhs does; None without the thermal model, nan where no film.
        """
        th = self.thermal
        if th is None:
            return None
        out = np.full(2 * len(self.bearings), np.nan)
        for k, s in enumerate(th.states):
            if s is not None:
                out[2 * k:2 * k + 2] = [th.interpolate(s[key], speed, feed_pressure)
                                        for key in ('T_inner', 'T_outer')]
        return out

    # ---------------------------------------------------------------- parameters
    @property
    def param_index(self):
        """Names of continuable parameters -> index in p."""
        p = self.p0
        idx = {'speed': int(p[L.H_O_SPEED]) + L.MAXK,
               'feed_pressure': int(p[L.H_O_FEED]) + L.MAXK,
               'load_factor': L.H_LOAD}
        oi, si = int(p[L.H_O_IMB]), int(p[L.H_IMB_STRIDE])
        for k, name in enumerate(self.imbalance_names):
            idx['eccentricity_ratio.' + name] = oi + k * si + L.I_ECC
            idx['phase.' + name] = oi + k * si + L.I_PHASE
        return idx

    def make_p(self, speed=None, feed_pressure=None, omega_bar=None, load_factor=1.0,
               imbalance=True, eccentricity_ratio=None, phase=None):
        """A copy of p at a constant speed (rad/s, or ``omega_bar``) and feed pressure (Pa).

        ``imbalance=False`` zeroes all imbalance (autonomous system); ``eccentricity_ratio``
        / ``phase`` are dicts disk name -> value (dimensionless / rad).
        """
        p = self.p0.copy()
        idx = self.param_index
        if omega_bar is None and speed is not None:
            if not (0.0 <= speed <= 1e5) or not np.isfinite(speed):
                raise ConfigError('speed', 'value %r out of range' % (speed,),
                                  '[0, 1e5] rad/s')
            omega_bar = float(self.omega_bar(speed))
        if omega_bar is not None:
            self.set_speed_profile(p, [0.0], [omega_bar])
        if feed_pressure is not None:
            self.set_feed_profile(p, [0.0], [feed_pressure])
        p[L.H_LOAD] = load_factor
        for name in self.imbalance_names:
            if not imbalance:
                p[idx['eccentricity_ratio.' + name]] = 0.0
            if eccentricity_ratio and name in eccentricity_ratio:
                p[idx['eccentricity_ratio.' + name]] = eccentricity_ratio[name]
            if phase and name in phase:
                p[idx['phase.' + name]] = phase[name]
        return p

    def system(self, speed=None, feed_pressure=None, omega_bar=None, imbalance=True, **kw):
        """The compiled System at constant speed (rad/s) / feed pressure (Pa)."""
        p = self.make_p(speed=speed, feed_pressure=feed_pressure, omega_bar=omega_bar,
                        imbalance=imbalance, **kw)
        return self.system_from_p(p)

    def system_from_p(self, p):
        """Wrap a data vector p (e.g. with a run-up profile written in) as a System."""
        k = self.param_index['speed']
        return System(rhs=crhs.rhs, jac=crhs.jac, p=p, n=self.n_states,
                      event=crhs.contact_event, param_index=self.param_index,
                      period=lambda pp, k=k: 2.0 * np.pi / pp[k] if pp[k] > 0 else None,
                      scales=self.state_scales(), names=list(self.names),
                      atol_scale=self.atol_scale())

    def atol_scale(self):
        """Per-state factor on the integrators' atol: ``shaft.reduction.modal_atol_factor``
        on the modal coordinates of a reduced shaft and their rates, else None (1 on every
        state). The modal coordinates are interior shaft motion no probe shows; the error
        control then acts on what the rig observes (bearing, disk and ring coordinates),
        see docs/performance.md 2b and 2c.
        """
        red = self.cfg['shaft'].get('reduction')
        modal = [i for i, k in enumerate(self.rotor.kinds) if k == 'modal']
        if red is None or not modal or red['modal_atol_factor'] == 1.0:
            return None
        a = np.ones(self.n_states)
        for i in modal:
            a[i] = a[self.nq + i] = red['modal_atol_factor']
        return a

    @staticmethod
    def _profile(p, slot_o, slot_n, t_knots, values, what, lo, hi):
        t = np.atleast_1d(np.asarray(t_knots, dtype=float))
        v = np.atleast_1d(np.asarray(values, dtype=float))
        if t.shape != v.shape or t.ndim != 1 or not 1 <= t.size <= L.MAXK:
            raise ConfigError(what, 'needs 1..%d knots with matching times and values'
                              % L.MAXK, 'equal-length lists')
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
            raise ConfigError(what, 'non-finite knot', 'finite numbers')
        if np.any(np.diff(t) <= 0):
            raise ConfigError(what + '.times', 'knot times must increase', 'increasing')
        if np.any(v < lo) or np.any(v > hi):
            raise ConfigError(what, 'value out of range', '[%g, %g]' % (lo, hi))
        o = int(p[slot_o])
        p[slot_n] = t.size
        p[o:o + L.MAXK] = 0.0
        p[o + L.MAXK:o + 2 * L.MAXK] = 0.0
        p[o:o + t.size] = t
        p[o + L.MAXK:o + L.MAXK + t.size] = v
        return p

    def _thermal_range(self, values, grid, what, unit, scale=1.0):
        """Raise when a profile leaves the thermal film tables (they are constant beyond)."""
        if self.thermal is not None and np.max(values) > grid[-1] * scale * (1 + 1e-12):
            raise ConfigError('ring_speed.thermal.table.' + what, '%g %s requested, beyond '
                              'the thermal table' % (np.max(values) / scale, unit),
                              '>= the highest speed or feed pressure of the analysis')

    def set_speed_profile(self, p, t_bar_knots, omega_bar_knots):
        """Write a piecewise-linear speed profile (t_bar, omega_bar knots) into p."""
        out = self._profile(p, L.H_O_SPEED, L.H_N_SPEED, t_bar_knots, omega_bar_knots,
                            'speed_profile', 0.0, 1e5 * self.time_scale)
        if self.thermal is not None:
            self._thermal_range(np.atleast_1d(omega_bar_knots), self.thermal.speeds,
                                'speed_max', 'rad/s', self.time_scale)
        return out

    def set_feed_profile(self, p, t_bar_knots, pressure_pa_knots):
        """Write a piecewise-linear oil-feed pressure profile (t_bar, Pa) into p."""
        out = self._profile(p, L.H_O_FEED, L.H_N_FEED, t_bar_knots, pressure_pa_knots,
                            'feed_profile', 0.0, 1e8)
        if self.thermal is not None:
            self._thermal_range(np.atleast_1d(pressure_pa_knots), self.thermal.feed_pressures,
                                'feed_pressures', 'Pa')
        return out

    # ---------------------------------------------------------------- outputs
    def state_scales(self):
        """Physical value per unit scaled state (m, rad, m/s, rad/s, and ring spin rad/s)."""
        qs = np.concatenate([self.S, np.full(2 * self.n_rings, self.length_scale)])
        vs = qs / self.time_scale
        spin = np.full(self.n_states - 2 * self.nq, 1.0 / self.time_scale)
        return np.concatenate([qs, vs, spin])

    def _state_names(self):
        q = list(self.rotor.labels)
        for b in self.bearings:
            if b.ring_state >= 0:
                q += ['xR_%s' % b.name, 'yR_%s' % b.name]
        names = q + ['d' + n for n in q]
        for b in self.bearings:
            if b.spin_state >= 0:
                names.append('wR_%s' % b.name)
        return names

    def film_eccentricities(self, y, p=None, t_bar=None):
        """Film eccentricity ratios [inner_0, outer_0, inner_1, ...]; -1 where no film.
        ``t_bar`` (scalar or one per state) matters only where the clearances follow the
        speed profile (thermal model); default 0.
        """
        p = self.p0 if p is None else p
        y = np.atleast_2d(np.asarray(y, dtype=float))
        out = np.empty((y.shape[0], 2 * len(self.bearings)))
        tt = np.zeros(y.shape[0]) if t_bar is None else \
            np.broadcast_to(np.asarray(t_bar, dtype=float), (y.shape[0],))
        crhs.film_eccentricities_record(np.ascontiguousarray(tt), np.ascontiguousarray(y), p,
                                        out)
        return out[0] if out.shape[0] == 1 else out

    def film_names(self):
        """Names of the entries of :meth:`film_eccentricities`."""
        out = []
        for b in self.bearings:
            out += ['%s.inner' % b.name if b.kind == 'floating_ring' else '%s.film' % b.name,
                    '%s.outer' % b.name]
        return out

    def ring_speeds(self, t_bar, y, p=None, speed=None):
        """Ring spin rates (rad/s) of the floating rings: at one time ``t_bar`` and state ``y``
        (shape (n_rings,)), or along a record, ``t_bar`` (n,) and ``y`` (n, n_states) (shape
        (n, n_rings)).

        The shaft speed is ``speed`` (rad/s, scalar or (n,): the speeds of the record, e.g.
        of a run-up), else the speed profile of ``p`` (the data vector the record was
        integrated with) at ``t_bar``. With neither, only the dynamic ring model (spin in the
        state) has an answer: the others raise ConfigError rather than assume the constant
        operating speed, which is wrong on a run-up record.
        """
        if p is None and speed is None and not self.dynamic_rings:
            raise ConfigError('speed', 'ring speeds of a record need its shaft speed',
                              'speed= (rad/s, the record\'s speeds) or p= (the data vector '
                              'it was integrated with)')
        y = np.asarray(y, dtype=float)
        one = y.ndim == 1
        y = np.atleast_2d(y)
        tb = np.ascontiguousarray(np.broadcast_to(np.asarray(t_bar, dtype=float), (len(y),)))
        wb = np.zeros(len(y)) if speed is None else np.ascontiguousarray(
            np.broadcast_to(np.asarray(speed, dtype=float), (len(y),))) * self.time_scale
        n_rings = sum(b.kind == 'floating_ring' for b in self.bearings)
        out = np.empty((len(y), n_rings))
        crhs.ring_speeds_record(tb, np.ascontiguousarray(y), self.p0 if p is None else p, wb,
                                speed is not None, out)
        out /= self.time_scale
        return out[0] if one else out

    def shaft_speed(self, t_bar, p=None):
        """Shaft speed (rad/s) at time t_bar of the profile in p."""
        p = self.p0 if p is None else p
        w, _, _ = crhs.speed_at(float(t_bar), p)
        return w / self.time_scale

    def journal_position(self, y, b):
        """Journal centre (x, y) of bearing b in metres for state(s) y."""
        node = self.bearings[b].node
        y = np.asarray(y)
        wx, wy = self.probe_rows(node, 'x'), self.probe_rows(node, 'y')
        return y[..., :self.nr] @ wx, y[..., :self.nr] @ wy

    def ring_position(self, y, b):
        """Ring centre (x, y) of bearing b in metres for state(s) y."""
        i, j = self.layout.ring_xy(b)
        y = np.asarray(y)
        return y[..., i] * self.length_scale, y[..., j] * self.length_scale

    def centres(self, y):
        """Journal and ring centres of every bearing, then every disk centre, for state(s)
        ``y``: rows (x, y) in metres, shape (2 (2 n_bearings + n_disks),) + y.shape[:-1]
        (a plain bearing's ring rows are left out). What the rig's probes and wheels show:
        the common ground on which models of different coordinates (a beam and its reduced
        shaft) are compared.
        """
        rows = []
        for b, info in enumerate(self.bearings):
            rows += list(self.journal_position(y, b))
            if info.ring_state >= 0:
                rows += list(self.ring_position(y, b))
        for d in self.cfg['disks']:
            rows += list(self.disk_position(y, d['node']))
        return np.array(rows)

    def disk_position(self, y, node):
        """Centre (x, y) in metres of 1-based ``node``."""
        y = np.asarray(y)
        return (y[..., :self.nr] @ self.probe_rows(node, 'x'),
                y[..., :self.nr] @ self.probe_rows(node, 'y'))


def build_model(cfg):
    """Build the :class:`RotorModel` of a config: a YAML path or a dict (validated here; a
    config already returned by :func:`load_config` passes unchanged).
    """
    from turbo_rig.config import load_config
    return RotorModel(load_config(cfg))
