"""The framing loop the two serial protocols share (Dynamixel Protocol 2.0 packets, the
sensor board's frames); no ROS.

A byte stream is cut into frames: find the sync bytes, wait until the header tells the
frame's length and the whole frame is in, check it (its CRC), hand it on decoded or drop it
(counted) and go on after it. A header whose length is impossible drops the sync bytes only:
the next sync found may start a good frame.
"""
from __future__ import annotations

from typing import Generic, List, Optional, TypeVar

T = TypeVar('T')


class FramedParser(Generic[T]):
    """Incremental parser: feed() bytes, get whole checked frames, decoded; `dropped` counts
    the frames refused (a bad CRC, an impossible length). A protocol sets `sync` and
    `header` (bytes needed to know the length) and defines length(), valid() and decode()."""

    sync: bytes = b''
    header: int = 0

    def __init__(self) -> None:
        self.buf = bytearray()
        self.dropped = 0

    def length(self, buf: bytearray) -> Optional[int]:
        """The whole frame's length from its header (buf starts with sync and holds at least
        `header` bytes); None when the header is impossible."""
        raise NotImplementedError

    def valid(self, raw: bytes) -> bool:
        """The frame's check (its CRC)."""
        raise NotImplementedError

    def decode(self, raw: bytes) -> T:
        raise NotImplementedError

    def feed(self, data: bytes) -> List[T]:
        self.buf += data
        out: List[T] = []
        while True:
            i = self.buf.find(self.sync)
            if i < 0:       # keep what could be the start of a sync split across reads
                del self.buf[:max(0, len(self.buf) - (len(self.sync) - 1))]
                return out
            del self.buf[:i]
            if len(self.buf) < self.header:
                return out
            n = self.length(self.buf)
            if n is None:
                self.dropped += 1
                del self.buf[:len(self.sync)]
                continue
            if len(self.buf) < n:
                return out
            raw = bytes(self.buf[:n])
            del self.buf[:n]
            if not self.valid(raw):
                self.dropped += 1
                continue
            out.append(self.decode(raw))
