"""Located onsets of the paper rotor: the full beam against the Craig-Bampton shaft.

Measurement behind docs/performance.md 2c and docs/model.md ("Reduced shaft"): runs
:func:`turbo_rig.analysis.located_onsets.locate_onsets` over omega_bar 5.5..7 (folds,
period doublings and Neimark-Sacker points of the synchronous and period-2 branches) on
``config/paper_turbocharger.yaml`` as it is and with ``shaft.reduction: {modes: K}``
(modal atol factor 1e4 and 1), and prints each onset, its difference to the full beam's
and the CPU time of each map.

Run: ``.venv/bin/python scripts/reduction_onsets.py [--modes 2] [--lo 5.5] [--hi 7.0]``
"""
import argparse
import copy
import os
import time

from turbo_rig.analysis.located_onsets import locate_onsets
from turbo_rig.config import load_config
from turbo_rig.model import build_model

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, '..', 'config', 'paper_turbocharger.yaml')


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--modes', type=int, default=2)
    ap.add_argument('--lo', type=float, default=5.5)
    ap.add_argument('--hi', type=float, default=7.0)
    a = ap.parse_args(argv)
    full = load_config(CONFIG)
    cases = [('full beam', full)]
    for factor in (1e4, 1.0):
        cfg = copy.deepcopy(full)
        cfg['shaft']['reduction'] = {'modes': a.modes, 'modal_atol_factor': factor}
        cases.append(('%d modes, modal atol x %g' % (a.modes, factor), load_config(cfg)))
    ref = None
    for name, cfg in cases:
        c0 = time.process_time()
        om = locate_onsets(build_model(cfg), a.lo, a.hi)
        cpu = time.process_time() - c0
        ons = [(o.kind, o.omega_bar) for o in om.onsets]
        print('%-28s %d onsets, %.1f s CPU%s' % (name, len(ons), cpu,
                                                 '; ' + om.message if om.message else ''))
        if ref is None:
            ref = ons
            for kind, ob in ons:
                print('    %-16s omega_bar %.6f' % (kind, ob))
        elif [k for k, _ in ons] == [k for k, _ in ref]:
            d = max(abs(ob - r) for (_, ob), (_, r) in zip(ons, ref))
            print('    the same onsets in the same order; largest |omega_bar - full| %.1e' % d)
        else:
            print('    onsets differ from the full beam: %s' % ons)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
