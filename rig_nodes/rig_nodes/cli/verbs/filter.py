"""``rigtwin filter``: CFC-filter every channel of a CSV file."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rig_nodes.cli.options import add_cfc_options, read_csv

NAME = "filter"
HELP = "CFC-filter every channel of a CSV file"


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_cfc_options(p, required=True)
    p.add_argument("input", type=Path)
    p.add_argument("output", type=Path)


def run(args: argparse.Namespace) -> int:
    from rig_nodes.core.cfc import filter_channelset
    from rig_nodes.core.io.csv_io import write_channel_csv

    chset = read_csv(args.input)
    out = filter_channelset(chset, args.cfc, args.variant)
    write_channel_csv(args.output, out)
    print(f"filtered {len(out.channels)} channel(s) x {out.n_samples} samples at CFC {args.cfc} "
          f"({args.variant}) -> {args.output}", file=sys.stderr)
    return 0
