"""One ROS 2 node over Zenoh, without a ROS installation: a client session and its graph tokens.

Every topic scenechat hears or speaks on goes through one of these, so that the node, each
subscription and each publisher is on the ROS graph (ros_graph.py's liveliness tokens, all
from this one session, as rmw_zenoh does) and gone from it on `close()`.

Key forms (`topic` without its leading and trailing `/` in both):
- rmw_zenoh: `<domain>/<topic>/<pkg>::msg::dds_::<Type>_/<RIHS01 hash>`. Subscribed with
  wildcards for the type and hash, so that a wrong type on the topic is named, not unheard;
  published with the 33-byte attachment rmw_zenoh's subscribers read (below).
- zenoh-bridge-ros2dds: `<topic>`, no attachment. Both forms are heard; answers go out in one.

The attachment, as rmw_zenoh (1.x, Jazzy and later) writes it with zenoh-ext's serializer: the
sequence number (int64, little-endian), the source timestamp (int64 ns since the epoch,
little-endian), then the 16-byte source GID as a zenoh-ext sequence (its length as a LEB128
varint, 16 = 0x10, then the bytes): 33 bytes.

The session is a client: it connects to the given endpoint, never listens, never scouts by
multicast or gossip.
"""

from __future__ import annotations

import contextlib
import json
import secrets
import struct
import time
from collections.abc import Callable
from typing import Any

from scenechat.grounding import ros_graph, ros_messages
from scenechat.grounding.errors import MiddlewareError
from scenechat.grounding.ros_graph import DEFAULT_QOS, NodeIdentity, Qos
from scenechat.grounding.ros_names import resolved_topic

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
"""Where rmw_zenoh's router (rmw_zenohd) listens by default."""
CONNECT_TIMEOUT_MS = 3_000
GID_BYTES = 16
"""RMW_GID_STORAGE_SIZE since ROS 2 Iron."""
RMW_ZENOH = "rmw_zenoh"
ROS2DDS = "ros2dds"

OnSample = Callable[[Any], None]  # a zenoh.Sample


def topic_path(topic: str) -> str:
    """A ROS 2 topic name as it appears inside key expressions: no leading or trailing `/`."""
    return topic.strip("/")


def rmw_zenoh_key(topic: str, *, domain_id: int, typename: str) -> str:
    """The key rmw_zenoh publishes `typename` messages of `topic` on."""
    return (
        f"{domain_id}/{topic_path(topic)}/{ros_messages.dds_type_name(typename)}/"
        f"{ros_messages.type_hash(typename)}"
    )


def bridge_key(topic: str) -> str:
    """The key zenoh-bridge-ros2dds routes `topic` on (without a bridge namespace)."""
    return topic_path(topic)


def rmw_attachment(sequence_number: int, *, source_timestamp_ns: int, gid: bytes) -> bytes:
    """rmw_zenoh's per-sample attachment (see the module's docstring)."""
    if len(gid) != GID_BYTES:
        raise ValueError(f"a source GID has {GID_BYTES} bytes, got {len(gid)}")
    return struct.pack("<qq", sequence_number, source_timestamp_ns) + bytes([GID_BYTES]) + gid


def client_config(endpoint: str) -> dict[str, object]:
    """A Zenoh configuration that connects to `endpoint` only: no listener, no scouting."""
    return {
        "mode": "client",
        "connect": {"endpoints": [endpoint], "timeout_ms": CONNECT_TIMEOUT_MS},
        "listen": {"endpoints": []},
        "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}},
    }


def open_session(endpoint: str) -> Any:  # zenoh.Session
    """A Zenoh client session to `endpoint`; one MiddlewareError when nothing answers there."""
    ros_messages.require_ros()
    import zenoh  # noqa: PLC0415 - the optional extra

    try:
        config = zenoh.Config.from_json5(json.dumps(client_config(endpoint)))
        return zenoh.open(config)
    except zenoh.ZError as error:
        detail = (str(error).splitlines() or ["no answer"])[0].split(" at /")[0][:160]
        raise MiddlewareError(
            f"cannot reach a Zenoh router at {endpoint} ({detail}); start one there (with ROS 2:"
            " `ros2 run rmw_zenoh_cpp rmw_zenohd`), or give its address with --zenoh-connect"
        ) from None


class ZenohPublisher:
    """Messages of one type on one topic, in one key form."""

    def __init__(self, publisher: Any, *, typename: str, form: str) -> None:
        self.typename = typename
        self.form = form
        self._publisher = publisher
        self._gid = secrets.token_bytes(GID_BYTES)
        self._sequence = 0

    def publish(self, message: object) -> None:
        payload = ros_messages.encode(message, self.typename)
        self._sequence += 1
        attachment = None
        if self.form == RMW_ZENOH:
            attachment = rmw_attachment(
                self._sequence, source_timestamp_ns=time.time_ns(), gid=self._gid
            )
        self._publisher.put(payload, attachment=attachment)


class ZenohNode:
    """A client session to a router, and the node's tokens on the ROS graph."""

    def __init__(
        self,
        endpoint: str = DEFAULT_ENDPOINT,
        *,
        domain_id: int = 0,
        name: str = "scenechat",
        namespace: str = "/",
    ) -> None:
        self.endpoint = endpoint
        self.domain_id = domain_id
        self.namespace = namespace
        self.description = f"{endpoint} (domain {domain_id})"
        self.session = open_session(endpoint)
        self._undeclare: list[Callable[[], object]] = []
        self._entities = 0
        try:
            self.identity = NodeIdentity(
                session_id=str(self.session.info.zid()),
                domain_id=domain_id,
                namespace=namespace,
                name=name,
            )
            self._token(self.identity.node_key())
        except BaseException:
            self.close()
            raise

    def resolve(self, topic: str) -> str:
        return resolved_topic(topic, namespace=self.namespace)

    def subscribe(
        self,
        topic: str,
        typename: str,
        *,
        on_rmw_zenoh: OnSample,
        on_bridge: OnSample,
        qos: Qos = DEFAULT_QOS,
    ) -> None:
        """Both key forms of `topic` (fully qualified), and its subscription token."""
        key = f"{self.domain_id}/{topic_path(topic)}/*/*"
        for subscriber in (
            self.session.declare_subscriber(key, on_rmw_zenoh),
            self.session.declare_subscriber(bridge_key(topic), on_bridge),
        ):
            self._undeclare.append(subscriber.undeclare)
        self._endpoint_token(ros_graph.SUBSCRIPTION, topic, typename, qos)

    def publisher(
        self, topic: str, typename: str, *, form: str = RMW_ZENOH, qos: Qos = DEFAULT_QOS
    ) -> ZenohPublisher:
        """A publisher on `topic` (fully qualified) in `form`, and its publisher token."""
        key = (
            rmw_zenoh_key(topic, domain_id=self.domain_id, typename=typename)
            if form == RMW_ZENOH
            else bridge_key(topic)
        )
        declared = self.session.declare_publisher(key)
        self._undeclare.append(declared.undeclare)
        self._endpoint_token(ros_graph.PUBLISHER, topic, typename, qos)
        return ZenohPublisher(declared, typename=typename, form=form)

    def close(self) -> None:
        """Undeclares every token, subscriber and publisher, then closes the session."""
        while self._undeclare:
            undeclare = self._undeclare.pop()
            with contextlib.suppress(Exception):  # closing must reach the session
                undeclare()
        self.session.close()

    def _endpoint_token(self, kind: str, topic: str, typename: str, qos: Qos) -> None:
        self._entities += 1
        self._token(
            self.identity.endpoint_key(
                self._entities,
                kind=kind,
                topic=topic,
                dds_type=ros_messages.dds_type_name(typename),
                type_hash=ros_messages.type_hash(typename),
                qos=qos,
            )
        )

    def _token(self, key: str) -> None:
        token = self.session.liveliness().declare_token(key)
        self._undeclare.append(token.undeclare)
