"""Sample streams on the live graph, in either transport, serialised both ways.

A stage (raw or filtered) of the rig travels as

- ``blocks``: one SampleBlock per channel and block period on ``rig/<stage>/<channel>``, the
  rig's standard contract (what a DAQ streams, what ``ros2 topic echo`` of one channel shows);
- ``frames``: one SampleFrame per block period holding every channel, on ``rig/frames/<stage>``,
  the same samples in 1/15 of the messages, for graphs that run faster than real time.

Consumers subscribe to both and see blocks either way. Messages are taken and sent as CDR
bytes (msgs_py.cdr): no rclpy message object is built per block.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

from rclpy.node import Node
from rigtwin_interfaces.msg import SampleBlock, SampleFrame

from msgs_py import topics
from msgs_py.blocks import Block
from msgs_py.cdr import decode_blocks, encode_sample_block, encode_sample_frame
from msgs_py.ros.runtime import stream_qos
from msgs_py.topics import check_transport

# a consumer whose input stays short of END this long after its last block gives the missing
# samples up as lost and says so (the filter's final "raw samples of ..." status): a reliable
# repair comes well within it, a best-effort sample that late never comes
INPUT_GIVE_UP_S = 1.0


def stream_topics(stage: str, namespace: str, channels: Iterable[str], transport: str) -> list[str]:
    """The topics a stage's channels travel on in ``transport``."""
    if check_transport(transport) == "frames":
        return [topics.frame_topic(stage, namespace)]
    return [topics.block_topic(stage, cid, namespace) for cid in channels]


class StreamPublisher:
    """Publishes one stage's ``channels`` in ``transport``; the publishers exist from the start,
    so a node can wait for its subscribers to match."""

    def __init__(self, node: Node, stage: str, namespace: str, channels: Sequence[str],
                 transport: str, reliability: str = "reliable") -> None:
        self.transport = check_transport(transport)
        qos = stream_qos(reliability)
        self._frame_pub = None
        self._block_pubs: dict[str, object] = {}  # channel id -> its SampleBlock publisher
        if transport == "frames":
            self._frame_pub = node.create_publisher(
                SampleFrame, topics.frame_topic(stage, namespace), qos)
        else:
            self._block_pubs = {cid: node.create_publisher(
                SampleBlock, topics.block_topic(stage, cid, namespace), qos)
                for cid in channels}

    @property
    def publishers(self) -> list:
        return [self._frame_pub] if self._frame_pub is not None else list(
            self._block_pubs.values())

    def publish(self, blocks: Sequence[Block], stamp_ns: int, test_id: str, run_id: str = "") -> None:
        """Blocks of one period: a frame of them all, or a SampleBlock each (empty ones skipped)."""
        blocks = [b for b in blocks if b.data.size]
        if not blocks:
            return
        if self._frame_pub is not None:
            self._frame_pub.publish(encode_sample_frame(blocks, stamp_ns, test_id, run_id))
            return
        for block in blocks:
            self._block_pubs[block.channel_id].publish(encode_sample_block(block, stamp_ns, test_id, run_id))


BlocksCallback = Callable[[list[Block], int, str, str], None]


def subscribe_stream(node: Node, stage: str, namespace: str, channels: Sequence[str],
                     callback: BlocksCallback, reliability: str = "reliable") -> list:
    """Subscribe to a stage's ``channels`` in both transports.

    ``callback(blocks, stamp_ns, test_id, run_id)`` gets the blocks of one message, only those of
    ``channels``; ``reliability`` as the publisher's (topics.RELIABILITIES).
    """
    qos = stream_qos(reliability)
    wanted = set(channels)

    def on_block(cdr: bytes) -> None:
        callback(*decode_blocks(cdr, frame=False))

    def on_frame(cdr: bytes) -> None:
        blocks, stamp_ns, test_id, run_id = decode_blocks(cdr, frame=True)
        callback([b for b in blocks if b.channel_id in wanted], stamp_ns, test_id, run_id)

    subs = [node.create_subscription(SampleBlock, topics.block_topic(stage, cid, namespace),
                                     on_block, qos, raw=True) for cid in channels]
    subs.append(node.create_subscription(SampleFrame, topics.frame_topic(stage, namespace),
                                         on_frame, qos, raw=True))
    return subs
