"""Live rclpy messages: the constructor that msgs_py.messages' builders take for the live graph."""
from __future__ import annotations

import array
import importlib
from functools import cache
from typing import Any

import numpy as np


@cache
def _message_class(typename: str):
    package, _, name = typename.split("/")
    return getattr(importlib.import_module(f"{package}.msg"), name)


def live(typename: str, **fields: Any):
    """``make`` for :mod:`msgs_py.messages`: an rclpy message of ``typename`` ("pkg/msg/Name")."""
    for key, value in fields.items():
        if isinstance(value, np.ndarray):
            # a buffer copy; assigning a numpy array element by element would be ~100x slower
            code, dtype = ("q", np.int64) if value.dtype.kind in "iu" else ("d", np.float64)
            fields[key] = array.array(code, np.ascontiguousarray(value, dtype=dtype).tobytes())
    return _message_class(typename)(**fields)
