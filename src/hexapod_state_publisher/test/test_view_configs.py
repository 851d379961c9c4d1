"""The shipped RViz config and Foxglove layout name the interface's real topics and fields."""
import json
from pathlib import Path
import re

from hexapod_description.robot import LEGS
from hexapod_interface import topics
import yaml

CONFIG = Path(__file__).resolve().parents[1] / 'config'


def _rviz_topics(node, out):
    if isinstance(node, dict):
        t = node.get('Topic') or node.get('Description Topic')
        if isinstance(t, dict):
            out[t['Value']] = t['Durability Policy']
        for v in node.values():
            _rviz_topics(v, out)
    elif isinstance(node, list):
        for v in node:
            _rviz_topics(v, out)
    return out


def test_rviz_config_shows_the_model_the_frames_and_every_foot_force():
    cfg = yaml.safe_load((CONFIG / 'hexapod.rviz').read_text())
    named = _rviz_topics(cfg, {})
    table = topics.types()
    assert set(named) <= set(table), set(named) - set(table)
    for topic, durability in named.items():
        latched = topic in topics.latched()
        assert durability == ('Transient Local' if latched else 'Volatile'), topic
    assert {f'/feet/{leg}/wrench' for leg in LEGS} | {'/robot_description'} <= set(named)
    classes = [d['Class'] for d in cfg['Visualization Manager']['Displays']]
    assert 'rviz_default_plugins/TF' in classes and 'rviz_default_plugins/RobotModel' in classes
    assert cfg['Visualization Manager']['Global Options']['Fixed Frame'] == 'world'


def test_foxglove_layout_names_real_topics_and_fields():
    from hexapod_msgs.msg import LegState
    cfg = json.loads((CONFIG / 'foxglove_layout.json').read_text())
    panels = cfg['configById']
    table = topics.types()
    three_d = next(v for k, v in panels.items() if k.startswith('3D!'))
    assert set(three_d['topics']) <= set(table)
    assert {f'/feet/{leg}/wrench' for leg in LEGS} <= set(three_d['topics'])
    fields = LegState.get_fields_and_field_types()
    paths = [p['value'] for v in panels.values() for p in v.get('paths', [])]
    assert paths
    for p in paths:
        topic, _, field = re.match(r'(/[^.]+)\.(.*)', p).group(1, 0, 2)
        assert topic in table, p
        if table[topic] == 'hexapod_msgs/msg/LegState':
            assert field in fields, p
    # every panel the layout places is configured
    placed = re.findall(r'"([A-Za-z0-9]+![a-z0-9]+)"', json.dumps(cfg['layout']))
    assert sorted(placed) == sorted(panels)
