"""The ``rigtwin`` command line (a stable contract: other tools script against it).

Subcommands either run the cores offline on files or start the node graph as processes.
User mistakes end in one line on stderr and exit code 2; never a traceback, never a
half-written output, never an overwritten file.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

EXIT_USAGE = 2


class UsageError(ValueError):
    """A mistake in the command line itself."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line instead of usage + message
        raise UsageError(f"{self.prog}: {message}")


def _add_cfc_options(p: argparse.ArgumentParser, required: bool) -> None:
    p.add_argument("--cfc", type=int, required=required, choices=(60, 180, 600, 1000),
                   help="SAE J211 channel frequency class")
    p.add_argument("--variant", choices=("sae", "iso"), default="sae",
                   help="sae: SAE J211-1 Appendix C (default); iso: ISO 6487")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rigtwin", description="Digital twin of aircraft-seat impact test rigs.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    sub.add_parser("channels", help="list every channel with unit, sign convention, CFC, meaning")
    sub.add_parser("scenarios", help="list the shipped scenarios")

    p = sub.add_parser("simulate", help="offline solver run, no ROS graph")
    p.add_argument("scenario", help="scenario name (see `rigtwin scenarios`) or YAML path")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                   help="override a scenario parameter (repeatable)")
    p.add_argument("--format", choices=("mcap", "csv"), default="mcap")
    p.add_argument("--seed", type=int, default=0, help="seed of the sensor-noise generator")
    p.add_argument("--noise", action="store_true", help="add the scenario's DAQ sensor noise")
    p.add_argument("--out", required=True, type=Path, help="output folder (must not exist)")

    p = sub.add_parser("filter", help="CFC-filter every channel of a CSV file")
    _add_cfc_options(p, required=True)
    p.add_argument("input", type=Path)
    p.add_argument("output", type=Path)

    p = sub.add_parser("criteria", help="injury criteria of the channels of a CSV file")
    p.add_argument("input", type=Path)
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    _add_cfc_options(p, required=False)

    p = sub.add_parser("demo", help="run the live graph on drop-3m05 and report")
    p.add_argument("--out", type=Path, default=None,
                   help="output folder (default: demo-out/run-<time>; must not exist)")
    p.add_argument("--unpaced", action="store_true", help="stream as fast as the graph takes it")
    p.add_argument("--transport", choices=("blocks", "frames"), default="blocks",
                   help="sample streams as a SampleBlock per channel (default) or one "
                        "SampleFrame per block period (faster unpaced)")
    p.add_argument("--timeout", type=float, default=120.0, help="s before the demo gives up")
    p.add_argument("--reference", type=Path, default=None,
                   help="reference bag to compare with (default: bags/drop-3m05-as-tested)")
    p.add_argument("--no-compare", action="store_true", help="skip the live comparison")

    p = sub.add_parser("compare", help="score a test against a reference, channel by channel")
    p.add_argument("reference", type=Path, help="bag (folder or .mcap) or channel CSV")
    p.add_argument("test", type=Path, help="bag (folder or .mcap) or channel CSV")
    p.add_argument("--channel", dest="channels", action="append", default=[], metavar="NAME",
                   help="compare only this channel (repeatable)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("--report", type=Path, default=None, metavar="DIR",
                   help="write report.json, PNG plots and report.html into DIR (must not exist)")

    p = sub.add_parser("import", help="convert a CSV or ISO-MME recording into a bag")
    p.add_argument("format", choices=("csv", "isomme"))
    p.add_argument("source", type=Path, help="channel CSV, or ISO-MME test folder / .mme / .chn")
    p.add_argument("--out", required=True, type=Path, help="bag folder to create")

    p = sub.add_parser("export", help="convert a bag into CSV or ISO-MME")
    p.add_argument("format", choices=("csv", "isomme"))
    p.add_argument("bag", type=Path)
    p.add_argument("--out", required=True, type=Path, help="folder to create")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        from . import commands

        return getattr(commands, f"cmd_{args.command}")(args)
    except KeyboardInterrupt:
        print("rigtwin: interrupted", file=sys.stderr)
        return 130
    except (ValueError, KeyError, OSError, RuntimeError) as err:
        message = str(err.args[0]) if isinstance(err, KeyError) and err.args else str(err)
        print(f"rigtwin: error: {message.splitlines()[0] if message else type(err).__name__}",
              file=sys.stderr)
        return EXIT_USAGE


def print_json(payload: dict) -> None:
    json.dump(payload, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    raise SystemExit(main())
