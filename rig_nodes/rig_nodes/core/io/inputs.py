"""Reading a user's input file with one-line errors naming what went wrong, within bounds.

Limits (a file beyond them is refused before it is read whole, in well under a second):

* a whole input file: ``MAX_INPUT_BYTES`` (1 GiB: 60 s of 32 channels at 12.5 kHz as CSV text
  is ~0.5 GB);
* one line of a text file (a CSV header or data row, an ISO-MME header line):
  ``MAX_LINE_BYTES`` (64 KiB: 1000 channel names of 64 characters);
* one field (a CSV cell, a channel name): ``MAX_FIELD_CHARS`` (64 characters; a float64 in
  its shortest text needs at most 24).
"""
from __future__ import annotations

from pathlib import Path

MAX_INPUT_BYTES = 1 << 30
MAX_LINE_BYTES = 64 * 1024
MAX_FIELD_CHARS = 64


def read_input_bytes(path: Path, error: type[ValueError], kind: str,
                     max_bytes: int = MAX_INPUT_BYTES, max_line_bytes: int | None = None) -> bytes:
    """The bytes of ``path``; ``error`` (one line) when it is missing, a folder, unreadable,
    larger than ``max_bytes``, or (with ``max_line_bytes``) its first line is longer."""
    try:
        size = path.stat().st_size
        if size > max_bytes:
            raise error(f"{path}: {size} bytes, more than the {max_bytes} an input may have")
        with open(path, "rb") as f:
            if max_line_bytes is not None:
                head = f.read(max_line_bytes + 1)
                if len(head) > max_line_bytes and b"\n" not in head:
                    raise error(f"{path}: line 1 is longer than {max_line_bytes} bytes")
                return head + f.read()
            return f.read()
    except FileNotFoundError:
        raise error(f"{path}: no such file") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not {kind}") from None
    except OSError as err:
        raise error(f"{path}: cannot read: {err.strerror}") from None
