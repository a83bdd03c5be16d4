"""The ROS 2 package metadata is valid and every declared executable resolves."""
import ast
import importlib
import os
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_package_xml_is_format_3_ament_python_with_the_message_dependencies():
    root = ET.parse(os.path.join(ROOT, 'package.xml')).getroot()
    assert root.tag == 'package' and root.get('format') == '3'
    assert root.findtext('name') == 'turbo_rig'
    assert root.find('export/build_type').text == 'ament_python'
    deps = {e.text for e in root.iter('exec_depend')}
    for d in ('rclpy', 'std_msgs', 'geometry_msgs', 'sensor_msgs', 'diagnostic_msgs',
              'rosgraph_msgs', 'python3-numpy', 'python3-scipy', 'python3-yaml'):
        assert d in deps
    assert os.path.exists(os.path.join(ROOT, 'resource', 'turbo_rig'))


def _setup_literals():
    tree = ast.parse(open(os.path.join(ROOT, 'setup.py')).read())
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and getattr(node.targets[0], 'id', '') == 'NODES':
            return ast.literal_eval(node.value)
    raise AssertionError('NODES not found in setup.py')


def test_every_node_has_a_console_script_module_and_a_ros2_run_wrapper():
    for name in _setup_literals():
        mod = importlib.import_module('turbo_rig.ros.%s_node' % name)
        assert callable(mod.main)
        wrapper = os.path.join(ROOT, 'scripts', 'ros2', name)
        assert os.access(wrapper, os.X_OK)
        # through the launcher, which catches a stop signal during the imports
        assert 'from turbo_rig.ros.node import %s' % name in open(wrapper).read()
        launcher = importlib.import_module('turbo_rig.ros.node')
        assert name in launcher.NODES and callable(getattr(launcher, name))


def test_cli_entry_point():
    from turbo_rig.cli import build_parser
    names = build_parser()._subparsers._group_actions[0].choices
    assert {'info', 'campbell'} <= set(names)
