"""The Fast DDS profiles every run and tool takes (hexapod_interface/config/
fastdds_profiles.xml, ros_interface.local_discovery): installed, the two timings they change,
loaded by Fast DDS without an error, in a run's children's environment unless the caller
chose a profile file of their own."""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

from hexapod_bringup.session import DomainLock
from hexapod_interface.ros_interface import FASTDDS_PROFILES, fastdds_profiles
from hexapod_interface.ros_interface import local_discovery
import pytest

NS = {'dds': 'http://www.eprosima.com'}


def _seconds(element) -> float:
    return float(element.find('dds:sec', NS).text) + \
        float(element.find('dds:nanosec', NS).text) * 1e-9


def test_the_profiles_announce_every_quarter_second_and_beat_every_fifth():
    path = fastdds_profiles()
    assert path and os.path.isfile(path)
    root = ET.parse(path).getroot()
    [participant] = root.findall('dds:profiles/dds:participant', NS)
    assert participant.get('is_default_profile') == 'true'
    announce = participant.find('dds:rtps/dds:builtin/dds:discovery_config/'
                                'dds:leaseAnnouncement', NS)
    assert _seconds(announce) == pytest.approx(0.25)
    [writer] = root.findall('dds:profiles/dds:data_writer', NS)
    assert writer.get('is_default_profile') == 'true'
    assert _seconds(writer.find('dds:times/dds:heartbeatPeriod', NS)) == pytest.approx(0.2)


def test_a_run_gives_its_children_the_profiles_unless_the_caller_chose(monkeypatch):
    monkeypatch.delenv(FASTDDS_PROFILES, raising=False)
    monkeypatch.delenv('ROS_AUTOMATIC_DISCOVERY_RANGE', raising=False)
    lock = DomainLock(use_env=False)
    try:
        env = lock.env()
        assert env[FASTDDS_PROFILES] == fastdds_profiles()
        assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
        mine = lock.env({FASTDDS_PROFILES: '/mine.xml',
                         'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET'})
        assert mine[FASTDDS_PROFILES] == '/mine.xml'
        assert mine['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'SUBNET'
    finally:
        lock.release()
    assert local_discovery({})[FASTDDS_PROFILES] == fastdds_profiles()


@pytest.mark.ros
def test_fast_dds_loads_them_without_an_error(tmp_path, ros_env):
    """A node on them logs no XML parser error (Fast DDS logs a bad profile file and goes on
    with its defaults), and a broken file does log one: the check can fail."""
    code = ('import rclpy; rclpy.init(); n = rclpy.create_node("profiles"); '
            'n.destroy_node(); rclpy.shutdown()')
    broken = tmp_path / 'broken.xml'
    broken.write_text('<dds><profiles>')
    said = {}
    for name, path in (('ours', fastdds_profiles()), ('broken', str(broken))):
        env = dict(ros_env, **{FASTDDS_PROFILES: path})
        out = subprocess.run([sys.executable, '-c', code], env=env, capture_output=True,
                             text=True, timeout=60)
        assert out.returncode == 0, out.stderr
        said[name] = out.stdout + out.stderr
    assert 'XMLPARSER' not in said['ours'], said['ours']
    assert 'XMLPARSER' in said['broken'], said['broken']
