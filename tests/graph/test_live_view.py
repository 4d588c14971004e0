"""The live view: the running graph on a Foxglove WebSocket server, on localhost only, the CDR bytes unchanged.

The graph test runs the whole graph in process with the live view added and a WebSocket client
(websocket-client, subprotocol ``foxglove.sdk.v1``) that subscribes to every channel the server
advertises and parses the protocol's binary frames (opcode 1, message data: uint32 subscription
id, uint64 log time, the message; opcode 2, time: uint64).
"""

from __future__ import annotations

import json
import socket
import struct
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import websocket
from harness import PARAMS, run_graph_in_process
from mcap.reader import make_reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from shipvib_common import contract
from shipvib_common.errors import ConfigError
from shipvib_common.manifest import ALL_NODES, GRAPH, LIVE_VIEW, with_live_view
from shipvib_common.param_files import param_file_text
from shipvib_control.bag.cdr import TYPESTORE, clock_message, pose_message, pose_of_cdr, stamp_ns_of_cdr
from shipvib_control.bag.sink import BagSink, bag_qos
from shipvib_control.bag.tf import POSE_CHILD_FRAMES, STATIC_FRAMES
from shipvib_control.graph.launcher import override_sections
from shipvib_control.view.config import ViewConfig
from shipvib_control.view.forwarder import LATCHED_TOPICS, TF_TOPIC, Forwarder
from shipvib_control.view.log_time import LogTimes
from shipvib_control.view.schemas import ros2msg_text

SUBPROTOCOL = "foxglove.sdk.v1"
OP_MESSAGE_DATA, OP_TIME = 1, 2
FRAMES = {f for parent, child, _ in STATIC_FRAMES for f in (parent, child)} | set(POSE_CHILD_FRAMES.values())
_T = TYPESTORE.types
TYPES = {t: contract.TOPIC_TYPES[t] for t in LIVE_VIEW.inputs}
DEPTH = 100  # the data QoS's history depth


def array_message(values: list[float]) -> bytes:
    """A serialized Float64MultiArray holding ``values`` (no layout: the live view does not read it)."""
    return bytes(TYPESTORE.serialize_cdr(_T["std_msgs/msg/Float64MultiArray"](
        layout=_T["std_msgs/msg/MultiArrayLayout"](dim=[], data_offset=0), data=np.array(values, dtype=float)),
        "std_msgs/msg/Float64MultiArray"))


def pose_at(t_ns: int) -> bytes:
    """A /platform/pose message stamped ``t_ns``."""
    return pose_message(t_ns, "platform_base", (0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 1.0))


def free_port() -> int:
    """A TCP port nothing listens on now (the kernel's pick for port 0)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def listening_addresses(port: int) -> list[str]:
    """The local addresses of every socket listening on TCP ``port`` on this machine (Linux /proc/net)."""
    found = []
    for table, family in (("/proc/net/tcp", socket.AF_INET), ("/proc/net/tcp6", socket.AF_INET6)):
        if not Path(table).exists():
            continue
        for line in Path(table).read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, _, port_hex = local.partition(":")
            if state != "0A" or int(port_hex, 16) != port:  # 0A: LISTEN
                continue
            raw = bytes.fromhex(address)  # 32-bit words in host (little-endian) order
            raw = b"".join(raw[i:i + 4][::-1] for i in range(0, len(raw), 4))
            found.append(socket.inet_ntop(family, raw))
    return found


# --- the pure parts ---------------------------------------------------------------------------------------------

def test_the_server_listens_on_loopback_only_and_a_bad_host_or_port_names_its_parameter():
    assert (ViewConfig().host, ViewConfig().port, ViewConfig().url) == ("127.0.0.1", 8765, "ws://127.0.0.1:8765")
    assert ViewConfig(host="::1").url == "ws://[::1]:8765"
    for host in ("0.0.0.0", "192.168.1.10", "::", "", "localhost"):  # a name binds to what the resolver says
        with pytest.raises(ConfigError, match=r"^host must be one of 127.0.0.1, ::1, got"):
            ViewConfig(host=host)
    for port in (80, 1023, 65536):
        with pytest.raises(ConfigError, match=r"^port must be an integer in \[1024, 65535\]"):
            ViewConfig(port=port)


@pytest.mark.parametrize("frame_id", ["", "w", "world", "platform_base", "a" * 7, "a" * 8, "a" * 9])
def test_a_pose_is_read_from_its_cdr_bytes_as_rosbags_wrote_it(frame_id):
    data = pose_message(12 * 10**9 + 345, frame_id, (1.5, -2.25, 1e-300), (0.1, -0.2, 0.3, 0.927))
    expected = TYPESTORE.deserialize_cdr(data, "geometry_msgs/msg/PoseStamped")
    t_ns, frame, position, quaternion = pose_of_cdr(data)
    p, q = expected.pose.position, expected.pose.orientation
    assert (t_ns, frame) == (expected.header.stamp.sec * 10**9 + expected.header.stamp.nanosec, frame_id)
    assert position == (p.x, p.y, p.z) and quaternion == (q.x, q.y, q.z, q.w)


def test_messages_are_logged_at_their_sample_time():
    times = LogTimes(TYPES, DEPTH)
    assert times.add(contract.CLOCK, clock := clock_message(30_000_000)) == [(contract.CLOCK, clock, 30_000_000)]
    pose = pose_at(20_000_000)
    assert times.add(contract.PLATFORM_POSE, pose) == [(contract.PLATFORM_POSE, pose, 20_000_000)]
    array = array_message([])
    assert times.add(contract.LEG_STATE, array) == [(contract.LEG_STATE, array, 20_000_000)]  # its partner's
    assert times.add(contract.HULL_POINTS, array)[0][2] == 30_000_000  # no partner: the latest simulation time
    empty = bytes(TYPESTORE.serialize_cdr(_T["visualization_msgs/msg/MarkerArray"](markers=[]),
                                          "visualization_msgs/msg/MarkerArray"))
    assert times.add(contract.SCENE_MARKERS, empty)[0][2] == 30_000_000
    assert times.unpaired == 0


def test_a_header_less_message_waits_for_its_partner_and_takes_its_k_th_stamp_as_the_bag_does(tmp_path):
    # /platform/pose and two header-less partners, /platform/leg_state and /platform/tracking_error, each in
    # its own order, interleaved at random: the partner's k-th message comes up to 5 messages before or after
    rng = np.random.default_rng(7)
    n = 300
    stamps = [10_000_000 * (k + 1) for k in range(n)]
    streams = {contract.PLATFORM_POSE: [pose_at(t) for t in stamps],
               contract.LEG_STATE: [array_message([k, 0.0]) for k in range(n)],
               contract.TRACKING_ERROR: [array_message([k, 1.0]) for k in range(n)]}
    keys = sorted((k + rng.integers(-5, 6), i, topic) for i, topic in enumerate(streams) for k in range(n))
    arrivals, sent = [], dict.fromkeys(streams, 0)
    for _, _, topic in keys:  # each topic's messages in their order, the topics interleaved
        arrivals.append((topic, streams[topic][sent[topic]]))
        sent[topic] += 1
    position = {(topic, data): i for i, (topic, data) in enumerate(arrivals)}
    before = sum(position[contract.LEG_STATE, d] < position[contract.PLATFORM_POSE, p]
                 for d, p in zip(streams[contract.LEG_STATE], streams[contract.PLATFORM_POSE], strict=True))
    assert 0 < before < n  # some come before their partner, some after
    times = LogTimes(TYPES, DEPTH)
    logged = [m for topic, data in arrivals for m in times.add(topic, data)]
    assert sorted(logged, key=lambda m: (m[0], m[2])) == sorted(
        [(topic, data, stamps[k]) for topic, messages in streams.items() for k, data in enumerate(messages)],
        key=lambda m: (m[0], m[2]))  # each exactly once, the k-th of a stream at the k-th stamp
    assert times.unpaired == 0
    bag = BagSink(tmp_path / "bag", {t: bag_qos(DEPTH, reliable=True, transient_local=True) for t in streams})
    for topic, data in arrivals:  # the bag's rule, on the same arrivals
        bag.write(topic, data)
    bag.close()
    from rosbags.rosbag2 import Reader

    with Reader(tmp_path / "bag") as reader:
        in_bag = sorted((c.topic, bytes(raw), t) for c, t, raw in reader.messages())
    assert sorted(logged) == in_bag


def test_pairing_memory_is_bounded_by_the_depth_and_a_message_whose_partner_is_gone_takes_its_latest_stamp():
    times = LogTimes(TYPES, depth=3)
    setpoints = [array_message([k]) for k in range(1, 11)]  # the k-th of /platform/leg_setpoints holds k

    def arrive(topic: str, data: bytes) -> list[tuple[str, int]]:
        return [(name, round(np.frombuffer(message[-8:])[0]) if name == contract.LEG_SETPOINTS else -1, t_ns)
                for name, message, t_ns in times.add(topic, data)]

    early = [m for data in setpoints[:5] for m in arrive(contract.LEG_SETPOINTS, data)]  # 5 before any partner
    assert early == [(contract.LEG_SETPOINTS, 1, 0), (contract.LEG_SETPOINTS, 2, 0)]  # 3 wait, the older go now
    reference = {k: pose_message(10 * k, "platform_base", (0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 1.0)) for k in range(1, 11)}
    paired = [m for k in range(1, 11) for m in arrive(contract.PLATFORM_REFERENCE, reference[k])]
    assert [m for m in paired if m[0] == contract.LEG_SETPOINTS] == [(contract.LEG_SETPOINTS, k, 10 * k)
                                                                       for k in (3, 4, 5)]
    late = [m for data in setpoints[5:] for m in arrive(contract.LEG_SETPOINTS, data)]
    # the partner's 6th and 7th are more than 3 messages ago: at its latest stamp; the 8th to 10th are kept
    assert late == [(contract.LEG_SETPOINTS, 6, 100), (contract.LEG_SETPOINTS, 7, 100)] + [
        (contract.LEG_SETPOINTS, k, 10 * k) for k in (8, 9, 10)]
    assert times.unpaired == 4


def test_a_malformed_partner_leaves_its_pair_at_the_partner_s_latest_stamp():
    times = LogTimes(TYPES, DEPTH)
    times.add(contract.CLOCK, clock_message(10))
    with pytest.raises(struct.error):
        times.add(contract.CLOCK, b"\x00\x01\x00\x00\x01")  # truncated: its stamp cannot be read
    first, second = array_message([1.0]), array_message([2.0])
    assert times.add(contract.WAVE_ELEVATION, first) == [(contract.WAVE_ELEVATION, first, 10)]
    assert times.add(contract.WAVE_ELEVATION, second) == [(contract.WAVE_ELEVATION, second, 10)]  # 2nd: unreadable
    assert times.unpaired == 1


def test_a_schema_is_the_ros2_definition_with_its_dependencies_and_decodes_the_bytes():
    text = ros2msg_text("geometry_msgs/msg/PoseStamped")
    assert text.startswith("std_msgs/Header header\ngeometry_msgs/Pose pose\n")
    assert "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec" in text
    assert "\ntime stamp" not in text and "uint32 seq" not in text  # not ROS 1's Header
    store = get_typestore(Stores.EMPTY)  # a decoder from the schema text alone
    store.register(get_types_from_msg(text, "geometry_msgs/msg/PoseStamped"))
    msg = store.deserialize_cdr(pose_message(5, "world", (1.0, 2.0, 3.0), (0.0, 0.0, 0.0, 1.0)),
                                "geometry_msgs/msg/PoseStamped")
    assert (msg.header.frame_id, msg.pose.position.z) == ("world", 3.0)


def test_a_second_server_on_a_taken_port_is_refused_naming_the_port():
    config = ViewConfig(port=free_port())
    first = Forwarder(config, {}, DEPTH)
    try:
        assert listening_addresses(config.port) == ["127.0.0.1"]
        with pytest.raises(ConfigError, match=rf"^port: the live view cannot listen on 127.0.0.1:{config.port}: "):
            Forwarder(config, {}, DEPTH)
    finally:
        first.close()


class Client:
    """A Foxglove WebSocket client in the test's thread: connect, subscribe, read what comes, in order."""

    def __init__(self, port: int) -> None:
        self.ws = websocket.create_connection(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], timeout=10.0)
        self.channels: dict[str, int] = {}  # topic -> channel id
        self.topic_of: dict[int, str] = {}  # subscription id -> topic

    def read(self) -> tuple[str, int, bytes] | None:
        """The next message: (topic, log time, bytes) for message data; None for anything else (kept: channels)."""
        opcode, data = self.ws.recv_data()  # the socket's timeout guards against a hang only
        if opcode == websocket.ABNF.OPCODE_TEXT:
            msg = json.loads(data)
            if msg["op"] == "advertise":
                self.channels |= {c["topic"]: c["id"] for c in msg["channels"]}
            return None
        if data[0] != OP_MESSAGE_DATA:
            return None
        subscription, log_time = struct.unpack_from("<IQ", data, 1)
        return self.topic_of[subscription], log_time, bytes(data[13:])

    def subscribe(self, topic: str) -> None:
        """Subscribe to ``topic`` (reading until it is advertised)."""
        while topic not in self.channels:
            self.read()
        sid = len(self.topic_of) + 1
        self.topic_of[sid] = topic
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": sid, "channelId": self.channels[topic]}]}))

    def until(self, topic: str, data: bytes | None = None) -> list[tuple[str, int, bytes]]:
        """Every message read up to the first one of ``topic`` (with bytes ``data``, if given), that one included."""
        got = []
        while not got or got[-1][0] != topic or data not in (None, got[-1][2]):
            message = self.read()
            if message is not None:
                got.append(message)
        return got


def test_a_late_subscriber_gets_the_latched_messages_and_the_fixed_frames_and_no_one_gets_a_stale_sample():
    forwarder = Forwarder(ViewConfig(port=free_port()), TYPES, DEPTH)
    try:
        hull_box = array_message([137.0, 15.0, 16.0, 2.5])
        first, second = pose_at(10_000_000), pose_at(20_000_000)
        forwarder.forward(contract.HULL_BOX, hull_box)
        forwarder.forward(contract.PLATFORM_POSE, first)
        port = forwarder.server.port
        a, b = Client(port), Client(port)
        for topic in (contract.PLATFORM_POSE, contract.HULL_BOX):
            a.subscribe(topic)
        assert a.until(contract.HULL_BOX) == [(contract.HULL_BOX, 0, hull_box)]  # no pose: a sample, not latched
        for topic in (contract.PLATFORM_POSE, TF_TOPIC, contract.HULL_BOX):  # one at a time, in this order
            b.subscribe(topic)
        got = b.until(contract.HULL_BOX)
        assert [(topic, t) for topic, t, _ in got] == [(TF_TOPIC, 10_000_000), (contract.HULL_BOX, 0)]
        assert all(child.encode() in got[0][2] for _, child, _ in STATIC_FRAMES)  # the fixed frames, now
        forwarder.forward(contract.PLATFORM_POSE, second)
        # a: the latched message again (b's subscription: a harmless duplicate), then the new sample, never the old
        assert a.until(contract.PLATFORM_POSE) == [(contract.HULL_BOX, 0, hull_box),
                                                   (contract.PLATFORM_POSE, 20_000_000, second)]
        assert b.until(contract.PLATFORM_POSE, second)[-1] == (contract.PLATFORM_POSE, 20_000_000, second)
    finally:
        forwarder.close()


def test_the_resent_topics_are_the_latched_ones_the_graph_publishes():
    published = {t for node in ALL_NODES for t in node.outputs}
    assert LATCHED_TOPICS == contract.LATCHED_TOPICS & published
    assert LATCHED_TOPICS <= set(LIVE_VIEW.inputs)


def test_a_malformed_message_is_counted_and_warned_about_and_the_stream_goes_on():
    warnings = []
    forwarder = Forwarder(ViewConfig(port=free_port()), TYPES, DEPTH, warn=warnings.append)
    try:
        good = pose_at(10_000_000)
        forwarder.forward(contract.PLATFORM_POSE, good)
        client = Client(forwarder.server.port)
        for topic in (contract.PLATFORM_POSE, TF_TOPIC):  # a client on the frames: each pose is read for its frame
            client.subscribe(topic)
        client.until(TF_TOPIC)
        bad_utf8 = good.replace(b"platform_base", b"platform_bas\xff")
        for broken in (good[:6],  # truncated in the stamp
                       good[:40],  # truncated in the pose: forwarded, but its frame cannot be read
                       b"\x00\x00" + good[2:],  # big-endian CDR
                       bad_utf8):  # a frame_id that is not UTF-8
            forwarder.forward(contract.PLATFORM_POSE, broken)
        forwarder.forward(contract.WAVE_ELEVATION, array_message([0.5]))  # header-less: its partner's time
        after = pose_at(20_000_000)
        forwarder.forward(contract.PLATFORM_POSE, after)
        got = client.until(contract.PLATFORM_POSE, after)
        assert [(topic, data) for topic, _, data in got if topic != TF_TOPIC] == [
            (contract.PLATFORM_POSE, good[:40]), (contract.PLATFORM_POSE, bad_utf8), (contract.PLATFORM_POSE, after)]
        assert forwarder.malformed == len(warnings) == 4
        assert warnings[0].startswith("/platform/pose: skipped a message that cannot be read (error: ")
        assert [w.split("(")[1].split(":")[0] for w in warnings] == [
            "error", "ValueError", "ValueError", "UnicodeDecodeError"]
        assert warnings[-1].endswith("; 4 so far")
    finally:
        forwarder.close()


def test_the_node_subscribes_to_the_manifest_s_inputs_and_publishes_nothing(context):
    from rclpy.parameter import Parameter

    port = free_port()
    node = LIVE_VIEW.load_node_class()(context=context, parameter_overrides=[Parameter("port", value=port)])
    try:
        assert {s.topic_name for s in node.subscriptions} - {"/parameter_events"} == set(LIVE_VIEW.inputs)
        assert {p.topic_name for p in node.publishers} - {"/rosout", "/parameter_events"} == set()
        assert listening_addresses(port) == ["127.0.0.1"]
    finally:
        node.destroy_node()
    assert listening_addresses(port) == []


# --- the graph, and a client ------------------------------------------------------------------------------------

class FoxgloveClient(threading.Thread):
    """Connects (retrying until the server is up), subscribes to every channel advertised, keeps what arrives.

    Stops once every advertised channel and every one of ``expected`` has a message, the frames'
    channel has named every frame of the tree and a time has come, or at ``deadline`` (monotonic).
    """

    def __init__(self, port: int, expected: set[str], deadline: float) -> None:
        super().__init__(daemon=True)
        self.port, self.expected, self.deadline = port, expected, deadline
        self.server_info: dict = {}
        self.listening: list[str] = []
        self.channels: dict[str, dict] = {}  # topic -> advertised channel
        self.first: dict[str, tuple[int, bytes]] = {}  # topic -> (log time, message)
        self.tf_frames: set[str] = set()
        self.times: list[int] = []
        self.error: str | None = None

    def done(self) -> bool:
        return (self.expected | set(self.channels)) <= set(self.first) and self.tf_frames == FRAMES and bool(self.times)

    def run(self) -> None:
        try:
            self._run()
        except Exception as err:  # reported by the test
            self.error = f"{type(err).__name__}: {err}"

    def _connect(self) -> websocket.WebSocket:
        while True:
            try:
                return websocket.create_connection(f"ws://127.0.0.1:{self.port}", subprotocols=[SUBPROTOCOL],
                                                   timeout=2.0)
            except ConnectionRefusedError:
                if time.monotonic() > self.deadline:
                    raise
                time.sleep(0.02)  # the live view's server is not up yet: try again

    def _run(self) -> None:
        ws = self._connect()
        self.listening = listening_addresses(self.port)
        by_subscription: dict[int, str] = {}
        try:
            while not self.done() and time.monotonic() < self.deadline:
                try:
                    opcode, data = ws.recv_data()
                except websocket.WebSocketTimeoutException:
                    continue
                if opcode == websocket.ABNF.OPCODE_TEXT:
                    msg = json.loads(data)
                    if msg["op"] == "serverInfo":
                        self.server_info = msg
                    elif msg["op"] == "advertise":
                        subscriptions = []
                        for channel in msg["channels"]:
                            self.channels[channel["topic"]] = channel
                            by_subscription[len(by_subscription) + 1] = channel["topic"]
                            subscriptions.append({"id": len(by_subscription), "channelId": channel["id"]})
                        ws.send(json.dumps({"op": "subscribe", "subscriptions": subscriptions}))
                elif data[0] == OP_MESSAGE_DATA:
                    subscription, log_time = struct.unpack_from("<IQ", data, 1)
                    topic = by_subscription[subscription]
                    self.first.setdefault(topic, (log_time, data[13:]))
                    if topic == TF_TOPIC:
                        self.tf_frames |= {f for f in FRAMES if f.encode() in data[13:]}
                elif data[0] == OP_TIME:
                    self.times.append(struct.unpack_from("<Q", data, 1)[0])
        finally:
            ws.close()


@pytest.mark.integration
def test_every_topic_of_the_running_graph_reaches_a_client_unchanged_on_localhost(tmp_path):
    port = free_port()
    graph = with_live_view(GRAPH)
    overrides = tmp_path / "o.yaml"  # 8 s in lockstep: the client is subscribed while the samples flow
    overrides.write_text(param_file_text(override_sections({"duration_s": 8.0, "port": port}, graph)))
    # every topic the graph publishes; /shipvib/run_complete comes once the run is over
    expected = (set(LIVE_VIEW.inputs) - {contract.RUN_COMPLETE}) | {TF_TOPIC}
    client = FoxgloveClient(port, expected, deadline=time.monotonic() + 60.0)
    client.start()
    state = run_graph_in_process([PARAMS / "graph.yaml", PARAMS / "case1.yaml", overrides], tmp_path / "bag",
                                 timeout_s=120.0, graph=graph)
    client.join(timeout=10.0)
    assert state["done"] and client.error is None, client.error
    assert client.done(), f"no message on {sorted((expected | set(client.channels)) - set(client.first))}"
    assert client.server_info["capabilities"] == ["time"]  # no clientPublish (nor services, parameters)
    assert client.listening == ["127.0.0.1"]
    assert set(client.channels) == expected  # run_complete came after the client had left
    with open(next((tmp_path / "bag").glob("*.mcap")), "rb") as f:
        bag_schemas = {c.topic: s for s, c, _ in make_reader(f).iter_messages()}
    for topic, channel in client.channels.items():
        if topic == TF_TOPIC:
            assert (channel["encoding"], channel["schemaName"]) == ("protobuf", "foxglove.FrameTransforms")
            continue
        kind = contract.TOPIC_TYPES[topic]
        assert (channel["encoding"], channel["schemaEncoding"], channel["schemaName"]) == ("cdr", "ros2msg", kind)
        assert channel["schema"] == bag_schemas[topic].data.decode(), topic  # the bag's MCAP schema
        log_time, data = client.first[topic]
        store = get_typestore(Stores.EMPTY)  # the message decodes with the schema the server advertised
        store.register(get_types_from_msg(channel["schema"], kind))
        message = store.deserialize_cdr(data, kind)
        if kind in ("geometry_msgs/msg/PoseStamped", "sensor_msgs/msg/JointState"):
            assert log_time == stamp_ns_of_cdr(data), topic  # logged at its sample time
            assert message.header.frame_id in FRAMES | {""}, topic
    assert all(t % 10_000_000 == 0 for t in client.times)  # the broadcast time is a sample's (100 Hz)
