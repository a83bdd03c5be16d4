"""Start a rig node with its stop signals caught from the first moment.

``python -m turbo_rig.ros.node NAME [--ros-args ...]`` (what ``turbo-rig rig`` runs), the
``turbo-rig-NAME`` console scripts and the ``lib/turbo_rig/NAME`` wrappers of ``ros2 run``
all come here: a stop signal during the imports is noted (:mod:`turbo_rig.ros.stop_signals`)
and ends the node cleanly once it starts, instead of killing it. NAME is one of
:data:`NODES`; ``python -m turbo_rig.ros.NAME_node`` still works, without that guard.
"""
import importlib
import sys

from turbo_rig.ros import stop_signals

#: node name -> its module, a fixed table: nothing named by input is imported
MODULES = {name: 'turbo_rig.ros.%s_node' % name
           for name in ('sweep', 'simulator', 'analyzer', 'recorder', 'player')}
NODES = tuple(MODULES)


def _main(name):
    stop_signals.catch_early()
    return importlib.import_module(MODULES[name]).main()


def simulator():
    """Console script ``turbo-rig-simulator``."""
    return _main('simulator')


def analyzer():
    """Console script ``turbo-rig-analyzer``."""
    return _main('analyzer')


def sweep():
    """Console script ``turbo-rig-sweep``."""
    return _main('sweep')


def recorder():
    """Console script ``turbo-rig-recorder``."""
    return _main('recorder')


def player():
    """Console script ``turbo-rig-player``."""
    return _main('player')


if __name__ == '__main__':
    if len(sys.argv) < 2 or sys.argv[1] not in NODES:
        print('usage: python -m turbo_rig.ros.node {%s} [--ros-args ...]' % ','.join(NODES),
              file=sys.stderr)
        sys.exit(2)
    name = sys.argv.pop(1)                 # rclpy reads the rest of sys.argv
    sys.exit(_main(name))
