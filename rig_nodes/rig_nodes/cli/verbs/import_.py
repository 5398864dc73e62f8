"""``rigtwin import``: a CSV or ISO-MME recording into a bag."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

NAME = "import"
HELP = "convert a CSV or ISO-MME recording into a bag"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("format", choices=("csv", "isomme"))
    p.add_argument("source", type=Path, help="channel CSV, or ISO-MME test folder / .mme / .chn")
    p.add_argument("--out", required=True, type=Path, help="bag folder to create")
    p.add_argument("--partial", action="store_true",
                   help="ISO-MME: import a test whose channel list names files that are missing "
                        "(a warning naming them instead of an error)")


def run(args: argparse.Namespace) -> int:
    from rig_nodes.core.io.recordings import import_csv, import_isomme

    if args.format == "csv":
        path = import_csv(args.source, args.out)
    else:
        path = import_isomme(args.source, args.out, partial=args.partial)
    print(f"wrote {path}", file=sys.stderr)
    return 0
