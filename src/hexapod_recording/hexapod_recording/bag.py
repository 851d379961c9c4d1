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
import tempfile
import time
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

from hexapod_description.stamps import ns_of
from mcap.writer import CompressionType, Writer as McapWriter
from rosbags.interfaces import Nodetype
import yaml

from .mcap_scan import scan_mcap, ScanResult

PROJECT_MSG_PACKAGES = ('hexapod_msgs',)
BAG_METADATA_KEY = 'hexapod_experiment'
# PyYAML's safe loader on libyaml where PyYAML has it (its wheels do): a bag's metadata.yaml and
# config are read in a third of the time, into the same values
_SAFE_LOADER = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)


def load_yaml(text: str) -> Any:
    """yaml.safe_load of `text`, on libyaml when PyYAML has it."""
    return yaml.load(text, Loader=_SAFE_LOADER)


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
    """A function raw CDR -> stamp (ns) for types whose first field is a Header or a Time, or
    a sequence of such messages (tf2_msgs/TFMessage: its first transform's stamp, None when it
    is empty), read at a fixed offset, no deserialisation; None for other types."""
    fields = ts.fielddefs[msgtype][1]
    if not fields:
        return None
    kind, detail = fields[0][1]
    offset = 4                        # after the CDR encapsulation header
    if kind == Nodetype.SEQUENCE and detail[0][0] == Nodetype.NAME:
        element = ts.fielddefs[detail[0][1]][1]
        if not element or element[0][1][1] not in _STAMPED_FIRST:
            return None
        offset = 8                    # and the sequence's uint32 length
    elif detail not in _STAMPED_FIRST:
        return None

    def read(data: bytes) -> Optional[int]:
        little = data[1] == 1    # CDR encapsulation: 0x0001 little endian, 0x0000 big
        if offset == 8 and struct.unpack_from('<I' if little else '>I', data, 4)[0] == 0:
            return None
        sec, nsec = struct.unpack_from('<iI' if little else '>iI', data, offset)
        return ns_of(sec, nsec)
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
                                compression=CompressionType.ZSTD, enable_data_crcs=True)
        self._mcap.start(profile='ros2', library='hexapod_bringup')
        self.custom_data = dict(custom_data or {})
        # the wall clock the recording began at (UTC), as rosbag2's starting_time would be
        # without sim time; a recovered bag keeps its original's
        self.custom_data.setdefault('recorded_at', wall_clock_iso(time.time_ns()))
        if self.custom_data.get('config') and 'config_sha256' not in self.custom_data:
            # both copies of the config (this record and metadata.yaml) carry its digest, so
            # that a damaged copy is told from the intact one (recover)
            self.custom_data['config_sha256'] = config_digest(self.custom_data['config'])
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


SIM_TIME_BEFORE_NS = 10 ** 17      # 1973: log times before it are a run's sim time


def wall_clock_iso(ns: int) -> str:
    """'2026-12-18T18:20:01.123Z' of a wall clock time in ns."""
    import datetime
    t = datetime.datetime.fromtimestamp(ns // 1_000_000_000, datetime.timezone.utc)
    return t.strftime('%Y-%m-%dT%H:%M:%S') + f'.{ns % 1_000_000_000 // 1_000_000:03d}Z'


def time_base(start_ns: Optional[int]) -> str:
    """What a bag's log times are: 'sim' (a simulated run's time, from 0 at its start) or
    'wall' (a driver's clock: ns since the epoch)."""
    return 'sim' if (start_ns or 0) < SIM_TIME_BEFORE_NS else 'wall'


METADATA_NOTE = ('# starting_time and every log time are the run\'s sim time (ns from its '
                 'start: tools that read them as\n# dates show 1970); custom_data.recorded_at '
                 'is the wall clock (UTC) the recording began at\n')


def write_metadata(bag_dir: Path, file_name: str, topics: Sequence[_Topic],
                   start_ns: Optional[int], end_ns: Optional[int],
                   custom_data: Dict[str, str]) -> Path:
    """rosbag2 metadata.yaml, version 9. starting_time is the first log time, as rosbag2's
    (rosbags reads it as the earliest message's time, and end = start + duration): in a
    simulated run, sim time. So that no one takes it for a date, custom_data says time_base
    (time_base()) and recorded_at, and a comment above says it in words."""
    count = sum(t.count for t in topics)
    start = start_ns or 0
    custom_data = dict(custom_data or {}, time_base=time_base(start_ns))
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
    text = yaml.safe_dump({'rosbag2_bagfile_information': info}, default_flow_style=False,
                          sort_keys=False)
    tmp.write_text((METADATA_NOTE if time_base(start_ns) == 'sim' else '') + text)
    tmp.replace(path)
    return path


def config_digest(config: str) -> str:
    """The SHA-256 of an experiment config's text, stored beside it in a bag."""
    import hashlib
    return hashlib.sha256(config.encode()).hexdigest()


def _verified(custom: Optional[Mapping[str, str]]) -> bool:
    return bool(custom) and bool(custom.get('config')) and \
        custom.get('config_sha256') == config_digest(custom['config'])


def choose_custom_data(from_yaml: Optional[Mapping[str, str]],
                       from_mcap: Optional[Mapping[str, str]]) -> Tuple[Dict[str, str], str]:
    """The bag's custom data (its experiment config) out of its two copies, metadata.yaml's
    and the .mcap's metadata record, and a line saying which was used and why. A copy whose
    config matches its SHA-256 is intact; where both are and differ, the .mcap's wins (it is
    what was recorded; metadata.yaml is a text file anyone may edit, digest and all); where
    neither can be verified and they differ, metadata.yaml's is kept (a flipped byte there
    mostly stops it parsing) and that is said."""
    copies = [('metadata.yaml', dict(from_yaml or {})), ('the .mcap', dict(from_mcap or {}))]
    for name, custom in reversed(copies):
        if _verified(custom):
            other = [n for n, c in copies if n != name and c and c.get('config') !=
                     custom.get('config')]
            return custom, (f'config: from {name} (its SHA-256 holds)' + (
                f'; the copy in {other[0]} differs and was not used' if other else ''))
    present = [(n, c) for n, c in copies if c.get('config')]
    if not present:
        return next((c for _, c in copies if c), {}), 'config: none in either copy'
    if len(present) == 2 and present[0][1]['config'] != present[1][1]['config']:
        return present[0][1], ('config: the copies in metadata.yaml and the .mcap differ and '
                               'neither has a digest; kept metadata.yaml\'s (unverified)')
    return present[0][1], f'config: from {present[0][0]} (no digest to verify it)'


@dataclass
class Recovery:
    """What recover() did: the messages kept and dropped per topic, the damage found, and
    where the input was set aside (None: the bag was complete and nothing changed)."""

    bag: Path
    kept: Dict[str, int] = field(default_factory=dict)
    dropped: Dict[str, int] = field(default_factory=dict)
    dropped_times: Dict[str, Tuple[int, int]] = field(default_factory=dict)  # ns, when known
    damage: List[str] = field(default_factory=list)
    set_aside: List[Path] = field(default_factory=list)
    notes: List[str] = field(default_factory=list)     # where the config came from, ...

    @property
    def messages(self) -> int:
        return sum(self.kept.values())

    def summary(self) -> str:
        if not self.set_aside and not self.damage:
            return f'{self.bag}: complete ({self.messages} messages); nothing changed'
        lines = [f'{self.bag}: kept {self.messages} messages']
        if self.dropped:
            lines.append('dropped: ' + ', '.join(
                f'{t} {n}' + (' ({:.3f}-{:.3f} s)'.format(*(x * 1e-9 for x in
                                                          self.dropped_times[t]))
                              if t in self.dropped_times else '')
                for t, n in sorted(self.dropped.items())))
        else:
            lines.append('dropped: none known')
        lines += [f'damage: {d}' for d in self.damage]
        lines += self.notes
        lines += [f'original kept as {p}' for p in self.set_aside]
        return '\n'.join(lines)


def _free(path: Path, suffix: str) -> Path:
    """path + suffix, or + suffix-2, -3 ...: the first name that does not exist."""
    k = 1
    while True:
        p = path.with_name(path.name + suffix + (f'-{k}' if k > 1 else ''))
        if not p.exists():
            return p
        k += 1


def recover(bag_dir: Union[str, Path]) -> Recovery:
    """Rebuild a bag from the intact part of its .mcap (mcap_scan: every chunk's CRC checked,
    damage skipped): a complete file with a summary and metadata.yaml, and recovery.yaml
    saying what was kept and dropped. Nothing is destroyed: the original .mcap (and
    metadata.yaml, if any) are set aside under free names (.damaged, .damaged-2 ...); a bag
    that is complete is left as it is."""
    bag = Path(bag_dir)
    src = _mcap_file(bag)
    scan = scan_mcap(src)
    meta = bag / 'metadata.yaml'
    out = Recovery(bag)
    topic = {cid: ch.topic for cid, ch in scan.channels.items()}
    kept: Dict[int, int] = {}
    for m in scan.messages:
        kept[m.channel_id] = kept.get(m.channel_id, 0) + 1
    listed = _metadata(meta)
    problem = _metadata_problem(bag, listed, {src.name: scan}) if scan.complete else ''
    if scan.complete and not problem:
        out.kept = {topic.get(c, f'channel {c}'): n for c, n in kept.items()}
        return out
    out.damage = _damage(scan, problem)
    tmp_dir = Path(tempfile.mkdtemp(prefix=f'{bag.name}.recovering-', dir=bag.parent))
    tmp_dir.rmdir()                 # BagWriter creates it (and refuses an existing one)
    custom, note = choose_custom_data((listed or {}).get('custom_data'),
                                      scan.metadata.get(BAG_METADATA_KEY))
    out.notes.append(note)
    writer, written = _rewrite(scan, BagWriter(tmp_dir, custom_data=custom, ts=typestore()))
    _account(out, scan, topic, kept, written, _listed_counts(listed))
    _put_in_place(out, src, meta, tmp_dir, writer)
    report = dict(kept=out.kept, dropped=out.dropped,
                  dropped_times_s={t: [a * 1e-9, b * 1e-9] for t, (a, b) in
                                   out.dropped_times.items()},
                  damage=out.damage, original=[str(p) for p in out.set_aside])
    _free(bag / 'recovery', '.yaml').write_text(yaml.safe_dump(report, sort_keys=False))
    return out


def _damage(scan: ScanResult, metadata_problem: str) -> List[str]:
    """What is wrong with a bag, one line each: the .mcap's damage, its truncation, or (a
    complete .mcap) its metadata.yaml's problem."""
    out = [f'{d.what} at byte {d.offset}' + (
        ' ({:.3f}-{:.3f} s)'.format(d.start_ns * 1e-9, d.end_ns * 1e-9)
        if d.start_ns is not None and d.end_ns is not None else '') for d in scan.damage]
    if scan.truncated:
        out.append('file truncated (the writer did not finish it)')
    if scan.complete:
        out.append(f"metadata.yaml {metadata_problem or 'unreadable'}: rebuilt from the "
                   ".mcap's messages")
    return out


def _rewrite(scan: ScanResult, writer: BagWriter) -> Tuple[BagWriter, Dict[int, int]]:
    """Every intact message of a scan into `writer` (closed), in log time order; the
    messages written per channel (a channel of a type this project cannot describe is
    dropped)."""
    by_channel = {}
    for cid, ch in scan.channels.items():
        schema = scan.schemas.get(ch.schema_id)
        if schema is None:
            continue
        try:
            qos = load_yaml(ch.metadata.get('offered_qos_profiles', '') or '[]') or []
            by_channel[cid] = writer.add_topic(ch.topic, schema.name, qos).name
        except Exception:  # noqa: BLE001 - a type this project cannot describe: dropped
            continue
    written: Dict[int, int] = {}
    for m in sorted(scan.messages, key=lambda m: m.log_time):
        if m.channel_id in by_channel:
            writer.write(by_channel[m.channel_id], m.log_time, m.data, m.publish_time)
            written[m.channel_id] = written.get(m.channel_id, 0) + 1
    writer.close()
    return writer, written


def _account(out: Recovery, scan: ScanResult, topic: Dict[int, str], kept: Mapping[int, int],
             written: Mapping[int, int], listed_counts: Mapping[str, int]) -> None:
    """What was kept and dropped per topic, against what the bag held: the .mcap's summary,
    or without one (cut short) the counts of its metadata.yaml (`listed_counts`)."""
    if not scan.expected and listed_counts:
        by_topic = {n: cid for cid, n in topic.items()}
        for name, n in listed_counts.items():
            if name not in by_topic:              # a topic of which nothing survived
                by_topic[name] = cid = -1 - len(by_topic)
                topic[cid] = name
            scan.expected[by_topic[name]] = n
        out.notes.append('what was lost: from the counts of the set-aside metadata.yaml (the '
                         '.mcap has no summary)')
    for cid in set(kept) | set(scan.expected) | {c for d in scan.damage for c in d.lost}:
        name = topic.get(cid, f'channel {cid} (definition lost)')
        lost = [t for d in scan.damage for t in d.lost.get(cid, [])]
        n = (scan.expected[cid] - written.get(cid, 0)) if cid in scan.expected else \
            len(lost) + kept.get(cid, 0) - written.get(cid, 0)
        if n > 0:
            out.dropped[name] = n
            if lost:
                out.dropped_times[name] = (min(lost), max(lost))
        if written.get(cid):
            out.kept[name] = written[cid]


def _put_in_place(out: Recovery, src: Path, meta: Path, tmp_dir: Path,
                  writer: BagWriter) -> None:
    """The rebuilt .mcap and its metadata.yaml in the bag; the originals set aside."""
    out.set_aside.append(_free(src, '.damaged'))
    src.replace(out.set_aside[-1])
    if meta.exists():
        out.set_aside.append(_free(meta, '.damaged'))
        meta.replace(out.set_aside[-1])
    (tmp_dir / writer.path.name).replace(src)
    write_metadata(src.parent, src.name, list(writer.topics.values()), writer.start_ns,
                   writer.end_ns, writer.custom_data)
    (tmp_dir / 'metadata.yaml').unlink()
    tmp_dir.rmdir()


class BagError(ValueError):
    """A bag that cannot be read as it is; the message names the defect (one line)."""


def _mcap_file(bag: Path) -> Path:
    """The bag's .mcap file (FileNotFoundError naming what is there instead)."""
    found = sorted(bag.glob('*.mcap'))
    files = [p for p in found if p.is_file()]
    if not files:
        raise FileNotFoundError(f'no .mcap file in {bag}' + (
            f' ({found[0].name} is a directory)' if found else ''))
    return files[0]


def _metadata(meta: Path) -> Optional[Dict[str, Any]]:
    """metadata.yaml's rosbag2_bagfile_information, or None when missing or malformed."""
    try:
        info = load_yaml(meta.read_text())['rosbag2_bagfile_information']
        [Path(p).name for p in info['relative_file_paths']]
        return info if isinstance(info, dict) else None
    except Exception:  # noqa: BLE001 - any malformed YAML or structure
        return None


def _listed_counts(info: Optional[Mapping[str, Any]]) -> Dict[str, int]:
    try:
        return {t['topic_metadata']['name']: int(t['message_count'])
                for t in (info or {}).get('topics_with_message_count') or []}
    except (KeyError, TypeError, ValueError):
        return {}


def _metadata_problem(bag: Path, info: Optional[Mapping[str, Any]],
                      scans: Mapping[str, Any]) -> str:
    """What is wrong with metadata.yaml against the .mcap files it lists ('' : nothing):
    every listed file there, each topic's count the file's summary count, the experiment
    config the .mcap's own copy."""
    if info is None:
        return 'missing or not a rosbag2 metadata file'
    listed = [Path(p).name for p in info['relative_file_paths']]
    for name in listed:
        if not (bag / name).is_file():
            return f'lists {name}, which is missing'
    counts = _listed_counts(info)
    for name in listed:
        scan = scans.get(name)
        if scan is None or not scan.expected:
            continue
        actual: Dict[str, int] = {}
        for cid, n in scan.expected.items():
            ch = scan.channels.get(cid)
            if ch is not None:
                actual[ch.topic] = actual.get(ch.topic, 0) + n
        wrong = sorted(t for t in set(actual) | set(counts) if actual.get(t, 0) !=
                       counts.get(t, 0))
        if wrong:
            t = wrong[0]
            more = f' ({len(wrong)} topics differ)' if len(wrong) > 1 else ''
            return (f'counts {counts.get(t, 0)} messages on {t}, the .mcap holds '
                    f'{actual.get(t, 0)}{more}')
        mine = (info.get('custom_data') or {}).get('config')
        theirs = (scan.metadata.get(BAG_METADATA_KEY) or {}).get('config')
        if mine != theirs and (mine or theirs):
            return "holds another experiment config than the .mcap's own copy"
    return ''


def check_bag(bag_dir: Union[str, Path]) -> None:
    """Raise BagError naming the first defect of a bag (not a directory, no metadata.yaml, a
    metadata.yaml that does not parse, lists a missing file, counts other messages or holds
    another config than its .mcap, a damaged .mcap), with the hint to run `hexapod recover`;
    return if it reads."""
    bag = Path(bag_dir)
    hint = f'; try: hexapod recover {bag}'
    if not bag.is_dir():
        raise BagError(f'{bag}: not a bag directory (a rosbag2 directory with metadata.yaml '
                       'and an .mcap file)')
    files = [p for p in sorted(bag.glob('*.mcap')) if p.is_file()]
    meta = bag / 'metadata.yaml'
    if not meta.is_file():
        raise BagError(f'{bag}: no metadata.yaml' + (hint if files else
                                                     ' and no .mcap file: not a bag'))
    info = _metadata(meta)
    if info is None:
        raise BagError(f'{meta}: not a rosbag2 metadata file{hint}')
    scans = {}
    for name in [Path(p).name for p in info['relative_file_paths']]:
        if (bag / name).is_file():
            scans[name] = scan = scan_mcap(bag / name)
            if not scan.complete:
                raise BagError(f'{bag / name}: {scan.error}{hint}')
    problem = _metadata_problem(bag, info, scans)
    if problem:
        raise BagError(f'{meta}: {problem}{hint}')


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
        if not conns:               # rosbags reads no connections as every connection
            return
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
        stamp = read(m.data) if read else None
        yield m.topic, m.log_time if stamp is None else stamp


def bag_info(bag_dir: Union[str, Path]) -> Dict[str, Any]:
    """Topics, types, counts, duration and the experiment config of a bag."""
    from rosbags.rosbag2 import Reader
    with Reader(Path(bag_dir)) as reader:
        topics = {c.topic: dict(type=c.msgtype, count=c.msgcount) for c in reader.connections}
        meta = load_yaml((Path(bag_dir) / 'metadata.yaml').read_text())
        custom = meta['rosbag2_bagfile_information'].get('custom_data') or {}
        return dict(path=str(bag_dir), duration=reader.duration * 1e-9,
                    start=reader.start_time * 1e-9, message_count=reader.message_count,
                    topics=topics, custom_data=custom)


def require_topics(info: Dict[str, Any], bag: Any, topics: Sequence[str]) -> None:
    """ValueError naming the `topics` a bag (`info` from bag_info) lacks."""
    missing = [t for t in topics if t not in info['topics']]
    if missing:
        raise ValueError(f'{bag}: the bag lacks {", ".join(missing)}')


def decode_topics(bag_dir: Union[str, Path], topics: Sequence[str], ts: Any = None
                  ) -> Dict[str, List[Tuple[int, Any]]]:
    """Deserialised messages per topic: {topic: [(log_time ns, message), ...]}."""
    ts = ts or typestore()
    out: Dict[str, List[Tuple[int, Any]]] = {t: [] for t in topics}
    for m in read_messages(bag_dir, topics):
        out[m.topic].append((m.log_time, ts.deserialize_cdr(m.data, m.msgtype)))
    return out
