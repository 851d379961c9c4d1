"""Namespaced graphs: two `hexapod run --namespace` on one ROS_DOMAIN_ID at the same time each
record their own robot, as a run in the root namespace does; and the names' rules."""
import os
from pathlib import Path
import subprocess
import sys

from hexapod_experiment.experiment import ConfigError, parse_experiment
from hexapod_bringup.graph import graph_commands, launch_nodes, params_file, ready_nodes
from hexapod_interface.topics import check_namespace, qualified, relative
from mcap.reader import make_reader
import pytest
import yaml

CLI = [sys.executable, '-m', 'hexapod_cli.cli', '-q']


def test_namespace_names():
    assert check_namespace('') == check_namespace('/') == ''
    assert check_namespace('robot1') == check_namespace('/robot1/') == '/robot1'
    assert check_namespace('lab/robot_2') == '/lab/robot_2'
    for bad in ('1robot', 'ro bot', 'a//b', 'a__b', 'a/-b', 'ä'):
        with pytest.raises(ValueError, match='not a ROS namespace'):
            check_namespace(bad)
    assert relative('/joint_states') == 'joint_states'
    assert qualified('/a', '/legs/lf/state') == '/a/legs/lf/state'
    assert qualified('', 'leg_lf') == '/leg_lf'


def test_the_namespace_reaches_every_node_description():
    exp = parse_experiment(dict(name='n', namespace='robot1'))
    assert exp.namespace == '/robot1' and exp.to_dict()['namespace'] == '/robot1'
    assert 'namespace' not in parse_experiment(dict(name='n')).to_dict()
    for name, argv in graph_commands(exp).items():
        assert '__ns:=/robot1' in argv and '/clock:=/robot1/clock' in argv, name
    assert all(n.startswith('/robot1/') for n in ready_nodes(exp))
    assert all(k.startswith('/robot1/') for k in params_file(exp))
    assert all(n['namespace'] == '/robot1' for n in launch_nodes(exp))
    with pytest.raises(ConfigError, match='namespace'):
        parse_experiment(dict(name='n', namespace='9lives'))


def _ticks(bag: Path):
    """Every message of the control topics, per topic, in a canonical order (the six legs'
    commands of a tick arrive in any order), as its serialized content."""
    out = {}
    with open(next(bag.glob('*.mcap')), 'rb') as f:
        for _, ch, m in make_reader(f).iter_messages():
            # without the CDR's trailing alignment bytes, which a serializer may or may not
            # write (one process per node and a composed one differ there only)
            out.setdefault(ch.topic, []).append((m.log_time, bytes(m.data).rstrip(b'\0')))
    return {t: sorted(v) for t, v in out.items()
            if t in ('/joint_states', '/joint_commands', '/tf', '/body/pose')
            or t.startswith('/legs/')}


@pytest.mark.ros
def test_two_namespaced_graphs_share_a_domain(tmp_path, ros_env):
    cfg = tmp_path / 'ns.yaml'
    # (a tick waits up to 10 s for its commands and the recorder, not 1 s: three graphs and
    # the other lane share 2 cores, and CI saw the recorder 1 s late once; this test is of the
    # namespaces; the timeouts' are test_outcome.py's and test_bridge_node.py's)
    cfg.write_text(yaml.safe_dump(dict(name='ns', scene='paper_blocks', duration=3.0,
                                       bridge=dict(lockstep_timeout=10.0))))
    # robot1 a process per node, robot2 composed in one (its namespace a global remapping)
    runs = {ns: subprocess.Popen([*CLI, 'run', str(cfg), '--bag', str(tmp_path / ns),
                                  '--namespace', ns, *extra], env=ros_env,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            for ns, extra in (('robot1', ()), ('robot2', ('--composed',)))}
    outs = {ns: p.communicate(timeout=240)[0] for ns, p in runs.items()}
    for ns, p in runs.items():
        assert p.returncode == 0, outs[ns]
    # both took the domain of ros_env's ROS_DOMAIN_ID (each holds its namespace's lock of it)
    root = subprocess.run([*CLI, 'run', str(cfg), '--bag', str(tmp_path / 'root'),
                           '--composed'],
                          env={k: v for k, v in os.environ.items() if k != 'ROS_DOMAIN_ID'},
                          capture_output=True, text=True, timeout=240)
    assert root.returncode == 0, root.stdout + root.stderr
    a, b, c = (_ticks(tmp_path / n) for n in ('robot1', 'robot2', 'root'))
    assert len(a['/joint_states']) == 61 and len(a['/tf']) == 61
    assert a == b == c          # lockstep: each namespaced run is the root run
    for ns in ('robot1', 'robot2'):
        meta = yaml.safe_load((tmp_path / ns / 'metadata.yaml').read_text())
        info = meta['rosbag2_bagfile_information']
        assert info['custom_data']['namespace'] == f'/{ns}'
        names = {t['topic_metadata']['name'] for t in info['topics_with_message_count']}
        assert '/joint_states' in names and not any(n.startswith(f'/{ns}') for n in names)
