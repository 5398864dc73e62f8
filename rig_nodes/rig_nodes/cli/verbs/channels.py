"""``rigtwin channels``: the channel catalogue."""
from __future__ import annotations

import argparse

from msgs_py.catalogue import CATALOGUE

NAME = "channels"
HELP = "list every channel with unit, sign convention, CFC, meaning"


def add_arguments(p: argparse.ArgumentParser) -> None:
    pass


def run(args: argparse.Namespace) -> int:
    print(f"{'channel':<24}{'unit':<7}{'CFC':>5}  {'sign convention':<62}meaning")
    for c in CATALOGUE.values():
        print(f"{c.id:<24}{c.unit:<7}{c.default_cfc:>5}  {c.sign:<62}{c.meaning}")
    return 0
