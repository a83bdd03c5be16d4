"""Declarative schema of a rotor-bearing config (YAML, SI units) and its validator.

A schema node is one of:

- ``Num(lo, hi, lo_open, hi_open, default, unit)``: a finite real number in a range;
- ``Int(lo, hi, default)``; ``Str(choices, default)``; ``Bool(default)``;
- ``NumList(lo, hi, min_len)``: a list of finite numbers in a range;
- ``Obj({key: node}, required=(...))``: a mapping with exactly these keys (unknown keys are
  an error, missing required keys are an error);
- ``List(node, min_len)``: a list of items of one schema.

``validate(schema, data, path)`` returns a new plain structure (dicts/lists) with defaults
filled in, or raises :class:`~turbo_rig.config.errors.ConfigError` naming the dotted field
and the allowed range. Cross-field rules (node references, ring radii) live in
:mod:`turbo_rig.config.load`.
"""
import math
import re
import reprlib

from turbo_rig.config.errors import ConfigError

_MISSING = object()
_REPR = reprlib.Repr()
_REPR.maxstring, _REPR.maxother, _REPR.maxlevel = 60, 60, 3
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = 4


def show(value):
    """Short repr of a (possibly huge) value for an error message (at most ~80 chars)."""
    return _REPR.repr(value)


class Num:
    """A finite real number in ``[lo, hi]`` (bounds may be open or None)."""

    def __init__(self, lo=None, hi=None, lo_open=False, hi_open=False, default=_MISSING,
                 unit=''):
        self.lo, self.hi, self.lo_open, self.hi_open = lo, hi, lo_open, hi_open
        self.default, self.unit = default, unit

    def allowed(self):
        lo = '-inf' if self.lo is None else repr(self.lo)
        hi = 'inf' if self.hi is None else repr(self.hi)
        left = '(' if (self.lo_open or self.lo is None) else '['
        right = ')' if (self.hi_open or self.hi is None) else ']'
        unit = (' ' + self.unit) if self.unit else ''
        return 'a finite number in %s%s, %s%s%s' % (left, lo, hi, right, unit)

    def check(self, value, path):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(path, 'expected a number, got %s' % show(value), self.allowed())
        try:
            v = float(value)
        except OverflowError:           # an integer beyond 1.8e308
            raise ConfigError(path, 'value %s out of range' % show(value),
                              self.allowed()) from None
        if not math.isfinite(v):
            raise ConfigError(path, 'must be finite, got %s' % show(value), self.allowed())
        bad = ((self.lo is not None and (v < self.lo or (self.lo_open and v == self.lo)))
               or (self.hi is not None and (v > self.hi or (self.hi_open and v == self.hi))))
        if bad:
            raise ConfigError(path, 'value %s out of range' % show(value), self.allowed())
        return v


class Int(Num):
    """An integer in ``[lo, hi]``."""

    def allowed(self):
        return 'an integer in [%s, %s]' % (self.lo, 'inf' if self.hi is None else self.hi)

    def check(self, value, path):
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(path, 'expected an integer, got %s' % show(value), self.allowed())
        Num.check(self, value, path)
        return int(value)


class Str:
    """A string, optionally one of ``choices``."""

    def __init__(self, choices=None, default=_MISSING, pattern=None, rule=None):
        self.choices, self.default = choices, default
        self.pattern = re.compile(pattern) if pattern else None
        self.rule = rule

    def allowed(self):
        if self.choices:
            return 'one of %s' % ', '.join(repr(c) for c in self.choices)
        return self.rule or 'a string'

    def check(self, value, path):
        if not isinstance(value, str):
            raise ConfigError(path, 'expected a string, got %s' % show(value), self.allowed())
        if self.choices and value not in self.choices:
            raise ConfigError(path, 'unknown value %s' % show(value), self.allowed())
        if self.pattern and not self.pattern.fullmatch(value):
            raise ConfigError(path, 'invalid name %s' % show(value), self.allowed())
        return value


class Bool:
    """true or false."""

    def __init__(self, default=_MISSING):
        self.default = default

    def allowed(self):
        return 'true or false'

    def check(self, value, path):
        if not isinstance(value, bool):
            raise ConfigError(path, 'expected true/false, got %s' % show(value), self.allowed())
        return value


class NumList:
    """A list of finite numbers, each in ``[lo, hi]``."""

    def __init__(self, lo=None, hi=None, min_len=1, lo_open=False, default=_MISSING, unit='',
                 max_len=10000, scalar=False):
        self.item = Num(lo, hi, lo_open=lo_open, unit=unit)
        self.min_len, self.max_len, self.default = min_len, max_len, default
        self.scalar = scalar

    def allowed(self):
        return '%sa list of at least %d numbers, each %s' % (
            'one number or ' if self.scalar else '', self.min_len, self.item.allowed())

    def check(self, value, path):
        if self.scalar and isinstance(value, (int, float)) and not isinstance(value, bool):
            value = [value]            # a single value: the same at every speed
        if not isinstance(value, (list, tuple)):
            raise ConfigError(path, 'expected a list, got %s' % show(value), self.allowed())
        if not self.min_len <= len(value) <= self.max_len:
            raise ConfigError(path, 'needs %d to %d entries, got %d'
                              % (self.min_len, self.max_len, len(value)), self.allowed())
        return [self.item.check(v, '%s[%d]' % (path, i)) for i, v in enumerate(value)]


class Obj:
    """A mapping with a fixed set of keys."""

    def __init__(self, fields, required=(), default=_MISSING, doc=''):
        self.fields, self.required, self.default, self.doc = fields, tuple(required), \
            default, doc

    def allowed(self):
        return 'a mapping with keys %s' % ', '.join(sorted(self.fields))

    def check(self, value, path):
        if value is None and not self.required:
            value = {}
        if not isinstance(value, dict):
            raise ConfigError(path, 'expected a mapping, got %s' % show(value), self.allowed())
        for key in value:
            if key not in self.fields:
                raise ConfigError(_join(path, show(key) if not isinstance(key, str)
                                        else key[:60]), 'unknown key',
                                  'keys here are %s' % ', '.join(sorted(self.fields)))
        out = {}
        for key, node in self.fields.items():
            sub = _join(path, key)
            if key in value and (value[key] is not None or key in self.required):
                out[key] = node.check(value[key], sub)
            elif key in self.required:
                raise ConfigError(sub, 'missing required key', node.allowed())
            elif node.default is not _MISSING:
                d = node.default
                out[key] = node.check(d, sub) if (isinstance(node, Obj) and d is not None) else d
            else:
                out[key] = None
        return out


class List:
    """A list whose items all follow one schema."""

    def __init__(self, item, min_len=0, default=_MISSING, max_len=1000):
        self.item, self.min_len, self.max_len, self.default = item, min_len, max_len, default

    def allowed(self):
        return 'a list (at least %d entries) of %s' % (self.min_len, self.item.allowed())

    def check(self, value, path):
        if value is None:
            value = []
        if not isinstance(value, (list, tuple)):
            raise ConfigError(path, 'expected a list, got %s' % show(value), self.allowed())
        if not self.min_len <= len(value) <= self.max_len:
            raise ConfigError(path, 'needs %d to %d entries, got %d'
                              % (self.min_len, self.max_len, len(value)), self.allowed())
        return [self.item.check(v, '%s[%d]' % (path, i)) for i, v in enumerate(value)]


def _join(path, key):
    return key if not path else path + '.' + key


def validate(schema, data, path=''):
    """Validate ``data`` against ``schema``; return the normalised structure."""
    return schema.check(data, path)


# --------------------------------------------------------------------------------------
# The rotor-bearing config schema (SI units throughout)
# --------------------------------------------------------------------------------------
# Every number has a physically sensible range: wide enough for any automotive or lab
# rotor (micro turbines to truck turbochargers), narrow enough that the scaled model stays
# far from float overflow/underflow (a 1e-300 clearance or a 1e300 mass is refused here,
# not met as an OverflowError or a singular matrix later).
POS = dict(lo=0.0, lo_open=True)
#: integrators of the time responses (``solver.method``; the CLI and the rig offer the same)
SOLVER_METHODS = ('rodas5p', 'rodas4', 'bdf')
#: a name used in ROS topics (/rig/<bearing>/...) and file names: a ROS 2 name token
ROS_NAME = Str(default=None, pattern=r'(?=.{1,63}$)[A-Za-z](?:_?[A-Za-z0-9])*',
               rule='a ROS name token of 1-63 characters: a letter, then letters, digits '
               'and single underscores, not ending in _ (e.g. turbine_bearing)')
#: a name used in output file names (config and study ``name``): no path separators
FILE_NAME = Str(pattern=r'[A-Za-z0-9][A-Za-z0-9_.+-]{0,79}',
                rule='1-80 letters, digits and _ . + - not starting with . or - (the name '
                'is used in output file names)')
LENGTH = dict(lo=0.0, hi=1.0, lo_open=True, unit='m')
CLEARANCE = Num(lo=1e-7, hi=1e-2, unit='m')
MASS = Num(lo=0.0, hi=1e4, unit='kg')
INERTIA = Num(lo=0.0, hi=1e3, unit='kg m^2', default=0.0)
SPEED = Num(lo=0.0, hi=1e5, unit='rad/s')

FILM = Obj({
    'clearance': CLEARANCE,
    'length': Num(lo=1e-4, hi=1.0, unit='m'),
    'viscosity': Num(lo=1e-6, hi=1e6, unit='Pa s'),    # up to a rigid-film limit study
}, required=('clearance', 'length', 'viscosity'))

RING = Obj({
    'mass': Num(lo=1e-6, hi=100.0, unit='kg'),
    'inner_radius': Num(**LENGTH),
    'outer_radius': Num(**LENGTH),
    'polar_inertia': Num(lo=0.0, hi=10.0, lo_open=True, unit='kg m^2', default=None),
}, required=('mass', 'inner_radius', 'outer_radius'))


def _coefficients(unit, big):
    """A speed-tabulated bearing coefficient: one number (any speed) or a list."""
    return NumList(lo=-big, hi=big, min_len=1, unit=unit, scalar=True, max_len=1000)


LINEAR = Obj({
    'speeds': NumList(lo=0.0, hi=1e5, min_len=1, unit='rad/s', default=None, scalar=True,
                      max_len=1000),
    'kxx': _coefficients('N/m', 1e12), 'kxy': _coefficients('N/m', 1e12),
    'kyx': _coefficients('N/m', 1e12), 'kyy': _coefficients('N/m', 1e12),
    'cxx': _coefficients('N s/m', 1e9), 'cxy': _coefficients('N s/m', 1e9),
    'cyx': _coefficients('N s/m', 1e9), 'cyy': _coefficients('N s/m', 1e9),
}, required=('kxx', 'kxy', 'kyx', 'kyy', 'cxx', 'cxy', 'cyx', 'cyy'))

BEARING = Obj({
    'name': ROS_NAME,
    'node': Int(lo=1, hi=1000),
    'type': Str(choices=('floating_ring', 'plain', 'linear')),
    'journal_radius': Num(default=None, **LENGTH),
    'ring': Obj(RING.fields, RING.required, default=None),
    'inner_film': Obj(FILM.fields, FILM.required, default=None),
    'outer_film': Obj(FILM.fields, FILM.required, default=None),
    'film': Obj(FILM.fields, FILM.required, default=None),
    'feed_hole_area': Num(lo=0.0, hi=1e-2, unit='m^2', default=0.0),
    'linear': Obj(LINEAR.fields, LINEAR.required, default=None),
}, required=('node', 'type'))

DISK = Obj({
    'name': ROS_NAME,
    'node': Int(lo=1, hi=1000),
    'mass': MASS,
    'Jd': INERTIA,
    'Jp': INERTIA,
}, required=('node', 'mass'))

SEGMENT = Obj({
    'from': Int(lo=1, hi=1000), 'to': Int(lo=1, hi=1000),
    'diameter': Num(**LENGTH),
    'inner_diameter': Num(lo=0.0, hi=1.0, unit='m', default=0.0),
}, required=('from', 'to', 'diameter'))

IMBALANCE = Obj({
    'disk': Str(),
    'eccentricity_ratio': Num(lo=0.0, hi=10.0, default=None,
                              unit='(dimensionless, e / length scale)'),
    'eccentricity': Num(lo=0.0, hi=1.0, unit='m', default=None),
    'phase': Num(lo=-2 * math.pi, hi=2 * math.pi, unit='rad', default=0.0),
}, required=('disk',))

#: default oil: SAE 5W-30, typical values (not one product's datasheet): kinematic viscosity
#: 65 mm^2/s at 40 C and 11.0 mm^2/s at 100 C (SAE J300 grade 30: 9.3 to < 12.5 mm^2/s at
#: 100 C), HTHS viscosity 3.5 mPa s at 150 C (the ACEA A3/B4 minimum; SAE J300 grade 30:
#: >= 2.9), density 850 kg/m^3 at 15 C. Kinematic -> dynamic with
#: rho(T) = 850 (1 - 6.5e-4 (T - 288.15)) kg/m^3: 836.1 and 803.0 kg/m^3.
SAE_5W30 = {
    'name': 'SAE 5W-30 (typical)',
    'temperatures': [313.15, 373.15, 423.15],          # K (40, 100, 150 C)
    'viscosities': [0.054347, 0.0088330, 0.0035],       # Pa s
    'density': 820.0,                                   # kg/m^3 near 80-100 C
    'specific_heat': 2100.0,                            # J/(kg K) near 100 C
}

#: lumped thermal floating-ring-bearing model (``ring_speed.model: thermal``); the physics
#: and the defaults are documented in :mod:`turbo_rig.model.thermal_frb` and docs/thermal.md
THERMAL = Obj({
    'oil': Obj({
        'name': Str(default='SAE 5W-30 (typical)'),
        'supply_temperature': Num(lo=200.0, hi=600.0, unit='K', default=363.15),
        'density': Num(lo=100.0, hi=3000.0, unit='kg/m^3', default=820.0),
        'specific_heat': Num(lo=100.0, hi=1.0e4, unit='J/(kg K)', default=2100.0),
        'viscosity_law': Str(choices=('vogel', 'exponential'), default='vogel'),
        'temperatures': NumList(lo=150.0, hi=800.0, min_len=2, max_len=16, unit='K',
                                default=None),
        'viscosities': NumList(lo=0.0, lo_open=True, hi=100.0, min_len=2, max_len=16,
                               unit='Pa s', default=None),
        'kinematic_viscosities': NumList(lo=0.0, lo_open=True, hi=0.1, min_len=2, max_len=16,
                                         unit='m^2/s', default=None),
    }, default={}),
    'heat_partition': Obj({
        'inner_to_shaft': Num(lo=0.0, hi=1.0, default=0.2, unit='(fraction of inner loss)'),
        'inner_to_ring': Num(lo=0.0, hi=1.0, default=0.1, unit='(fraction of inner loss)'),
        'outer_to_housing': Num(lo=0.0, hi=1.0, default=0.2,
                                unit='(fraction of outer loss)'),
    }, default={}),
    'rise_fraction': Num(lo=0.0, hi=1.0, lo_open=True, default=0.5,
                         unit='(film temperature = inlet + fraction x oil temperature rise)'),
    'centrifugal_inner_feed': Bool(default=True),
    'max_temperature': Num(lo=250.0, hi=1000.0, unit='K', default=573.15),
    'thermal_growth': Obj({
        'enabled': Bool(default=False),
        'reference_temperature': Num(lo=150.0, hi=800.0, unit='K', default=293.15),
        'shaft_expansion': Num(lo=0.0, hi=1e-4, unit='1/K', default=1.2e-5),
        'ring_expansion': Num(lo=0.0, hi=1e-4, unit='1/K', default=1.9e-5),
        'housing_expansion': Num(lo=0.0, hi=1e-4, unit='1/K', default=1.1e-5),
        'shaft_temperature': Num(lo=150.0, hi=1000.0, unit='K', default=None),
        'housing_temperature': Num(lo=150.0, hi=1000.0, unit='K', default=None),
    }, default={}),
    'table': Obj({
        'speed_max': Num(lo=0.0, hi=1e5, lo_open=True, unit='rad/s', default=1.5e4),
        'n_speeds': Int(lo=3, hi=2000, default=121),
        'feed_pressures': NumList(lo=0.0, hi=1e8, min_len=1, unit='Pa', default=None),
    }, default={}),
})

SCHEMA = Obj({
    'name': Str(default='rotor', pattern=FILE_NAME.pattern.pattern, rule=FILE_NAME.rule),
    'description': Str(default=''),
    'gravity': Num(lo=0.0, hi=100.0, unit='m/s^2', default=9.81),
    'nodes': NumList(lo=-10.0, hi=10.0, min_len=1, max_len=200,
                     unit='m (axial position z)'),
    'shaft': Obj({
        'diameter': Num(default=None, **LENGTH),
        'youngs_modulus': Num(lo=1e6, hi=1e13, unit='Pa'),
        'density': Num(lo=0.0, hi=1e5, unit='kg/m^3'),
        'rigid': Bool(default=False),
        'mass_model': Str(choices=('lumped', 'consistent'), default='lumped'),
        'rayleigh_alpha': Num(lo=0.0, hi=1e6, unit='1/s', default=0.0),
        'rayleigh_beta': Num(lo=0.0, hi=1.0, unit='s', default=0.0),
        # Craig-Bampton reduction of the flexible shaft (turbo_rig.model.rotor): bearing
        # (x, y) and disk (x, y, a, b) DOFs kept, plus the `modes` lowest fixed-interface
        # modes; the modal coordinates' atol is multiplied by modal_atol_factor
        'reduction': Obj({
            'modes': Int(lo=0, hi=800),
            'modal_atol_factor': Num(lo=1.0, hi=1e8, default=1e4, unit='(dimensionless)'),
        }, required=('modes',), default=None),
    }, required=('youngs_modulus', 'density')),
    'segments': List(SEGMENT, default=None),
    'disks': List(DISK, default=[], max_len=100),
    'bearings': List(BEARING, default=[], max_len=100),
    'ring_speed': Obj({
        'model': Str(choices=('constant', 'isothermal', 'table', 'dynamic', 'thermal'),
                     default='isothermal'),
        'torque': Str(choices=('petroff', 'couette'), default='petroff'),   # isothermal
        'ratio': Num(lo=0.0, hi=1.0, default=None, unit='(dimensionless)'),
        'table_speed': NumList(lo=0.0, hi=1e5, min_len=2, unit='rad/s', default=None),
        'table_ratio': NumList(lo=0.0, hi=1.0, min_len=2, unit='(dimensionless)',
                               default=None),
        'thermal': Obj(THERMAL.fields, default=None),
    }, default={}),
    'imbalance': List(IMBALANCE, default=[], max_len=100),
    'operating': Obj({
        'speed': Num(lo=0.0, hi=1e5, unit='rad/s', default=0.0),
        'feed_pressure': Num(lo=0.0, hi=1e8, unit='Pa', default=0.0),
    }, default={}),
    'contact': Obj({
        'eccentricity_limit': Num(lo=0.5, hi=1.0, hi_open=True, default=0.98,
                                  unit='(dimensionless film eccentricity)'),
    }, default={}),
    'solver': Obj({
        'rtol': Num(lo=1e-13, hi=1e-1, default=1e-6, unit='(relative, scaled states)'),
        'atol': Num(lo=1e-15, hi=1.0, default=1e-8, unit='(absolute, scaled states)'),
        'method': Str(choices=SOLVER_METHODS, default='rodas5p'),
    }, default={}),
    'scales': Obj({
        'length': Num(lo=1e-8, hi=1.0, unit='m', default=None),
        'slope_length': Num(lo=1e-6, hi=10.0, unit='m', default=None),
    }, default={}),
}, required=('nodes', 'shaft'))
