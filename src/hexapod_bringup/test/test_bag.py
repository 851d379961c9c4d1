"""Bag writing, crash recovery and reading without ROS processes."""
from pathlib import Path

from hexapod_bringup.bag import (BagWriter, bag_info, decode_topics, recover, scan_mcap,
                                 stamp_reader, typestore)
from mcap_ros2.reader import read_ros2_messages
import pytest
import yaml

TS = typestore()


def _joint_state(ts, k):
    JointState = ts.types['sensor_msgs/msg/JointState']
    Header = ts.types['std_msgs/msg/Header']
    Time = ts.types['builtin_interfaces/msg/Time']
    import numpy as np
    msg = JointState(header=Header(stamp=Time(sec=k // 20, nanosec=(k % 20) * 50_000_000),
                                   frame_id=''),
                     name=['lf_tc'], position=np.array([0.01 * k]), velocity=np.array([]),
                     effort=np.array([]))
    return bytes(ts.serialize_cdr(msg, 'sensor_msgs/msg/JointState'))


def _write(path: Path, n: int, close: bool = True) -> BagWriter:
    w = BagWriter(path, flush_period=0.0, custom_data={'config': 'name: t\n'}, ts=TS)
    w.add_topic('/joint_states', 'sensor_msgs/msg/JointState',
                [{'history': 'keep_last', 'depth': 10, 'reliability': 'reliable'}])
    read = stamp_reader(TS, 'sensor_msgs/msg/JointState')
    for k in range(n):
        data = _joint_state(TS, k)
        w.write('/joint_states', read(data), data)
        w.flush_if_due()
    if close:
        w.close()
    return w


def test_write_and_read_back(tmp_path):
    _write(tmp_path / 'b', 100)
    info = bag_info(tmp_path / 'b')
    assert info['message_count'] == 100 and info['duration'] == pytest.approx(4.95, abs=1e-6)
    assert info['custom_data']['config'] == 'name: t\n'
    msgs = decode_topics(tmp_path / 'b', ['/joint_states'], TS)['/joint_states']
    assert [round(m.position[0], 6) for _, m in msgs] == [round(0.01 * k, 6) for k in range(100)]
    n = sum(1 for _ in read_ros2_messages(str(tmp_path / 'b' / 'b_0.mcap')))
    assert n == 100
    meta = yaml.safe_load((tmp_path / 'b' / 'metadata.yaml').read_text())
    assert meta['rosbag2_bagfile_information']['version'] == 9


def test_a_writer_killed_mid_file_is_recovered(tmp_path):
    w = _write(tmp_path / 'k', 200, close=False)
    # a kill: the process is gone, the open file is cut mid-record
    w._file.flush()
    size = w.path.stat().st_size
    with open(w.path, 'r+b') as f:
        f.truncate(size - 7)
    assert not (tmp_path / 'k' / 'metadata.yaml').exists()
    scan = scan_mcap(w.path)
    assert not scan.complete and len(scan.messages) >= 190
    bag, n, what = recover(tmp_path / 'k')
    assert n == len(scan.messages) and what
    assert bag_info(bag)['message_count'] == n
    assert (bag / 'k_0.mcap.damaged').exists()


def test_existing_bag_is_never_overwritten(tmp_path):
    _write(tmp_path / 'x', 3)
    with pytest.raises(FileExistsError):
        BagWriter(tmp_path / 'x', ts=TS)


def test_stamp_reader_only_for_stamped_types():
    assert stamp_reader(TS, 'sensor_msgs/msg/JointState') is not None
    assert stamp_reader(TS, 'rosgraph_msgs/msg/Clock') is not None
    assert stamp_reader(TS, 'std_msgs/msg/String') is None
