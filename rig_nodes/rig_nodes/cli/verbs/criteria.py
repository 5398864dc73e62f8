"""``rigtwin criteria``: injury criteria of the channels of a CSV file or a bag."""
from __future__ import annotations

import argparse
from pathlib import Path

from rig_nodes.cli.options import add_cfc_options, read_csv
from rig_nodes.cli.text import format_criteria, print_json

NAME = "criteria"
HELP = "injury criteria of the channels of a CSV file or a bag"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", type=Path, help="channel CSV, or a bag (its raw channels)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    add_cfc_options(p, required=False)


def run(args: argparse.Namespace) -> int:
    from rig_nodes.core.cfc import filter_channelset
    from rig_nodes.core.io.recordings import is_bag, load_recording
    from rig_nodes.report.json_report import criteria_of

    chset = load_recording(args.input, "raw").channels if is_bag(args.input) else read_csv(args.input)
    if args.cfc:
        chset = filter_channelset(chset, args.cfc, args.variant)
    criteria = criteria_of(chset)
    if not criteria:
        raise ValueError(f"{args.input}: no channel that any criterion uses")
    if args.json:
        print_json({"criteria": criteria})
    else:
        print(format_criteria(criteria))
    return 0
