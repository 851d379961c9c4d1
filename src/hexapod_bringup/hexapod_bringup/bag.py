"""rosbag2 directories with MCAP storage: crash-safe writing, recovery, reading; no rclpy.

Writing uses the `mcap` library (ros2 profile, ros2msg schemas, CDR messages) with small
chunks flushed to the file every `flush_period` seconds, so that a recorder killed with
SIGKILL leaves every chunk older than that readable; `recover()` turns such a file back into
a complete bag (MCAP summary + metadata.yaml). metadata.yaml is rosbag2's version 9. Reading
uses rosbags (deserialisation with the project's types registered).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
import struct
import time
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

from mcap.exceptions import McapError
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer as McapWriter
from mcap.records import Channel, Message, Metadata, Schema
import yaml

PROJECT_MSG_PACKAGES = ('hexapod_msgs',)
BAG_METADATA_KEY = 'hexapod_experiment'


def typestore():
    """A rosbags typestore for ROS 2 Jazzy with the project's messages registered (from the
    installed .msg files)."""
    from rosbags.typesys import get_types_from_msg, get_typestore, Stores
    ts = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for pkg in PROJECT_MSG_PACKAGES:
        for path in sorted(_msg_dir(pkg).glob('*.msg')):
            types.update(get_types_from_msg(path.read_text(), f'{pkg}/msg/{path.stem}'))
    ts.register(types)
    return ts


def _msg_dir(pkg: str) -> Path:
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory(pkg)) / 'msg'


_STAMPED_FIRST = ('std_msgs/msg/Header', 'builtin_interfaces/msg/Time')


def stamp_reader(ts: Any, msgtype: str):
    """A function raw CDR -> stamp (ns) for types whose first field is a Header or a Time
    (read at a fixed offset, no deserialisation); None for other types."""
    fields = ts.fielddefs[msgtype][1]
    if not fields or fields[0][1][1] not in _STAMPED_FIRST:
        return None

    def read(data: bytes) -> int:
        little = data[1] == 1    # CDR encapsulation: 0x0001 little endian, 0x0000 big
        sec, nsec = struct.unpack_from('<iI' if little else '>iI', data, 4)
        return sec * 1_000_000_000 + nsec
    return read


_INFINITE = {'sec': 9223372036, 'nsec': 854775807}
QOS_DEFAULTS: Dict[str, Any] = {
    'history': 'keep_last', 'depth': 10, 'reliability': 'reliable', 'durability': 'volatile',
    'deadline': _INFINITE, 'lifespan': _INFINITE, 'liveliness': 'automatic',
    'liveliness_lease_duration': _INFINITE, 'avoid_ros_namespace_conventions': False}


def complete_qos(profiles: Sequence[Dict[str, Any]]) -> List[Dict[str, Any]]:
    """Offered QoS profiles with every key rosbag2 v9 readers expect (ROS defaults filled)."""
    return [{**QOS_DEFAULTS, **p} for p in profiles]


def qos_yaml(profiles: Sequence[Dict[str, Any]]) -> str:
    return yaml.safe_dump(list(profiles), default_flow_style=False, sort_keys=False).strip()


@dataclass
class _Topic:
    name: str
    msgtype: str
    qos: List[Dict[str, Any]]
    digest: str
    channel_id: int
    count: int = 0


class BagWriter:
    """Writes one rosbag2 bag directory (<dir>/<name>.mcap + metadata.yaml).

    Call add_topic() for each topic, write() raw CDR messages, flush_if_due() often and
    close() at the end. Until close(), the file is readable with recover().
    """

    def __init__(self, directory: Union[str, Path], flush_period: float = 0.5,
                 custom_data: Optional[Dict[str, str]] = None, ts: Any = None) -> None:
        self.dir = Path(directory)
        if self.dir.exists():
            raise FileExistsError(f'bag directory exists already: {self.dir}')
        self.dir.mkdir(parents=True)
        self.path = self.dir / f'{self.dir.name}_0.mcap'
        self._file = open(self.path, 'wb')
        self._mcap = McapWriter(self._file, chunk_size=256 * 1024,
                                compression=CompressionType.ZSTD)
        self._mcap.start(profile='ros2', library='hexapod_bringup')
        self.custom_data = dict(custom_data or {})
        if self.custom_data:
            self._mcap.add_metadata(BAG_METADATA_KEY, self.custom_data)
        self.ts = ts or typestore()
        self.topics: Dict[str, _Topic] = {}
        self._schemas: Dict[str, int] = {}
        self.flush_period = flush_period
        self._next_flush = time.monotonic() + flush_period
        self.start_ns: Optional[int] = None
        self.end_ns: Optional[int] = None
        self.closed = False

    def add_topic(self, name: str, msgtype: str, qos: Sequence[Dict[str, Any]] = ()) -> _Topic:
        if name in self.topics:
            return self.topics[name]
        if msgtype not in self._schemas:
            msgdef, _ = self.ts.generate_msgdef(msgtype, ros_version=2)
            self._schemas[msgtype] = self._mcap.register_schema(
                name=msgtype, encoding='ros2msg', data=msgdef.encode())
        digest = self.ts.hash_rihs01(msgtype)
        qos = complete_qos(qos)
        cid = self._mcap.register_channel(
            topic=name, message_encoding='cdr', schema_id=self._schemas[msgtype],
            metadata={'offered_qos_profiles': qos_yaml(qos), 'topic_type_hash': digest})
        topic = _Topic(name, msgtype, list(qos), digest, cid)
        self.topics[name] = topic
        return topic

    def write(self, topic: str, log_time: int, data: bytes, publish_time: int = 0) -> None:
        t = self.topics[topic]
        self._mcap.add_message(channel_id=t.channel_id, log_time=log_time, data=bytes(data),
                               publish_time=publish_time or log_time, sequence=t.count)
        t.count += 1
        self.start_ns = log_time if self.start_ns is None else min(self.start_ns, log_time)
        self.end_ns = log_time if self.end_ns is None else max(self.end_ns, log_time)

    def flush_if_due(self) -> None:
        now = time.monotonic()
        if now >= self._next_flush:
            self._next_flush = now + self.flush_period
            self._mcap.flush()

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())

    def close(self) -> None:
        if self.closed:
            return
        self._mcap.finish()
        self._file.close()
        write_metadata(self.dir, self.path.name, list(self.topics.values()), self.start_ns,
                       self.end_ns, self.custom_data)
        self.closed = True


def write_metadata(bag_dir: Path, file_name: str, topics: Sequence[_Topic],
                   start_ns: Optional[int], end_ns: Optional[int],
                   custom_data: Dict[str, str]) -> Path:
    """rosbag2 metadata.yaml, version 9."""
    count = sum(t.count for t in topics)
    start = start_ns or 0
    duration = (end_ns - start_ns) if start_ns is not None and end_ns is not None else 0
    info = {
        'version': 9,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': duration},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': count,
        'topics_with_message_count': [
            {'topic_metadata': {'name': t.name, 'type': t.msgtype,
                                'serialization_format': 'cdr',
                                'offered_qos_profiles': list(t.qos),
                                'type_description_hash': t.digest},
             'message_count': t.count} for t in topics],
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [file_name],
        'files': [{'path': file_name, 'starting_time': {'nanoseconds_since_epoch': start},
                   'duration': {'nanoseconds': duration}, 'message_count': count}],
        'custom_data': dict(custom_data) or None,
        'ros_distro': 'jazzy',
    }
    path = Path(bag_dir) / 'metadata.yaml'
    tmp = path.with_suffix('.yaml.tmp')
    tmp.write_text(yaml.safe_dump({'rosbag2_bagfile_information': info},
                                  default_flow_style=False, sort_keys=False))
    tmp.replace(path)
    return path


@dataclass
class ScanResult:
    schemas: Dict[int, Schema] = field(default_factory=dict)
    channels: Dict[int, Channel] = field(default_factory=dict)
    messages: List[Message] = field(default_factory=list)
    metadata: Dict[str, Dict[str, str]] = field(default_factory=dict)
    complete: bool = True
    error: str = ''


def scan_mcap(path: Union[str, Path]) -> ScanResult:
    """Read every record that is intact, in file order, tolerating a truncated end (a file
    whose writer was killed)."""
    res = ScanResult()
    with open(path, 'rb') as f:
        reader = StreamReader(f, skip_magic=False, emit_chunks=False)
        try:
            for rec in reader.records:
                if isinstance(rec, Schema):
                    res.schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    res.channels[rec.id] = rec
                elif isinstance(rec, Message):
                    res.messages.append(rec)
                elif isinstance(rec, Metadata):
                    res.metadata[rec.name] = dict(rec.metadata)
        except (McapError, EOFError, struct.error, ValueError) as e:
            res.complete = False
            res.error = f'{type(e).__name__}: {e}'
    return res


def recover(bag_dir: Union[str, Path]) -> Tuple[Path, int, str]:
    """Rebuild a bag whose recorder died: rewrite the intact messages of its .mcap into a
    complete file with a summary, write metadata.yaml, keep the damaged file as .mcap.damaged.

    Returns (bag dir, messages recovered, what was wrong).
    """
    bag = Path(bag_dir)
    files = sorted(bag.glob('*.mcap'))
    if not files:
        raise FileNotFoundError(f'no .mcap file in {bag}')
    src = files[0]
    scan = scan_mcap(src)
    damaged = src.with_suffix('.mcap.damaged')
    src.replace(damaged)
    ts = typestore()
    tmp_dir = bag.with_name(bag.name + '.recovering')
    writer = BagWriter(tmp_dir, custom_data=scan.metadata.get(BAG_METADATA_KEY), ts=ts)
    by_channel = {}
    for cid, ch in scan.channels.items():
        schema = scan.schemas.get(ch.schema_id)
        if schema is None:
            continue
        qos = yaml.safe_load(ch.metadata.get('offered_qos_profiles', '') or '[]') or []
        by_channel[cid] = writer.add_topic(ch.topic, schema.name, qos).name
    n = 0
    for m in scan.messages:
        if m.channel_id in by_channel:
            writer.write(by_channel[m.channel_id], m.log_time, m.data, m.publish_time)
            n += 1
    writer.close()
    new = tmp_dir / writer.path.name
    new.replace(src)
    write_metadata(bag, src.name, list(writer.topics.values()), writer.start_ns,
                   writer.end_ns, writer.custom_data)
    tmp_dir.joinpath('metadata.yaml').unlink()
    tmp_dir.rmdir()
    return bag, n, scan.error or 'file was complete'


@dataclass
class BagMessage:
    topic: str
    msgtype: str
    log_time: int
    data: bytes


def read_messages(bag_dir: Union[str, Path], topics: Optional[Sequence[str]] = None
                  ) -> Iterator[BagMessage]:
    """Raw messages of a bag in log-time order (rosbags reader)."""
    from rosbags.rosbag2 import Reader
    with Reader(Path(bag_dir)) as reader:
        conns = [c for c in reader.connections if topics is None or c.topic in topics]
        for conn, t, data in reader.messages(connections=conns):
            yield BagMessage(conn.topic, conn.msgtype, t, bytes(data))


def message_stamps(bag_dir: Union[str, Path]) -> Iterator[Tuple[str, int]]:
    """(topic, stamp ns) of every message of a bag: its header stamp where it has one (see
    stamp_reader), else its log time."""
    ts = typestore()
    readers: Dict[str, Any] = {}
    for m in read_messages(bag_dir):
        if m.msgtype not in readers:
            readers[m.msgtype] = stamp_reader(ts, m.msgtype)
        read = readers[m.msgtype]
        yield m.topic, read(m.data) if read else m.log_time


def bag_info(bag_dir: Union[str, Path]) -> Dict[str, Any]:
    """Topics, types, counts, duration and the experiment config of a bag."""
    from rosbags.rosbag2 import Reader
    with Reader(Path(bag_dir)) as reader:
        topics = {c.topic: dict(type=c.msgtype, count=c.msgcount) for c in reader.connections}
        meta = yaml.safe_load((Path(bag_dir) / 'metadata.yaml').read_text())
        custom = meta['rosbag2_bagfile_information'].get('custom_data') or {}
        return dict(path=str(bag_dir), duration=reader.duration * 1e-9,
                    start=reader.start_time * 1e-9, message_count=reader.message_count,
                    topics=topics, custom_data=custom)


def decode_topics(bag_dir: Union[str, Path], topics: Sequence[str], ts: Any = None
                  ) -> Dict[str, List[Tuple[int, Any]]]:
    """Deserialised messages per topic: {topic: [(log_time ns, message), ...]}."""
    ts = ts or typestore()
    out: Dict[str, List[Tuple[int, Any]]] = {t: [] for t in topics}
    for m in read_messages(bag_dir, topics):
        out[m.topic].append((m.log_time, ts.deserialize_cdr(m.data, m.msgtype)))
    return out
