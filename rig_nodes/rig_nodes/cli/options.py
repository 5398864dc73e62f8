"""Arguments and inputs that several verbs share."""
from __future__ import annotations

import argparse
from pathlib import Path

from msgs_py.blocks import FILTER_VARIANTS
from msgs_py.catalogue import CATALOGUE, CFC_CLASSES
from msgs_py.channelset import ChannelSet


def add_cfc_options(p: argparse.ArgumentParser, required: bool) -> None:
    p.add_argument("--cfc", type=int, required=required, choices=CFC_CLASSES,
                   help="SAE J211 channel frequency class")
    p.add_argument("--variant", choices=FILTER_VARIANTS, default="sae",
                   help="sae: SAE J211-1 Appendix C (default); iso: ISO 6487")


def read_csv(path: Path) -> ChannelSet:
    from rig_nodes.core.io.csv_io import read_channel_csv

    return read_channel_csv(path, known_channels=CATALOGUE)


EXIT_INCOMPLETE = 3  # the data judged are incomplete (no END, short streams, gaps)


def add_incomplete_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--allow-incomplete", action="store_true",
                   help=f"exit 0 even when the data are incomplete (otherwise exit {EXIT_INCOMPLETE})")


def incomplete_exit(problems: dict[str, list[str]], allow: bool) -> int:
    """One stderr line per incomplete input; the exit code a verb returns for them."""
    import sys

    for label, why in problems.items():
        if why:
            print(f"rigtwin: incomplete: {label}: {'; '.join(why)}", file=sys.stderr)
    return EXIT_INCOMPLETE if any(problems.values()) and not allow else 0
