"""``rigtwin export``: a bag into CSV or ISO-MME."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

NAME = "export"
HELP = "convert a bag into CSV or ISO-MME"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("format", choices=("csv", "isomme"))
    p.add_argument("bag", type=Path)
    p.add_argument("--out", required=True, type=Path, help="folder to create")


def run(args: argparse.Namespace) -> int:
    from rig_nodes.core.io.recordings import export_csv, export_isomme

    path = (export_csv if args.format == "csv" else export_isomme)(args.bag, args.out)
    print(f"wrote {path}", file=sys.stderr)
    return 0
