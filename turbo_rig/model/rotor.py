"""Rotor assembly: global M, C, G, K from shaft segments and disks, with DOF reduction.

Global DOFs: node i (0-based) owns 4i + (x, a, y, b). The rotor's generalised coordinates
q_r relate to them by ``q = T q_r``:

- flexible rotor: T = I, unless some DOFs carry no inertia at all; those are condensed
  statically (Guyan), which is exact for DOFs that carry no applied force. A massless DOF
  that carries a bearing force is refused with a clear message (no singular-matrix crash).
- reduced flexible rotor (``shaft.reduction``): :func:`craig_bampton_map`, the bearing and
  disk DOFs kept physical, the rest of the shaft in static constraint modes and its lowest
  fixed-interface modes (coordinates ``mode1``, ... of kind 'modal', in metres);
- rigid rotor (``shaft.rigid: true``): four coordinates (x_c, a, y_c, b) of the axis at the
  mass centre: x_i = x_c + (z_i - z_c) a, a_i = a (same in y, b). Its shaft inertia is the
  exact rigid-body one (consistent segment matrices) whatever ``shaft.mass_model`` says.

Matrices are in SI (kg, kg m^2, N/m, N s/m). Shaft damping is Rayleigh: C = alpha M + beta K.
"""
from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh

from turbo_rig.config.errors import ConfigError
from turbo_rig.model.elements import IA, IB, IX, IY, Disk, ShaftSegment

DOF_NAMES = ('x', 'a', 'y', 'b')


@dataclass
class RotorMatrices:
    """Assembled rotor: reduced matrices on q_r and the map T from q_r to global DOFs."""

    M: np.ndarray
    C: np.ndarray
    G: np.ndarray
    K: np.ndarray
    T: np.ndarray
    labels: list          # names of the reduced coordinates, e.g. 'x3', 'b1', 'x_c'
    kinds: list           # 'translation' or 'slope' per reduced coordinate
    z: np.ndarray         # node positions, m
    M_full: np.ndarray
    K_full: np.ndarray
    G_full: np.ndarray
    segments: list
    disks: list

    @property
    def n_full(self):
        """Number of global DOFs (4 per node)."""
        return self.T.shape[0]

    @property
    def nr(self):
        """Number of reduced rotor coordinates."""
        return self.T.shape[1]


def dof(node0, which):
    """Global index of DOF ``which`` ('x', 'a', 'y', 'b') of 0-based node ``node0``."""
    return 4 * node0 + DOF_NAMES.index(which)


def assemble(cfg):
    """Assemble the rotor of a validated config; return :class:`RotorMatrices`."""
    z = np.asarray(cfg['nodes'], dtype=float)
    n = len(z)
    nf = 4 * n
    shaft = cfg['shaft']
    # a rigid rotor takes the exact rigid-body inertia of its shaft: the consistent
    # (cubic shape function) matrices represent rigid motion exactly, the lumped ones put
    # the segment mass at its ends (diametral inertia m L^2/4 instead of m L^2/12)
    mass_model = 'consistent' if shaft['rigid'] else shaft['mass_model']
    M = np.zeros((nf, nf))
    K = np.zeros((nf, nf))
    G = np.zeros((nf, nf))
    segments = []
    for s in cfg['segments']:
        i = s['from'] - 1
        seg = ShaftSegment(z[i + 1] - z[i], s['diameter'], shaft['youngs_modulus'],
                           shaft['density'], s.get('inner_diameter', 0.0) or 0.0)
        segments.append(seg)
        idx = np.r_[4 * i:4 * i + 8]
        if not shaft['rigid']:
            K[np.ix_(idx, idx)] += seg.K()
        M[np.ix_(idx, idx)] += seg.M(mass_model)
        G[np.ix_(idx, idx)] += seg.G(mass_model)
    disks = []
    for d in cfg['disks']:
        disk = Disk(d['mass'], d['Jd'], d['Jp'], d['name'])
        disks.append(disk)
        idx = np.r_[4 * (d['node'] - 1):4 * d['node']]
        M[np.ix_(idx, idx)] += disk.M()
        G[np.ix_(idx, idx)] += disk.G()

    forced = set()   # global DOFs that carry applied forces (bearings, imbalance)
    for b in cfg['bearings']:
        forced.update((dof(b['node'] - 1, 'x'), dof(b['node'] - 1, 'y')))
    names = {d['name']: d for d in cfg['disks']}
    for imb in cfg['imbalance']:
        node0 = names[imb['disk']]['node'] - 1
        forced.update((dof(node0, 'x'), dof(node0, 'y')))

    reduction = shaft.get('reduction')
    if shaft['rigid']:
        if reduction is not None:
            raise ConfigError('shaft.reduction', 'a rigid rotor has no shaft modes to reduce',
                              'no reduction, or shaft.rigid: false')
        T, labels, kinds = _rigid_map(z, M)
    elif reduction is not None:
        boundary = set(forced)
        for d in cfg['disks']:      # the disks' tilts carry rotary inertia and gyroscopics
            node0 = d['node'] - 1
            boundary.update(dof(node0, w) for w in DOF_NAMES)
        T, labels, kinds = craig_bampton_map(z, M, K, boundary, reduction['modes'])
    else:
        T, labels, kinds = _flexible_map(z, M, K, forced)
    Mr = T.T @ M @ T
    Kr = T.T @ K @ T
    Gr = T.T @ G @ T
    Cr = shaft['rayleigh_alpha'] * Mr + shaft['rayleigh_beta'] * Kr
    _check_mass(Mr, labels)
    return RotorMatrices(Mr, Cr, Gr, Kr, T, labels, kinds, z, M, K, G, segments, disks)


def _rigid_map(z, M):
    """T for a rigid rotor: 4 coordinates of the axis at the mass centre."""
    n = len(z)
    mass_x = np.array([M[dof(i, 'x'), dof(i, 'x')] for i in range(n)])
    total = mass_x.sum()
    if total <= 0:
        raise ConfigError('disks', 'a rigid rotor needs mass (disks or shaft density)',
                          'total mass > 0 kg')
    zc = float((mass_x * z).sum() / total)
    T = np.zeros((4 * n, 4))
    for i in range(n):
        T[dof(i, 'x'), 0] = 1.0
        T[dof(i, 'x'), 1] = z[i] - zc
        T[dof(i, 'a'), 1] = 1.0
        T[dof(i, 'y'), 2] = 1.0
        T[dof(i, 'y'), 3] = z[i] - zc
        T[dof(i, 'b'), 3] = 1.0
    return T, ['x_c', 'a', 'y_c', 'b'], ['translation', 'slope', 'translation', 'slope']


def _dof_labels(nf):
    """Names ('x3', 'b1', ...) and kinds ('translation' or 'slope') of nf global DOFs."""
    return (['%s%d' % (DOF_NAMES[k % 4], k // 4 + 1) for k in range(nf)],
            ['translation' if DOF_NAMES[k % 4] in 'xy' else 'slope' for k in range(nf)])


def _massless(M, rows, cols):
    """The DOFs of ``rows`` whose row of M over ``cols`` is zero (no inertia, to 1e-14 of
    M's largest diagonal entry).
    """
    scale = max(np.abs(np.diag(M)).max(), 1e-300)
    cols = list(cols)
    return [k for k in rows if np.abs(M[k, cols]).max() <= 1e-14 * scale]


def _flexible_map(z, M, K, forced):
    """T = I, or a Guyan condensation of DOFs without inertia (never of forced DOFs)."""
    nf = 4 * len(z)
    labels, kinds = _dof_labels(nf)
    massless = _massless(M, range(nf), range(nf))
    if not massless:
        return np.eye(nf), labels, kinds
    for k in massless:
        if k in forced:
            raise ConfigError('nodes[%d]' % (k // 4), 'DOF %s of node %d carries a bearing or '
                              'imbalance force but has no mass' % (labels[k], k // 4 + 1),
                              'give the shaft a density > 0 or put a disk on that node')
    keep = [k for k in range(nf) if k not in massless]
    Kss = K[np.ix_(massless, massless)]
    Ksm = K[np.ix_(massless, keep)]
    try:
        cond = np.linalg.cond(Kss)
    except np.linalg.LinAlgError:
        cond = np.inf
    if not np.isfinite(cond) or cond > 1e12:
        raise ConfigError('shaft', 'massless DOFs %s cannot be condensed (their stiffness '
                          'is singular: a free massless end?)'
                          % ', '.join(labels[k] for k in massless),
                          'give the shaft a density > 0 or add masses to those nodes')
    T = np.zeros((nf, len(keep)))
    T[keep, np.arange(len(keep))] = 1.0
    T[np.ix_(massless, np.arange(len(keep)))] = -np.linalg.solve(Kss, Ksm)
    return T, [labels[k] for k in keep], [kinds[k] for k in keep]


def craig_bampton_map(z, M, K, boundary, n_modes):
    """T of a Craig-Bampton reduction: the ``boundary`` DOFs kept as coordinates, the other
    (interior) DOFs as the static constraint modes of the boundary plus the ``n_modes``
    lowest fixed-interface modes (boundary clamped), each scaled to a largest interior
    translation of 1 (its coordinate is then in metres, kind 'modal').

    Exact for static loads on the boundary DOFs; the interior's dynamics are kept up to the
    ``n_modes``-th fixed-interface frequency (a Ritz basis: the reduced frequencies lie
    above the full ones). Needs inertia on every interior DOF.
    """
    nf = 4 * len(z)
    labels, kinds = _dof_labels(nf)
    bset = sorted(boundary)
    iset = [k for k in range(nf) if k not in boundary]
    if not 0 <= n_modes <= len(iset):
        raise ConfigError('shaft.reduction.modes', '%d modes asked for, the shaft has %d '
                          'interior DOFs (not at a bearing or disk)' % (n_modes, len(iset)),
                          'an integer in [0, %d]' % len(iset))
    T = np.zeros((nf, len(bset) + n_modes))
    T[bset, np.arange(len(bset))] = 1.0
    if iset:
        massless = _massless(M, iset, iset)
        if massless:
            raise ConfigError('shaft.reduction', 'interior DOFs %s have no inertia'
                              % ', '.join(labels[k] for k in massless),
                              'shaft.density > 0, or no reduction')
        Mii, Kii = M[np.ix_(iset, iset)], K[np.ix_(iset, iset)]
        T[np.ix_(iset, np.arange(len(bset)))] = -np.linalg.solve(Kii, K[np.ix_(iset, bset)])
        if n_modes:
            _, phi = eigh(Kii, Mii, subset_by_index=[0, n_modes - 1])
            trans = np.array([kinds[k] == 'translation' for k in iset])
            phi = phi / np.abs(phi[trans]).max(axis=0)
            T[np.ix_(iset, len(bset) + np.arange(n_modes))] = phi
    return (T, [labels[k] for k in bset] + ['mode%d' % (j + 1) for j in range(n_modes)],
            [kinds[k] for k in bset] + ['modal'] * n_modes)


def _check_mass(Mr, labels):
    w = np.linalg.eigvalsh(0.5 * (Mr + Mr.T))
    if w.min() <= 1e-12 * max(w.max(), 1e-300):
        raise ConfigError('disks', 'the reduced mass matrix is singular (coordinates %s)'
                          % ', '.join(labels), 'positive inertia on every kept coordinate')


__all__ = ['RotorMatrices', 'assemble', 'craig_bampton_map', 'dof', 'IX', 'IA', 'IY', 'IB']
