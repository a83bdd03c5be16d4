"""
Start and end speeds of the inner- and outer-film instabilities, with the film told apart.

Inputs are per-speed (or per-window) features of the two films' *relative* motions, in units
of each film's radial clearance (dimensionless eccentricity), so that the films compare on
equal terms:

* inner film: journal minus ring, ``(x_J - x_R, y_J - y_R) / C_i``;
* outer film: ring relative to the housing, ``(x_R, y_R) / C_o``.

These spectral rules are the check for run-ups and brute-force sweeps, where no solution
branch is at hand; the primary onsets are located bifurcations (the film from the critical
Floquet mode, :mod:`turbo_rig.analysis.floquet_onsets`).

Film of a component (rules applied in this order, :func:`assign_components`)
-------------------------------------------------------------------------------
1. Period-doubling family. An exact 0.5x line (within ``order_tol``) is the period doubling of
   the imbalance response. Its film: the relative motion carrying it ``dominance`` times
   larger, else the inner film (the paper's period doubling is an inner-film phenomenon).
   A 0.5x line that continues the period-2 orbit of the previous speed keeps that speed's
   film (``by='continuity'``: the orbit does not change film because the ratio crosses 1.5).
   The lines that the same instability makes go with it, whatever their own amplitude ratio:
   exact subharmonics m/8 (0.25x and 0.75x of period 4, m/8 of period 8) and 0.5 +- delta
   sideband pairs (``|q - 0.5| <= sideband_max``, both present, both weaker than the 0.5x
   line: a torus born from the period-2 orbit) with their difference tone delta.
   They are marked ``by='family'`` and decide no film's state: the 0.5x line does.
2. Combination tones. A line at ``|a + b*p|`` (integers |a| <= 1, 1 <= |b| <= 3, not
   q = p) of another line p (e.g. 1 - p, 2p, 1 - 2p: intermodulation with the imbalance
   response) is not a second instability: ``by='combination'``, p's film. The parent p is
   the line whose tones explain the most other lines (a fundamental explains its harmonics
   and intermodulation tones even where a tone is stronger than it in one film, as the
   2q and 1 - 2q tones of an outer whirl in the inner film), ties going to the stronger; a
   parent is at least ``min_parent`` (0.25) times as strong as its tone. The
   tolerance is ``max(combination_tol, 1 / n_revs)`` orders: two lines closer than the
   record's frequency resolution (1/N_revs orders for N_revs revolutions) cannot be told
   apart, so e.g. the 1 - 2q tone of a 32-revolution record is recognised up to 1/32 off.
3. Independent lines: the film whose relative motion carries the line ``dominance`` times
   larger (``by='amplitude'``). Within that factor the frequency decides (``'frequency'``):
   linear theory puts inner-film whirl near ``(1 + rho)/2`` and outer-film whirl near
   ``rho/2`` of shaft speed (rho = Omega_R/Omega_J). The linear ratio is also reported per
   interval as a check.

When a film is unstable (:class:`OnsetDetector`)
------------------------------------------------
* A film is unstable at a speed when its strongest independent line has amplitude >= ``on``
  (>= ``off`` once unstable: hysteresis), fractions of the clearance.
* Threshold against the numerical noise floor: the largest subsynchronous "line" of a settled
  period-1 record of the paper rotor (e = 0.2 both wheels, omega_bar 2, 300 + 128
  revolutions, BDF, both bearings) is NOISE_FLOOR_RTOL_1E7 = 2.4e-9 of the clearance at the
  shipped rtol 1e-7 and NOISE_FLOOR_RTOL_1E6 = 2.8e-8 at rtol 1e-6 (``python
  scripts/onset_noise_floor.py``; docs/onsets_sweep.md). ``on = 0.02`` is ~1e6 times that
  floor, so integrator noise never starts an interval; what can are physical transients
  that have not decayed, hence the settled test below. The threshold itself is a physical
  choice: a whirl below 2 % of the clearance is not an instability an engineer acts on, and
  ``off = 0.01`` gives hysteresis.
* Settled records. :func:`features_from_orbits` compares the amplitude of each film's motion
  (all of it, and its subsynchronous part) between the two halves of the record
  (``settled``, ``drift``). With ``require_settled`` a record marked unsettled is no evidence
  either way: it is skipped and listed (``OnsetResult.unsettled``), so a decaying transient
  just above ``on`` makes no interval.
* Intervals. An interval needs ``min_points`` consecutive unstable speeds (windows). One
  speed alone makes an interval only with ``confirm_by_motion`` and *all* of: its motion type
  confirms the line (period-k with k * order an integer, quasi-periodic or chaotic), the
  record is not unsettled, the amplitude is >= ``single_factor * on``, and the film is clear
  (the line is ``single_dominance`` times larger in that film's relative motion than in the
  other's) or the line is an exact 0.5x of a period-2k orbit (a period doubling, filed by
  the 0.5x rule). So the motion type alone never makes one, a borderline film decision of
  an ordinary line (amplitude ratio 1.5) neither, but a genuine narrow window (the 0.4-wide
  period-2 window at 90 deg phase difference, one speed of a 0.25 grid) is kept.
* An interval ends after more than ``max_gap`` consecutive stable speeds (live default 1:
  one dropped window does not split it; :func:`find_onsets` 0: a settled stable speed
  does); intervals of a film whose gap is within ``merge_within`` (speed units) are
  merged.
* Speeds are in any one unit (omega_bar or rad/s); whirl ratios are dimensionless orders.
  A run-down is fed in its own order: ``start`` is then the higher speed.

API for run-ups, sweeps and the live analyzer
---------------------------------------------
``det = OnsetDetector(on=0.02, off=0.01, min_points=3, skip_first=4)`` for live windows
(confirm over 3 windows, ignore the first 4 windows: the start-up transient);
``events = det.update(speed, features)`` per window or speed (features: :class:`SpeedFeatures`,
e.g. from :func:`features_from_orbits`) returns the :class:`OnsetEvent` confirmed now
(a start carries the *first* unstable speed of the run, ``confirmed_at`` the speed where it
became certain); ``det.finish()`` closes open intervals; ``det.result()`` is an
:class:`OnsetResult` with every interval per film (``to_dict()`` for JSON, ``rows()`` for
tables, ``lines()`` for one text line per interval). Several bearings:
:class:`BearingOnsets` (``update(bearing, speed, features)``, ``finish()``, ``lines()``,
``to_dict()``). A whole sweep at once: :func:`find_onsets`.
"""
from dataclasses import asdict, dataclass, field
from typing import List, Optional, Sequence

import numpy as np

from turbo_rig.jsonio import clean

FILMS = ('inner', 'outer')
#: motion types that may confirm a single unstable speed (with strong spectral evidence)
CONFIRMING_MOTIONS = ('period-k', 'quasi-periodic', 'chaotic')
#: settled test defaults: relative and absolute (fraction of clearance) change allowed
#: between the halves of a record (see :func:`half_drift`)
SETTLE_REL = 0.05
SETTLE_ABS = 2e-3
#: measured subsynchronous noise floor (fraction of clearance) of settled period-1 records
#: (module docstring)
NOISE_FLOOR_RTOL_1E7 = 2.4e-9
NOISE_FLOOR_RTOL_1E6 = 2.8e-8


@dataclass
class FilmPeak:
    """
    A subsynchronous component of one film.

    A subsynchronous component of one film's relative motion: order (frequency / shaft
    speed, dimensionless, signed: + forward whirl) and amplitude (fraction of the clearance).
    """

    order: float
    amplitude: float


@dataclass
class SpeedFeatures:
    """
    What the detector needs at one speed.

    speed : shaft speed (any consistent unit). inner, outer : lists of :class:`FilmPeak` of
    the inner-film and outer-film relative motions. sync_inner, sync_outer : 1x amplitudes
    (fractions of clearance, optional). ring_ratio : rho = Omega_R/Omega_J (optional).
    motion, k : motion type at this speed (optional, reported with the intervals).
    n_revs : record length in revolutions (0: unknown); 1/n_revs is its frequency resolution
    in orders. settled : amplitudes unchanged between the record's halves (None: unknown);
    drift : the largest change between the halves (fraction of clearance).
    """

    speed: float
    inner: List[FilmPeak] = field(default_factory=list)
    outer: List[FilmPeak] = field(default_factory=list)
    sync_inner: float = float('nan')
    sync_outer: float = float('nan')
    ring_ratio: float = float('nan')
    motion: str = ''
    k: int = 0
    n_revs: float = 0.0
    settled: Optional[bool] = None
    drift: float = float('nan')

    def copy(self):
        """A shallow copy with its own peak lists."""
        return SpeedFeatures(self.speed, list(self.inner), list(self.outer), self.sync_inner,
                             self.sync_outer, self.ring_ratio, self.motion, self.k,
                             self.n_revs, self.settled, self.drift)

    def to_dict(self):
        """JSON-able dict (non-finite floats as None)."""
        return clean(asdict(self))

    @classmethod
    def from_dict(cls, d):
        """Inverse of :meth:`to_dict` (keys missing in older files take their defaults)."""
        def num(key):
            v = d.get(key)
            return float('nan') if v is None else float(v)
        return cls(float(d['speed']), [FilmPeak(**p) for p in d.get('inner', [])],
                   [FilmPeak(**p) for p in d.get('outer', [])], num('sync_inner'),
                   num('sync_outer'), num('ring_ratio'), d.get('motion', '') or '',
                   int(d.get('k', 0) or 0), float(d.get('n_revs') or 0.0),
                   d.get('settled'), num('drift'))


@dataclass
class Component:
    """
    A subsynchronous component at one speed, assigned to a film.

    order : signed order; amp_inner, amp_outer : its amplitude in each relative motion
    (fractions of clearance); film : 'inner' or 'outer'; by : which rule decided
    ('amplitude', 'frequency', 'family', 'combination'); linear_ratio : linear-theory whirl
    ratio of that film (nan if rho unknown); period_doubling : |order| == 0.5 within the
    order tolerance; parent : order of the line this one belongs to (the 0.5x line of its
    family or the stronger line it is a combination tone of; nan if independent).
    """

    order: float
    amp_inner: float
    amp_outer: float
    film: str
    by: str
    linear_ratio: float
    period_doubling: bool
    parent: float = float('nan')

    @property
    def independent(self):
        """Tell whether this line is an instability of its own (not family or combination)."""
        return not np.isfinite(self.parent)

    @property
    def amplitude(self):
        """Amplitude in the assigned film's relative motion."""
        return self.amp_inner if self.film == 'inner' else self.amp_outer

    @property
    def film_ratio(self):
        """Amplitude in the assigned film over that in the other film (inf if 0 there)."""
        other = self.amp_outer if self.film == 'inner' else self.amp_inner
        return float('inf') if other <= 0 else self.amplitude / other


@dataclass
class OnsetEvent:
    """
    An instability start or end.

    film ('inner'|'outer'), kind ('start'|'end'), speed (first / last unstable speed),
    whirl_ratio (|order| of the component there, dimensionless), confirmed_at (speed at which
    the event became certain), component (:class:`Component` at ``speed``), open_end (an
    'end' given at the end of the run while the film is still unstable).
    """

    film: str
    kind: str
    speed: float
    whirl_ratio: float
    confirmed_at: float
    component: Optional[Component] = None
    open_end: bool = False


@dataclass
class Interval:
    """
    An instability interval of one film.

    start, end : first and last unstable speed in feeding order; before, after : the
    neighbouring stable speeds (nan at the ends of the sweep), so the true thresholds lie in
    [before, start] and [end, after]; start_ratio, end_ratio : whirl frequency ratios there;
    open_end : still unstable at the last speed; n_points : unstable speeds inside; motions :
    motion kinds seen; consistent_linear : onset ratio within ``linear_tol`` of the film's
    linear-theory ratio; period_doubling : onset at exactly 0.5x; evidence : 'points'
    (>= min_points unstable speeds) or 'single' (one speed, strong evidence: module
    docstring); peak_amplitude : largest amplitude of the film's line inside (fraction of
    clearance).
    """

    film: str
    start: float
    end: float
    before: float
    after: float
    start_ratio: float
    end_ratio: float
    open_end: bool
    n_points: int
    motions: list
    consistent_linear: Optional[bool]
    period_doubling: bool
    evidence: str = 'points'
    peak_amplitude: float = float('nan')

    @property
    def low(self):
        """Lower speed of the interval (whatever the sweep direction)."""
        return min(self.start, self.end)

    @property
    def high(self):
        """Higher speed of the interval."""
        return max(self.start, self.end)

    def to_dict(self):
        """JSON-able dict (non-finite floats as None)."""
        return clean(asdict(self))


def linear_whirl_ratio(film, rho):
    """Linear-theory whirl frequency / shaft speed at onset: (1+rho)/2 inner, rho/2 outer."""
    return (1.0 + rho) / 2.0 if film == 'inner' else rho / 2.0


def combination_of(q, parents, tol):
    """
    Return the first parent order p of which q is a combination frequency, or None.

    Combination: ``|q| = |a + b*|p||`` within tol, |a| <= 1, 1 <= |b| <= 3, not q = p.
    """
    for p in parents:
        for a in (-1, 0, 1):
            for b in (-3, -2, -1, 1, 2, 3):
                if a == 0 and abs(b) == 1:
                    continue
                if abs(abs(q) - abs(a + b * abs(p))) <= tol:
                    return p
    return None


def resolution_tolerance(n_revs, combination_tol=0.003):
    """Combination tolerance in orders: ``max(combination_tol, 1 / n_revs)`` (n_revs 0:
    unknown, combination_tol alone).
    """
    return max(float(combination_tol), 1.0 / n_revs if n_revs and n_revs > 0 else 0.0)


def _film_by_amplitude(ai, ao, dominance):
    if ai >= dominance * ao:
        return 'inner'
    if ao >= dominance * ai:
        return 'outer'
    return None


def _family(groups, pd, order_tol, ctol, sideband_max):
    """Indices of the groups that belong to the 0.5x line ``groups[pd]`` (module doc)."""
    strength = [max(g['inner'], g['outer']) for g in groups]
    qs = [abs(g['order']) for g in groups]
    fam = set()
    for i, q in enumerate(qs):
        if i == pd:
            continue
        m = round(8 * q)
        if 1 <= m <= 7 and m != 4 and abs(q - m / 8.0) <= order_tol:
            fam.add(i)                                # exact subharmonic of the cascade
    for i, q in enumerate(qs):
        if i == pd or i in fam or abs(q - 0.5) > sideband_max or strength[i] > strength[pd]:
            continue
        for j, r in enumerate(qs):
            if j not in (i, pd) and abs(q + r - 1.0) <= ctol and strength[j] <= strength[pd]:
                fam.update((i, j))                    # 0.5 +- delta pair
    deltas = [abs(qs[i] - 0.5) for i in fam if abs(qs[i] - 0.5) > order_tol]
    for i, q in enumerate(qs):
        if i != pd and i not in fam and any(abs(q - d) <= ctol for d in deltas):
            fam.add(i)                                # the difference tone delta
    return fam


def _combination_parents(groups, pd, fam, ctol, min_parent):
    """{group index: parent index} of the combination tones among the groups that are
    neither the 0.5x line nor its family. The parent is the line whose tones explain the
    most other lines (a fundamental q explains 2q, 1 - q, 1 - 2q, ... even when a tone is
    stronger than q in one film); ties go to the stronger line. A parent must be at least
    ``min_parent`` times as strong as a tone it explains.
    """
    strength = [max(g['inner'], g['outer']) for g in groups]
    qs = [abs(g['order']) for g in groups]
    rest = [i for i in range(len(groups)) if i != pd and i not in fam]

    def explains(i, j):
        return (strength[i] >= min_parent * strength[j]
                and combination_of(qs[j], [qs[i]], ctol) is not None)
    parent_of = {}
    if pd is not None:
        for j in rest:
            if explains(pd, j):
                parent_of[j] = pd
    remaining = [i for i in rest if i not in parent_of]
    while remaining:
        best = max(remaining, key=lambda i: (sum(explains(i, j) for j in remaining if j != i),
                                             strength[i]))
        remaining.remove(best)
        for j in [j for j in remaining if explains(best, j)]:
            parent_of[j] = best
            remaining.remove(j)
    return parent_of


def assign_components(feat, order_tol=0.005, dominance=1.5, combination_tol=0.003,
                      sideband_max=0.2, min_parent=0.25, pd_continues=None):
    """
    Assign subsynchronous components to the inner or outer film.

    Group the two films' peaks into components (same |order| within ``order_tol``), then
    apply the rules of the module docstring (period-doubling family, combination tones with
    the resolution-scaled tolerance, independent lines). pd_continues : film of a 0.5x line
    at the previous speed ('inner' / 'outer' / None): the period-2 orbit continues, so its
    0.5x line and family keep that film (``by='continuity'``). Returns a list of
    :class:`Component`, strongest first.
    """
    peaks = [('inner', p) for p in feat.inner] + [('outer', p) for p in feat.outer]
    peaks.sort(key=lambda fp: -fp[1].amplitude)
    groups = []
    for film, p in peaks:
        for g in groups:
            if abs(abs(g['order']) - abs(p.order)) <= order_tol:
                g[film] = max(g[film], p.amplitude)
                break
        else:
            groups.append({'order': p.order, 'inner': 0.0, 'outer': 0.0, film: p.amplitude})
    rho = feat.ring_ratio
    groups.sort(key=lambda g: -max(g['inner'], g['outer']))
    ctol = resolution_tolerance(getattr(feat, 'n_revs', 0.0), combination_tol)

    def lin(film):
        return linear_whirl_ratio(film, rho) if np.isfinite(rho) else float('nan')

    pds = [i for i, g in enumerate(groups) if abs(abs(g['order']) - 0.5) <= order_tol]
    pd = pds[0] if pds else None
    fam = _family(groups, pd, order_tol, ctol, sideband_max) if pd is not None else set()
    pd_film = None
    if pd is not None:
        g = groups[pd]
        if pd_continues in FILMS:
            pd_film, pd_by = pd_continues, 'continuity'
        else:
            pd_film = _film_by_amplitude(g['inner'], g['outer'], dominance)
            pd_by = 'amplitude' if pd_film else 'frequency'
            pd_film = pd_film or 'inner'
    parent_of = _combination_parents(groups, pd, fam, ctol, min_parent)
    out, films = [], {}
    for i, g in enumerate(groups):     # strongest first: a parent is decided before its tones
        ai, ao = g['inner'], g['outer']
        q = abs(g['order'])
        if i == pd:
            out.append(Component(g['order'], ai, ao, pd_film, pd_by, lin(pd_film), True))
            films[i] = pd_film
            continue
        if i in fam:
            out.append(Component(g['order'], ai, ao, pd_film, 'family', lin(pd_film),
                                 False, groups[pd]['order']))
            continue
        if i in parent_of:
            continue
        film, by = _film_by_amplitude(ai, ao, dominance), 'amplitude'
        if film is None and np.isfinite(rho):
            di = abs(q - linear_whirl_ratio('inner', rho))
            do = abs(q - linear_whirl_ratio('outer', rho))
            film, by = ('inner' if di <= do else 'outer'), 'frequency'
        elif film is None:
            film = 'inner' if ai >= ao else 'outer'
        out.append(Component(g['order'], ai, ao, film, by, lin(film), False))
        films[i] = film
    for i, par in parent_of.items():
        g = groups[i]
        film = films[par]
        out.append(Component(g['order'], g['inner'], g['outer'], film, 'combination',
                             lin(film), False, groups[par]['order']))
    order = {id(c): k for k, c in enumerate(out)}
    out.sort(key=lambda c: (-max(c.amp_inner, c.amp_outer), order[id(c)]))
    return out


def motion_confirms(motion, k, order, tol=0.02):
    """Tell whether a motion type confirms a line at ``order``: period-k with k*|order| an
    integer (within ``tol``; k = 0 unknown counts), quasi-periodic or chaotic.
    """
    if motion == 'period-k':
        return k <= 0 or abs(k * abs(order) - round(k * abs(order))) <= tol * max(k, 1)
    return motion in ('quasi-periodic', 'chaotic')


@dataclass
class OnsetResult:
    """
    Every instability interval per film of one sweep, run-up or bearing.

    inner, outer : lists of :class:`Interval` in feeding order; components : per-speed
    lists of :class:`Component`; unsettled : speeds whose records were unsettled (skipped,
    not used for any onset); skipped : speeds ignored as start-up transient.
    """

    inner: List[Interval]
    outer: List[Interval]
    components: list
    unsettled: list = field(default_factory=list)
    skipped: list = field(default_factory=list)

    def first(self, film):
        """First interval of ``film`` or None."""
        iv = getattr(self, film)
        return iv[0] if iv else None

    def intervals(self, film=None):
        """Every interval of ``film``, or of both films (inner first) when None."""
        return list(getattr(self, film)) if film else list(self.inner) + list(self.outer)

    def to_dict(self):
        """JSON-able: {'inner': [interval dicts], 'outer': [...], 'unsettled': [...],
        'skipped': [...]}.
        """
        return {'inner': [iv.to_dict() for iv in self.inner],
                'outer': [iv.to_dict() for iv in self.outer],
                'unsettled': clean(list(self.unsettled)), 'skipped': clean(list(self.skipped))}

    def rows(self, **extra):
        """One flat dict per interval (table row): film, index (1, 2, ... per film), the
        interval's fields, plus the ``extra`` columns (e.g. label, bearing) first.
        """
        out = []
        for film in FILMS:
            for n, iv in enumerate(getattr(self, film), 1):
                d = dict(extra)
                d.update({'film': film, 'index': n})
                d.update({k: v for k, v in iv.to_dict().items() if k != 'film'})
                d['motions'] = ' '.join(iv.motions)
                out.append(d)
        return out

    def lines(self, unit='omega_bar', scale=1.0, prefix=''):
        """One text line per interval (speeds times ``scale`` in ``unit``)."""
        return [prefix + format_interval(iv, unit, scale) for iv in self.intervals()]


def format_interval(iv, unit='omega_bar', scale=1.0):
    """One line for an interval: film, speeds, whirl ratios, evidence."""
    end = 'open (last speed %.4g)' % (iv.end * scale) if iv.open_end else '%.4g' % (
        iv.end * scale)
    bits = ['%s film unstable %s %.4g .. %s' % (iv.film, unit, iv.start * scale, end),
            'whirl ratio %.3f' % iv.start_ratio + (' .. %.3f' % iv.end_ratio
                                                   if abs(iv.end_ratio - iv.start_ratio) > 5e-4
                                                   else ''),
            '%d point%s' % (iv.n_points, '' if iv.n_points == 1 else 's')]
    if iv.period_doubling:
        bits.append('period doubling (0.5x)')
    if iv.evidence == 'single':
        bits.append('single speed, confirmed by %s' % '/'.join(iv.motions))
    if np.isfinite(iv.peak_amplitude):
        bits.append('peak %.3f of clearance' % iv.peak_amplitude)
    return ', '.join(bits)


class OnsetDetector:
    """
    Streaming onset detector with hysteresis, fed one speed (or live window) at a time.

    on, off : amplitude thresholds (fraction of clearance) to become / stay unstable
    (off <= on). rel_on : optional alternative, amplitude >= rel_on * that film's 1x amplitude.
    min_points, max_gap, merge_within : interval rules (module docstring). confirm_by_motion,
    single_factor, single_dominance : when one speed may make an interval. require_settled :
    skip records marked unsettled. skip_first : ignore the first updates (start-up
    transient of a live run). order_tol, dominance, combination_tol, sideband_max : see
    :func:`assign_components`. linear_tol : tolerance on the whirl ratio for the linear
    check. Live windows: keep ``confirm_by_motion`` and ``require_settled`` False (a
    run-up's windows drift by design) and confirm by ``min_points`` windows; a sweep of
    steady states (:func:`find_onsets`) turns both on.
    ``update(speed, features)`` returns the events confirmed by this point; ``finish()``
    closes open intervals; ``intervals`` holds the finished :class:`Interval` per film;
    ``result()`` the :class:`OnsetResult`.
    """

    def __init__(self, on=0.02, off=0.01, rel_on=None, min_points=2, max_gap=1,
                 order_tol=0.005, dominance=1.5, linear_tol=0.1, combination_tol=0.003,
                 confirm_by_motion=False, single_factor=2.0, single_dominance=2.0,
                 require_settled=False, skip_first=0, merge_within=0.0, sideband_max=0.2):
        if not (np.isfinite(on) and np.isfinite(off) and 0 < off <= on):
            raise ValueError('onset thresholds: need 0 < off <= on, got on=%r off=%r'
                             % (on, off))
        if int(min_points) < 1 or int(max_gap) < 0 or int(skip_first) < 0:
            raise ValueError('min_points >= 1, max_gap >= 0 and skip_first >= 0 needed')
        self.on, self.off, self.rel_on = on, off, rel_on
        self.min_points, self.max_gap = int(min_points), int(max_gap)
        self.order_tol, self.dominance, self.linear_tol = order_tol, dominance, linear_tol
        self.combination_tol, self.confirm_by_motion = combination_tol, confirm_by_motion
        self.single_factor, self.single_dominance = single_factor, single_dominance
        self.require_settled, self.skip_first = bool(require_settled), int(skip_first)
        self.merge_within, self.sideband_max = float(merge_within), sideband_max
        self.intervals = {f: [] for f in FILMS}
        self.components, self.unsettled, self.skipped = [], [], []
        self._st = {f: self._fresh() for f in FILMS}
        self._last_stable = {f: float('nan') for f in FILMS}
        self._last_speed = float('nan')
        self._n = 0

    @staticmethod
    def _fresh():
        return {'state': 'stable', 'run': [], 'gap': []}

    def assign(self, features, pd_continues=None):
        """:func:`assign_components` with this detector's options."""
        return assign_components(features, self.order_tol, self.dominance,
                                 self.combination_tol, self.sideband_max,
                                 pd_continues=pd_continues)

    def _pd_film(self):
        """Film whose run ended at the previous speed on a 0.5x line (else None)."""
        films = [f for f in FILMS if self._st[f]['run'] and not self._st[f]['gap']
                 and self._st[f]['run'][-1][0] == self._last_speed
                 and self._st[f]['run'][-1][1] is not None
                 and self._st[f]['run'][-1][1].period_doubling]
        return films[0] if len(films) == 1 else None

    def _active(self, film, comp, feat, unstable):
        if comp is None:
            return False
        a = comp.amplitude
        thr = self.off if unstable else self.on
        if a >= thr:
            return True
        sync = feat.sync_inner if film == 'inner' else feat.sync_outer
        if self.rel_on is not None and np.isfinite(sync) and sync > 0:
            rel = self.rel_on * (self.off / self.on if unstable else 1.0)
            return a >= rel * sync
        return False

    def _single_ok(self, comp, feat):
        """One speed is enough: motion confirms the line, settled, strong, and a clear film
        or an exact 0.5x line of a period-2k orbit (a period doubling is evidence of its own;
        its film is the period-doubling rule's).
        """
        pd = comp.period_doubling and feat.motion == 'period-k' and feat.k > 0 \
            and feat.k % 2 == 0
        return (self.confirm_by_motion and feat.settled is not False
                and motion_confirms(feat.motion, feat.k, comp.order)
                and comp.amplitude >= self.single_factor * self.on
                and (pd or comp.film_ratio >= self.single_dominance))

    def update(self, speed, features):
        """
        Feed one speed.

        ``features``: :class:`SpeedFeatures` (its ``speed`` is overridden by ``speed``). Returns a
        list of :class:`OnsetEvent` confirmed now.
        """
        features.speed = speed
        self._n += 1
        if self._n <= self.skip_first:
            self.skipped.append(speed)
            self.components.append([])
            return []
        if self.require_settled and features.settled is False:
            self.unsettled.append(speed)
            self.components.append([])
            return []
        comps = self.assign(features, self._pd_film())
        self.components.append(comps)
        events = []
        for film in FILMS:
            mine = [c for c in comps if c.film == film and c.independent]
            comp = max(mine, key=lambda c: c.amplitude) if mine else None
            st = self._st[film]
            unstable = st['state'] == 'unstable'
            point = (speed, comp, features.motion)
            if self._active(film, comp, features, unstable):
                st['gap'] = []            # a gap of <= max_gap stable points is bridged
                st['run'].append(point)
                if not unstable:
                    single = len(st['run']) == 1 and self._single_ok(comp, features)
                    if len(st['run']) >= self.min_points or single:
                        st['state'] = 'unstable'
                        st['evidence'] = 'points' if len(st['run']) >= self.min_points \
                            else 'single'
                        s0, c0, _ = st['run'][0]
                        events.append(OnsetEvent(film, 'start', s0, abs(c0.order), speed, c0))
            else:
                if unstable:
                    st['gap'].append(point)
                    if len(st['gap']) > self.max_gap:
                        events.append(self._close(film, open_end=False))
                else:
                    st['run'] = []
                    self._last_stable[film] = speed
        self._last_speed = speed
        return events

    def _close(self, film, open_end):
        st = self._st[film]
        run = st['run']
        s0, c0, _ = run[0]
        s1, c1, _ = run[-1]
        after = st['gap'][0][0] if st['gap'] else float('nan')
        lin = c0.linear_ratio
        ok = None if not np.isfinite(lin) else bool(abs(abs(c0.order) - lin) <= self.linear_tol)
        iv = Interval(
            film=film, start=s0, end=s1, before=self._last_stable[film], after=after,
            start_ratio=abs(c0.order), end_ratio=abs(c1.order), open_end=open_end,
            n_points=len(run), motions=sorted({m for _, _, m in run if m}),
            consistent_linear=ok, period_doubling=c0.period_doubling,
            evidence='points' if len(run) >= self.min_points else st.get('evidence', 'points'),
            peak_amplitude=float(max(c.amplitude for _, c, _ in run)))
        ivs = self.intervals[film]
        if ivs and self._mergeable(ivs[-1], iv):
            ivs[-1] = _merge(ivs[-1], iv)
        else:
            ivs.append(iv)
        confirmed = st['gap'][-1][0] if st['gap'] else self._last_speed
        self._st[film] = self._fresh()
        self._last_stable[film] = confirmed if st['gap'] else float('nan')
        return OnsetEvent(film, 'end', s1, abs(c1.order), confirmed, c1, open_end)

    def _mergeable(self, a, b):
        return self.merge_within > 0 and abs(b.start - a.end) <= self.merge_within

    def finish(self):
        """Close intervals still open at the end of the sweep; returns their end events."""
        events = []
        for film in FILMS:
            if self._st[film]['state'] == 'unstable':
                # points in a pending gap are stable at the end of the sweep
                events.append(self._close(film, open_end=not self._st[film]['gap']))
        return events

    def result(self):
        """The :class:`OnsetResult` so far (finished intervals only: call finish() first)."""
        return OnsetResult(list(self.intervals['inner']), list(self.intervals['outer']),
                           list(self.components), list(self.unsettled), list(self.skipped))


def _merge(a, b):
    """One interval from two of the same film, ``b`` after ``a`` in feeding order."""
    return Interval(a.film, a.start, b.end, a.before, b.after, a.start_ratio, b.end_ratio,
                    b.open_end, a.n_points + b.n_points, sorted(set(a.motions) | set(b.motions)),
                    a.consistent_linear, a.period_doubling,
                    'points' if 'points' in (a.evidence, b.evidence) else 'single',
                    float(np.nanmax([a.peak_amplitude, b.peak_amplitude])))


class BearingOnsets:
    """
    One :class:`OnsetDetector` per bearing, for a live run-up or a multi-bearing sweep.

    bearings : names; detector_kw : :class:`OnsetDetector` options shared by all.
    ``update(bearing, speed, features)`` -> events of that bearing; ``finish()`` ->
    [(bearing, event)]; ``results()`` -> {bearing: OnsetResult}; ``lines(unit, scale)``:
    one line per bearing, film and interval; ``to_dict()`` for JSON.
    """

    def __init__(self, bearings, **detector_kw):
        self.detectors = {b: OnsetDetector(**detector_kw) for b in bearings}

    def update(self, bearing, speed, features):
        """Feed one window of one bearing; returns the events confirmed now."""
        return self.detectors[bearing].update(speed, features)

    def finish(self):
        """Close every open interval; returns [(bearing, OnsetEvent)]."""
        return [(b, e) for b, d in self.detectors.items() for e in d.finish()]

    def results(self):
        """{bearing: OnsetResult}."""
        return {b: d.result() for b, d in self.detectors.items()}

    def lines(self, unit='rad/s', scale=1.0):
        """One text line per bearing, film and interval (no duplicates)."""
        return [line for b, r in self.results().items()
                for line in r.lines(unit, scale, prefix='%s: ' % b)]

    def to_dict(self):
        """JSON-able intervals of every bearing: {bearing: OnsetResult dict}."""
        return {b: r.to_dict() for b, r in self.results().items()}


def find_onsets(features: Sequence[SpeedFeatures], sort=True, confirm_by_motion=True,
                require_settled=True, max_gap=0, **kw):
    """
    Instability intervals of both films over a sweep (batch form of :class:`OnsetDetector`).

    features : per-speed :class:`SpeedFeatures`; sorted by speed when ``sort`` (a run-down
    must be passed with sort=False to keep its order). confirm_by_motion : one speed may make
    an interval with strong evidence (module docstring); require_settled : skip records
    marked unsettled (both True here: a sweep of steady states). max_gap : 0 here: a
    settled stable speed between two unstable ones is a fact, not a dropped window (the paper
    rotor at e = 0.2 is period-1 at omega_bar 3.5 between two period-2 windows, both ways).
    kw : other :class:`OnsetDetector` options.
    """
    feats = sorted(features, key=lambda f: f.speed) if sort else list(features)
    det = OnsetDetector(confirm_by_motion=confirm_by_motion, require_settled=require_settled,
                        max_gap=max_gap, **kw)
    for f in feats:
        det.update(f.speed, f)
    det.finish()
    return det.result()


def half_drift(z, n_half):
    """
    Largest change of a record's amplitude between its halves (same unit as z).

    z : (n,) complex motion; n_half : samples per half (the first and the last n_half
    samples are compared; whole revolutions each). The amplitude is the RMS about the
    record's mean.
    """
    z = np.asarray(z)
    z = z - z.mean()
    a = np.sqrt(np.mean(np.abs(z[:n_half]) ** 2))
    b = np.sqrt(np.mean(np.abs(z[-n_half:]) ** 2))
    return float(abs(a - b)), float(max(a, b))


def features_from_orbits(speed, omega, fs, journal_xy, ring_xy, c_inner, c_outer,
                         ring_ratio=float('nan'), motion='', k=0, n_peaks=3, window='hann',
                         remove=(1.0, 2.0), settle_rel=SETTLE_REL, settle_abs=SETTLE_ABS,
                         **peak_kw):
    """
    Build :class:`SpeedFeatures` from a steady record of one bearing.

    journal_xy, ring_xy : (n, 2) absolute positions (m) of journal and ring; c_inner,
    c_outer : radial clearances (m); omega : shaft speed (rad per unit time); fs : samples
    per unit time. The subsynchronous peaks of both relative motions (full spectra, after
    removing the orders ``remove``) are merged into one frequency list (peaks closer than
    two bins are one), and *each* film's amplitude is measured at *every* frequency of the
    list, so that the films compare at the same frequencies. The amplitude of frequency q is
    the semi-major axis of that component's ellipse, ``|c(+q)| + |c(-q)|`` (fraction of the
    clearance); its order carries the sign of the larger whirl part (+ forward).
    Settled test: for each film, the RMS of its whole motion and of its subsynchronous part
    (``remove`` orders taken out) in the first and second half of the record (whole
    revolutions) differ by at most ``max(settle_rel * amplitude, settle_abs)``; ``drift`` is
    the largest difference (fraction of clearance).
    """
    from turbo_rig.analysis.spectra import (orbit_1x, remove_orders, subsynchronous_peaks,
                                            tone)

    j = np.asarray(journal_xy, float)
    r = np.asarray(ring_xy, float)
    zi = ((j[:, 0] - r[:, 0]) + 1j * (j[:, 1] - r[:, 1])) / c_inner
    zo = (r[:, 0] + 1j * r[:, 1]) / c_outer
    phi = omega * np.arange(zi.size) / fs
    si = orbit_1x(zi.real - zi.real.mean(), zi.imag - zi.imag.mean(), phi)['semi_major']
    so = orbit_1x(zo.real - zo.real.mean(), zo.imag - zo.imag.mean(), phi)['semi_major']
    zi_r = remove_orders(zi, fs, omega, remove) if remove else zi - zi.mean()
    zo_r = remove_orders(zo, fs, omega, remove) if remove else zo - zo.mean()
    found = []
    for z in (zi_r, zo_r):
        found += subsynchronous_peaks(z, fs, omega, n_peaks, window=window, remove=(),
                                      **peak_kw)
    found.sort(key=lambda p: -p.amplitude)
    n_revs = zi.size * omega / (2.0 * np.pi * fs)
    bin_order = 1.0 / n_revs
    freqs = []
    for p in found:
        if all(abs(abs(p.order) - q) > 2.0 * bin_order for q in freqs):
            freqs.append(abs(p.order))
    lists = []
    for z in (zi_r, zo_r):
        out = []
        for q in freqs:
            f = q * omega / (2.0 * np.pi)
            cp, cm = abs(tone(z, fs, f, window, 'none')), abs(tone(z, fs, -f, window, 'none'))
            out.append(FilmPeak(q if cp >= cm else -q, cp + cm))
        lists.append(out)
    spr = 2.0 * np.pi * fs / omega
    n_half = int(np.floor(n_revs / 2.0)) * int(round(spr)) if abs(spr - round(spr)) < 1e-6 \
        else zi.size // 2
    settled, drift = None, float('nan')
    if n_half >= 8:
        settled, drift = True, 0.0
        for z in (zi, zo, zi_r, zo_r):
            d, a = half_drift(z, n_half)
            drift = max(drift, d)
            settled = bool(settled and d <= max(settle_rel * a, settle_abs))
    return SpeedFeatures(speed, lists[0], lists[1], si, so, ring_ratio, motion, k,
                         float(n_revs), settled, float(drift))
