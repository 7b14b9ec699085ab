"""Being seen on the ROS 2 graph over Zenoh: rmw_zenoh's liveliness tokens, key by key.

rmw_zenoh (ROS 2's Zenoh middleware) has no discovery protocol of its own: every node,
publisher and subscription declares a Zenoh liveliness token whose key says what it is, and
every ROS 2 process builds its graph (`ros2 node list`, `ros2 topic list -t`, matching for
`ros2 topic pub`) from the tokens it sees. The key, as rmw_zenoh's liveliness_utils.cpp builds
it, `/`-separated:

    @ros2_lv/<domain>/<session id>/<node id>/<entity id>/<NN|MP|MS>/<enclave>/<namespace>/<node>
      and for a publisher (MP) or subscription (MS) also /<topic>/<type>/<type hash>/<qos>

where names have every `/` replaced by `%` (the root namespace and enclave `/` become `%`),
the type is the DDS-mangled one (`std_msgs::msg::dds_::String_`) and the QoS is written
relative to rmw_zenoh's default (reliable, transient local, keep last 42, no deadline, lifespan
or lease, automatic liveliness), a field left empty where it is the default:

    <reliability>:<durability>:<history>,<depth>:<deadline s>,<ns>:<lifespan s>,<ns>:
      <liveliness>,<lease s>,<ns>       (one line)

with ROS 2's enum numbers (reliable 1, best effort 2; transient local 1, volatile 2; keep last
1). A token disappears when it is undeclared or its session closes, so the graph forgets a
scenechat that has gone, however it ended.
"""

from __future__ import annotations

from dataclasses import dataclass

ADMIN_SPACE = "@ros2_lv"
NODE = "NN"
PUBLISHER = "MP"
SUBSCRIPTION = "MS"
RELIABLE = 1
BEST_EFFORT = 2
TRANSIENT_LOCAL = 1
VOLATILE = 2
KEEP_LAST = 1
ZENOH_DEFAULT_DEPTH = 42


@dataclass(frozen=True, slots=True)
class Qos:
    """The QoS policies scenechat's endpoints use (the rest are ROS 2's defaults)."""

    reliability: int = RELIABLE
    durability: int = VOLATILE
    depth: int = 10

    def keyexpr(self) -> str:
        """rmw_zenoh's spelling, relative to its default QoS."""
        reliability = "" if self.reliability == RELIABLE else str(self.reliability)
        durability = "" if self.durability == TRANSIENT_LOCAL else str(self.durability)
        depth = "" if self.depth == ZENOH_DEFAULT_DEPTH else str(self.depth)
        return f"{reliability}:{durability}:,{depth}:,:,:,,"


DEFAULT_QOS = Qos()
"""ROS 2's default for topics: reliable, volatile, keep last 10."""
SENSOR_DATA_QOS = Qos(reliability=BEST_EFFORT, durability=VOLATILE, depth=5)
"""ROS 2's sensor-data profile, which detectors publish with."""


def mangled(name: str) -> str:
    return name.replace("/", "%")


@dataclass(frozen=True, slots=True)
class NodeIdentity:
    """Who a token belongs to: the Zenoh session, the domain and the node's full name."""

    session_id: str
    domain_id: int
    namespace: str
    name: str
    node_id: int = 0
    enclave: str = "/"

    def _prefix(self, entity_id: int, kind: str) -> str:
        return "/".join(
            (
                ADMIN_SPACE,
                str(self.domain_id),
                self.session_id,
                str(self.node_id),
                str(entity_id),
                kind,
                mangled(self.enclave),
                mangled(self.namespace),
                self.name,
            )
        )

    def node_key(self) -> str:
        return self._prefix(self.node_id, NODE)

    def endpoint_key(
        self, entity_id: int, *, kind: str, topic: str, dds_type: str, type_hash: str, qos: Qos
    ) -> str:
        """A publisher's (MP) or subscription's (MS) token; `topic` fully qualified."""
        return "/".join(
            (self._prefix(entity_id, kind), mangled(topic), dds_type, type_hash, qos.keyexpr())
        )
