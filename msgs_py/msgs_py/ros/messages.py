"""numpy <-> live rclpy message conversions (needs the built rigtwin_interfaces package)."""
from __future__ import annotations

import array

import numpy as np
from builtin_interfaces.msg import Time
from rigtwin_interfaces.msg import CriteriaReport, Criterion, SampleBlock, TestEvent

from msgs_py.blocks import EVENT_NAMES, Block


def stamp_msg(stamp_ns: int) -> Time:
    return Time(sec=int(stamp_ns // 1_000_000_000), nanosec=int(stamp_ns % 1_000_000_000))


def block_to_msg(block: Block, stamp_ns: int, test_id: str) -> SampleBlock:
    msg = SampleBlock()
    msg.header.stamp = stamp_msg(stamp_ns)
    msg.header.frame_id = "rig"
    msg.test_id = test_id
    msg.channel_id = block.channel_id
    msg.unit = block.unit
    msg.sample_rate = float(block.sample_rate)
    msg.first_sample_index = int(block.first_index)
    msg.filter_type = int(block.filter_type)
    msg.cfc_class = int(block.cfc_class)
    # a buffer copy; assigning a numpy array element by element would be ~100x slower
    msg.data = array.array("d", np.ascontiguousarray(block.data, dtype=np.float64).tobytes())
    return msg


def event_to_msg(event: str, stamp_ns: int, test_id: str, scenario: str, test_time: float,
                 sample_rate: float) -> TestEvent:
    msg = TestEvent()
    msg.header.stamp = stamp_msg(stamp_ns)
    msg.header.frame_id = "rig"
    msg.event = EVENT_NAMES.index(event)
    msg.test_id = test_id
    msg.scenario = scenario
    msg.test_time = float(test_time)
    msg.sample_index = int(round(test_time * sample_rate))
    msg.sample_rate = float(sample_rate)
    return msg


def event_name(msg: TestEvent) -> str:
    return EVENT_NAMES[msg.event]


def criteria_to_msg(criteria: list[dict], stamp_ns: int, test_id: str, final: bool,
                    evaluated_until: float) -> CriteriaReport:
    msg = CriteriaReport()
    msg.header.stamp = stamp_msg(stamp_ns)
    msg.header.frame_id = "rig"
    msg.test_id = test_id
    msg.final = final
    msg.evaluated_until = float(evaluated_until)
    for c in criteria:
        item = Criterion()
        item.name = c["name"]
        item.value = float(c["value"])
        item.unit = c["unit"]
        item.has_limit = c["limit"] is not None
        item.limit = float(c["limit"]) if c["limit"] is not None else 0.0
        item.passed = bool(c["pass"]) if c["pass"] is not None else True
        item.time_of_peak = float(c["time_s"]) if c["time_s"] is not None else float("nan")
        msg.criteria.append(item)
    return msg
