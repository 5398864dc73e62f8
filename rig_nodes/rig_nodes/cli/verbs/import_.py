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


def run(args: argparse.Namespace) -> int:
    from rig_nodes.core.io.recordings import import_csv, import_isomme

    path = (import_csv if args.format == "csv" else import_isomme)(args.source, args.out)
    print(f"wrote {path}", file=sys.stderr)
    return 0
