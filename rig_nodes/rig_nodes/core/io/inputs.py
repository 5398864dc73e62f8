"""Reading a user's input file with one-line errors naming what went wrong."""
from __future__ import annotations

from pathlib import Path


def read_input_bytes(path: Path, error: type[ValueError], kind: str) -> bytes:
    """The bytes of ``path``; ``error`` (one line) when it is missing, a folder or unreadable."""
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise error(f"{path}: no such file") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not {kind}") from None
    except OSError as err:
        raise error(f"{path}: cannot read: {err.strerror}") from None
