"""The parameters a rig node declares, read from its source without starting it.

Every node declares its parameters with ``declare(self, 'name', default, description, lo, hi,
choices=..., on_set=...)`` (:func:`turbo_rig.ros.common.declare`). :func:`declared_calls`
reads those calls from the node module's source: literals directly, a name (a module
constant such as ``MIN_POINTS``) or an expression such as ``('config',) + SOLVER_METHODS``
by evaluating it in the module's namespace (the module is imported only then). Used by
``turbo-rig rig`` to check a rig file before any node starts, and by
``scripts/param_tables.py`` for the tables in TOPICS.md.
"""
import ast
import importlib
import importlib.util

from turbo_rig.ros.node import NODES  # noqa: F401 (the nodes, in the tables' order)


def declared_calls(node):
    """{name: {'default', 'description', 'lo', 'hi', 'choices', 'live'}} of a rig node
    (``node`` in :data:`NODES`); a value that cannot be evaluated is None.
    """
    modname = 'turbo_rig.ros.%s_node' % node
    spec = importlib.util.find_spec(modname)
    with open(spec.origin, encoding='utf-8') as f:
        tree = ast.parse(f.read())
    module = []

    def value(expr):
        if expr is None:
            return None
        try:
            return ast.literal_eval(expr)
        except ValueError:
            pass
        try:
            if not module:
                module.append(importlib.import_module(modname))
            return eval(compile(ast.Expression(expr), spec.origin, 'eval'),   # noqa: S307
                        vars(module[0]))
        except Exception:           # computed from the node's state: not known statically
            return None

    out = {}
    for call in ast.walk(tree):
        if not (isinstance(call, ast.Call) and getattr(call.func, 'id', None) == 'declare'
                and len(call.args) > 3 and isinstance(call.args[1], ast.Constant)):
            continue
        a, kw = call.args, {k.arg: k.value for k in call.keywords}
        choices = value(kw.get('choices'))
        read_only = value(kw.get('read_only'))
        out[a[1].value] = {
            'default': value(a[2]), 'description': value(a[3]),
            'lo': value(a[4]) if len(a) > 4 else None,
            'hi': value(a[5]) if len(a) > 5 else None,
            'choices': tuple(choices) if choices else None,
            'live': 'on_set' in kw and not read_only}
    return out
