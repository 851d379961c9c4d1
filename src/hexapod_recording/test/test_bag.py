"""Bag writing, crash recovery and reading without ROS processes."""
from pathlib import Path

from hexapod_recording.bag import (BagWriter, bag_info, decode_topics, recover, scan_mcap,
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
    assert not scan.complete and scan.truncated and len(scan.messages) >= 190
    rec = recover(tmp_path / 'k')
    n = rec.messages
    assert n == len(scan.messages) and 'truncated' in rec.summary()
    bag = rec.bag
    assert bag_info(bag)['message_count'] == n
    assert (bag / 'k_0.mcap.damaged').exists()
    # the payloads are what was written (read back with another reader than recover's)
    got = [d for _, d in _raw(bag / 'k_0.mcap')]
    assert got == [_joint_state(TS, k) for k in range(n)]


def test_existing_bag_is_never_overwritten(tmp_path):
    _write(tmp_path / 'x', 3)
    with pytest.raises(FileExistsError):
        BagWriter(tmp_path / 'x', ts=TS)


def test_stamp_reader_only_for_stamped_types():
    assert stamp_reader(TS, 'sensor_msgs/msg/JointState') is not None
    assert stamp_reader(TS, 'rosgraph_msgs/msg/Clock') is not None
    assert stamp_reader(TS, 'std_msgs/msg/String') is None
    assert stamp_reader(TS, 'sensor_msgs/msg/JointState') is not None


def test_a_tf_message_is_stamped_by_its_first_transform():
    msgtype = 'tf2_msgs/msg/TFMessage'
    T = TS.types['geometry_msgs/msg/TransformStamped']
    H, Time = TS.types['std_msgs/msg/Header'], TS.types['builtin_interfaces/msg/Time']
    V, Q = TS.types['geometry_msgs/msg/Vector3'], TS.types['geometry_msgs/msg/Quaternion']
    Tr = TS.types['geometry_msgs/msg/Transform']

    def tf(*stamps):
        ts = [T(H(Time(s // 10**9, s % 10**9), 'world'), 'base_link',
                Tr(V(0.0, 0.0, 0.0), Q(0.0, 0.0, 0.0, 1.0))) for s in stamps]
        return bytes(TS.serialize_cdr(TS.types[msgtype](ts), msgtype))
    read = stamp_reader(TS, msgtype)
    assert read(tf(3_250_000_000, 7)) == 3_250_000_000
    assert read(tf()) is None                   # no transform: the caller's clock stamps it


def _raw(path: Path):
    """(log time, payload) of every message, read with the mcap library's indexed reader."""
    from mcap.reader import make_reader
    with open(path, 'rb') as f:
        return [(m.log_time, bytes(m.data)) for _, _, m in make_reader(f).iter_messages()]


def _flip(path: Path, pos: int) -> None:
    data = bytearray(path.read_bytes())
    data[pos] ^= 0xFF
    path.write_bytes(bytes(data))


def test_recover_checks_every_crc_keeps_what_is_intact_and_reports_the_rest(tmp_path):
    """One byte flipped at each of ~60 positions of a 200-message bag (a chunk per message):
    recover never fails, never returns an altered payload, keeps every intact message, says
    what it dropped per topic, and keeps the damaged original; `check_bag` refuses every
    flipped file, and the recovered bag opens with two other readers."""
    import shutil
    from hexapod_recording.bag import BagError, check_bag
    _write(tmp_path / 'good', 200)
    good = tmp_path / 'good' / 'good_0.mcap'
    written = {(0.05 * k, _joint_state(TS, k)) for k in range(200)}
    size = good.stat().st_size
    for pos in sorted(set(range(0, size, max(1, size // 60))) | {size - 1, size - 20}):
        bag = tmp_path / f'f{pos}'
        shutil.copytree(tmp_path / 'good', bag)
        f = bag / 'good_0.mcap'
        _flip(f, pos)
        flipped = f.read_bytes()
        with pytest.raises(BagError, match='hexapod recover'):
            check_bag(bag)
        rec = recover(bag)
        assert (bag / 'good_0.mcap.damaged').read_bytes() == flipped     # input kept
        assert (bag / 'metadata.yaml.damaged').is_file()
        kept = [(round(t * 1e-9, 6), d) for t, d in _raw(f)]
        assert len(kept) == sum(1 for _ in read_ros2_messages(str(f)))   # and it decodes
        assert {(round(t, 6), d) for t, d in kept} <= {(round(t, 6), d) for t, d in written}
        assert rec.messages == len(kept) >= 199, rec.summary()  # a chunk holds one message
        assert rec.messages + rec.dropped.get('/joint_states', 0) == 200, rec.summary()
        assert bag_info(bag)['message_count'] == len(kept)
        check_bag(bag)                                             # whole again
        shutil.rmtree(bag)


def test_recover_never_destroys_its_input(tmp_path):
    import os
    _write(tmp_path / 'b', 50)
    meta = (tmp_path / 'b' / 'metadata.yaml').read_text()
    # a complete bag: nothing changes
    before = sorted(p.name for p in (tmp_path / 'b').iterdir())
    rec = recover(tmp_path / 'b')
    assert 'nothing changed' in rec.summary() and not rec.set_aside
    assert sorted(p.name for p in (tmp_path / 'b').iterdir()) == before
    # a random file where the .mcap was, beside a valid metadata.yaml
    junk = os.urandom(5000)
    (tmp_path / 'b' / 'b_0.mcap').write_bytes(junk)
    rec = recover(tmp_path / 'b')
    assert rec.messages == 0 and any('not an MCAP' in d for d in rec.damage)
    assert (tmp_path / 'b' / 'b_0.mcap.damaged').read_bytes() == junk
    assert (tmp_path / 'b' / 'metadata.yaml.damaged').read_text() == meta
    # damaged again and recovered again: the first originals stay, the new ones go beside
    (tmp_path / 'b' / 'b_0.mcap').write_bytes(junk[::-1])
    recover(tmp_path / 'b')
    assert (tmp_path / 'b' / 'b_0.mcap.damaged').read_bytes() == junk
    assert (tmp_path / 'b' / 'b_0.mcap.damaged-2').read_bytes() == junk[::-1]
    assert (tmp_path / 'b' / 'recovery.yaml').is_file()
    assert (tmp_path / 'b' / 'recovery.yaml-2').is_file()


def test_a_bit_flipped_chunk_is_reported_with_its_topic_count_and_times(tmp_path):
    import struct
    _write(tmp_path / 'c', 200)
    f = tmp_path / 'c' / 'c_0.mcap'
    data = f.read_bytes()
    pos, chunks = 8, []                      # the records: opcode u8, length u64, content
    while data[pos] != 0x0F:                 # to DataEnd
        if data[pos] == 0x06:
            chunks.append(pos)
        pos += 9 + struct.unpack_from('<Q', data, pos + 1)[0]
    assert len(chunks) == 200
    _flip(f, chunks[7] + 9 + 44 + 20)        # a byte of the 8th chunk's compressed records
    rec = recover(tmp_path / 'c')
    assert rec.dropped == {'/joint_states': 1} and rec.messages == 199, rec.summary()
    assert '/joint_states 1 (0.350-0.350 s)' in rec.summary()
    assert 'chunk' in rec.summary() and '(0.350-0.350 s)' in rec.summary()


def test_a_file_cut_anywhere_keeps_every_chunk_before_the_cut(tmp_path):
    import shutil
    _write(tmp_path / 'good', 200)
    good = (tmp_path / 'good' / 'good_0.mcap').read_bytes()
    written = [_joint_state(TS, k) for k in range(200)]
    for cut in range(9, len(good), len(good) // 40):
        bag = tmp_path / f'c{cut}'
        shutil.copytree(tmp_path / 'good', bag)
        (bag / 'metadata.yaml').unlink()          # as a killed recorder leaves it
        (bag / 'good_0.mcap').write_bytes(good[:cut])
        rec = recover(bag)
        kept = [d for _, d in _raw(bag / 'good_0.mcap')]
        assert kept == written[:len(kept)]         # a prefix, unaltered
        assert len(kept) >= 200 * cut / len(good) - 6, (cut, len(kept))
        assert 'truncated' in rec.summary() or len(kept) == 200
        shutil.rmtree(bag)


def _meta(bag: Path) -> dict:
    return yaml.safe_load((bag / 'metadata.yaml').read_text())


def _edit_meta(bag: Path, edit) -> None:
    meta = _meta(bag)
    edit(meta['rosbag2_bagfile_information'])
    (bag / 'metadata.yaml').write_text(yaml.safe_dump(meta, sort_keys=False))


def _mcap_config_flip(bag: Path, old: bytes, new: bytes) -> None:
    f = bag / f'{bag.name}_0.mcap'
    data = f.read_bytes()
    assert data.count(old) == 1
    f.write_bytes(data.replace(old, new))


def _config_bag(path: Path) -> Path:
    w = BagWriter(path, flush_period=0.0, custom_data={'config': 'name: t\nlegs: {omega_n: '
                                                       '300.0}\n'}, ts=TS)
    w.add_topic('/joint_states', 'sensor_msgs/msg/JointState', [{}])
    for k in range(50):
        w.write('/joint_states', k * 50_000_000, _joint_state(TS, k))
    w.close()
    return path


def test_recover_takes_the_intact_copy_of_the_config_and_says_so(tmp_path):
    from hexapod_recording.bag import BagError, check_bag
    # a targeted flip in the .mcap's own copy (its metadata record): omega_n 300 -> 800
    bag = _config_bag(tmp_path / 'b')
    _mcap_config_flip(bag, b'omega_n: 300.0', b'omega_n: 800.0')
    with pytest.raises(BagError, match='hexapod recover'):       # the data section's CRC
        check_bag(bag)
    rec = recover(bag)
    assert 'omega_n: 300.0' in _meta(bag)['rosbag2_bagfile_information']['custom_data'][
        'config']
    assert 'from metadata.yaml (its SHA-256 holds)' in rec.summary()
    assert 'the .mcap differs' in rec.summary()
    check_bag(bag)                                     # whole again, with the right config
    # the other way round: metadata.yaml's copy altered, the .mcap's intact
    bag = _config_bag(tmp_path / 'c')
    _edit_meta(bag, lambda i: i['custom_data'].update(config='name: t\nlegs: {omega_n: 9}\n'))
    rec = recover(bag)
    assert 'omega_n: 300.0' in _meta(bag)['rosbag2_bagfile_information']['custom_data'][
        'config'] and 'from the .mcap' in rec.summary()


@pytest.mark.parametrize('damage', ['garbage', 'missing file', 'counts'])
def test_a_wrong_metadata_yaml_is_refused_and_rebuilt_from_the_mcap(tmp_path, damage):
    from hexapod_recording.bag import BagError, check_bag
    bag = _config_bag(tmp_path / 'b')
    if damage == 'garbage':
        (bag / 'metadata.yaml').write_text('rosbag2_bagfile_information: [1, 2\n')
    elif damage == 'missing file':
        _edit_meta(bag, lambda i: i.update(relative_file_paths=['other_0.mcap']))
    else:
        _edit_meta(bag, lambda i: i['topics_with_message_count'][0].update(
            message_count=999999))
    with pytest.raises(BagError, match='hexapod recover'):
        check_bag(bag)
    rec = recover(bag)
    assert 'nothing changed' not in rec.summary() and 'rebuilt from the .mcap' in rec.summary()
    check_bag(bag)
    assert bag_info(bag)['message_count'] == 50
    assert list(bag.glob('metadata.yaml.damaged*'))        # the wrong one is kept aside


@pytest.mark.parametrize('size', [0, 8])
def test_a_file_cut_to_nothing_says_what_was_lost_from_its_metadata(tmp_path, size):
    bag = _config_bag(tmp_path / 'b')
    f = bag / 'b_0.mcap'
    f.write_bytes(f.read_bytes()[:size])
    rec = recover(bag)
    assert rec.messages == 0 and rec.dropped == {'/joint_states': 50}, rec.summary()
    assert 'set-aside metadata.yaml' in rec.summary()
    assert 'omega_n: 300.0' in _meta(bag)['rosbag2_bagfile_information']['custom_data'][
        'config']


def test_a_file_cut_short_counts_its_loss_from_metadata_yaml(tmp_path):
    bag = _config_bag(tmp_path / 'b')
    f = bag / 'b_0.mcap'
    f.write_bytes(f.read_bytes()[:f.stat().st_size * 3 // 10])
    rec = recover(bag)
    assert rec.dropped.get('/joint_states', 0) == 50 - rec.messages > 0, rec.summary()


def test_an_mcap_that_is_a_directory_is_one_clear_error(tmp_path):
    bag = tmp_path / 'b'
    (bag / 'b_0.mcap').mkdir(parents=True)
    with pytest.raises(FileNotFoundError, match='is a directory'):
        recover(bag)


def test_reading_a_topic_the_bag_lacks_reads_nothing(tmp_path):
    from hexapod_recording.bag import read_messages
    bag = _config_bag(tmp_path / 'b')
    assert list(read_messages(bag, ['/no_such_topic'])) == []
    assert len(list(read_messages(bag, ['/joint_states']))) == 50


def test_a_hand_edited_metadata_yaml_loses_to_the_recorded_mcap(tmp_path):
    """Both copies verify (metadata.yaml's config edited, its SHA-256 recomputed) and differ:
    the .mcap is what was recorded; the summary says that one thing."""
    from hexapod_recording.bag import check_bag, config_digest
    bag = _config_bag(tmp_path / 'b')
    edited = 'name: t\nlegs: {omega_n: 9.0}\n'
    _edit_meta(bag, lambda i: i['custom_data'].update(config=edited,
                                                      config_sha256=config_digest(edited)))
    rec = recover(bag)
    assert 'omega_n: 300.0' in _meta(bag)['rosbag2_bagfile_information']['custom_data'][
        'config']
    assert 'config: from the .mcap (its SHA-256 holds)' in rec.summary()
    assert 'from metadata.yaml' not in rec.summary(), rec.summary()
    check_bag(bag)
