"""Reading a rosbag2 (MCAP or sqlite3) for a replay: decoded messages in order, a tf tree, and
errors that name the bag, the topic and the message time.

Messages are pulled lazily in the bag's log-time order, so a long 640x480 recording is never in
memory at once; each topic's header stamps must not go backwards.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ateks.ros import messages as msg

#: Message types ``ateks replay`` reads, by the role a topic plays.
POSE_TYPES = ("geometry_msgs/msg/Pose2D", "geometry_msgs/msg/PoseStamped",
              "geometry_msgs/msg/PoseWithCovarianceStamped", "nav_msgs/msg/Odometry")  # fmt: skip
TF_TYPE = "tf2_msgs/msg/TFMessage"


class BagError(Exception):
    """A bag that cannot be replayed as it is; ``str()`` says where: bag, topic, message time."""

    def __init__(self, bag: Path, message: str, topic: str | None = None, stamp: int | None = None):
        self.bag, self.topic, self.stamp = bag, topic, stamp
        where = str(bag)
        if topic is not None:
            where += f": {topic}"
        if stamp is not None:
            where += f" at {stamp / 1e9:.3f} s (stamp {stamp} ns)"
        super().__init__(f"{where}: {message}")


@dataclass(frozen=True, slots=True)
class Message:
    topic: str
    type: str
    #: The header's stamp, else (Pose2D, tf) the time the bag logged it [ns].
    stamp: int
    logged: int
    data: object


class BagStream:
    """The decoded messages of some topics of one bag, in log-time order."""

    def __init__(self, path: Path, wanted: dict[str, tuple[str, ...]],
                 optional: dict[str, tuple[str, ...]] | None = None):  # fmt: skip
        """``wanted``: topic -> the message types accepted on it; a topic the bag lacks, or of
        another type, is a :class:`BagError`. ``optional`` topics are read where the bag has
        them with an accepted type."""
        from rosbags.highlevel import AnyReader

        self.path = Path(path)
        try:
            self._reader = AnyReader([self.path])
            self._reader.open()
        except Exception as exc:  # rosbags raises its own errors, and OSError, for broken files
            raise BagError(self.path, f"cannot open the bag: {type(exc).__name__}: {exc}") from exc
        by_topic = {c.topic: c for c in self._reader.connections}
        self.connections = []
        for topic, types in wanted.items():
            connection = by_topic.get(topic)
            if connection is None:
                known = ", ".join(sorted(by_topic)) or "none"
                raise BagError(self.path, f"the bag has no such topic (it has: {known}); name the "
                               "right one in a topic map (--topics, docs/ros2.md), or null for a "
                               "sonar the chair does not have", topic)  # fmt: skip
            if connection.msgtype not in types:
                raise BagError(self.path, f"is {connection.msgtype}, not {' or '.join(types)}", topic)
            self.connections.append(connection)
        self.connections += [by_topic[topic] for topic, types in (optional or {}).items()
                             if topic in by_topic and by_topic[topic].msgtype in types]  # fmt: skip
        self.start = self._reader.start_time
        self.end = self._reader.end_time

    def close(self) -> None:
        self._reader.close()

    def first(self, topic: str) -> Message | None:
        """The first message on ``topic`` (a separate pass: for a camera's info, the static tf)."""
        connections = [c for c in self.connections if c.topic == topic]
        return next(iter(self._read(connections)), None)

    def all(self, topic: str) -> list[Message]:
        return list(self._read([c for c in self.connections if c.topic == topic]))

    def __iter__(self):
        """A fresh pass over every wanted topic."""
        return iter(self._read(self.connections))

    def _read(self, connections) -> Iterable[Message]:
        if not connections:
            return
        try:
            raw = self._reader.messages(connections=connections)
            for connection, logged, data in raw:
                try:
                    message = self._reader.deserialize(data, connection.msgtype)
                except Exception as exc:
                    raise BagError(self.path, f"cannot decode a {connection.msgtype}: {exc}",
                                   connection.topic, logged) from exc  # fmt: skip
                header = getattr(message, "header", None)
                stamp = msg.stamp_ns(header) if header is not None else logged
                yield Message(connection.topic, connection.msgtype, stamp, logged, message)
        except BagError:
            raise
        except Exception as exc:  # a truncated chunk, a damaged database
            raise BagError(self.path, f"cannot read the bag: {type(exc).__name__}: {exc}") from exc


@dataclass
class Latest:
    """Per topic, the messages whose stamp has come and the newest of them; stamps must rise."""

    bag: Path
    pending: dict[str, deque[Message]] = field(default_factory=dict)
    latest: dict[str, Message] = field(default_factory=dict)
    _last_stamp: dict[str, int] = field(default_factory=dict)

    def add(self, message: Message) -> None:
        last = self._last_stamp.get(message.topic)
        if last is not None and message.stamp < last and message.type != TF_TYPE:
            raise BagError(self.bag, f"messages out of order: stamp {message.stamp} ns comes after "
                           f"{last} ns", message.topic, message.stamp)  # fmt: skip
        self._last_stamp[message.topic] = message.stamp
        self.pending.setdefault(message.topic, deque()).append(message)

    def advance(self, now: int) -> list[Message]:
        """Every pending message stamped at or before ``now``, in order; the latest per topic."""
        came = []
        for topic, queue in self.pending.items():
            while queue and queue[0].stamp <= now:
                message = queue.popleft()
                came.append(message)
                self.latest[topic] = message
        return came


class TfTree:
    """The newest transform of every frame to its parent (no interpolation: a replay ticks at the
    control rate, and the newest transform is what a chair's driver would act on)."""

    def __init__(self):
        self._parent: dict[str, tuple[str, np.ndarray, int]] = {}

    def add(self, tf_message) -> None:
        for stamped in tf_message.transforms:
            self._parent[stamped.child_frame_id] = (stamped.header.frame_id,
                                                     msg.transform_matrix(stamped.transform),
                                                     msg.stamp_ns(stamped.header))  # fmt: skip

    def lookup(self, target: str, source: str) -> tuple[np.ndarray, int] | None:
        """The transform from ``source`` to ``target`` (target <- source) and the newest stamp it
        is made of (a chain is as fresh as its newest link: a localiser's map -> odom may come
        at 1 Hz while odometry moves the chair at 50); None when the frames are not connected
        (only up the tree: ``target`` must be an ancestor of ``source``)."""
        matrix, frame, newest = np.eye(4), source, 0
        seen = set()
        while frame != target:
            if frame in seen or frame not in self._parent:
                return None
            seen.add(frame)
            parent, to_parent, stamp = self._parent[frame]
            matrix = to_parent @ matrix
            newest = max(newest, stamp)
            frame = parent
        return matrix, newest
