"""``rigtwin scenarios``: the shipped scenarios."""
from __future__ import annotations

import argparse

NAME = "scenarios"
HELP = "list the shipped scenarios"


def add_arguments(p: argparse.ArgumentParser) -> None:
    pass


def run(args: argparse.Namespace) -> int:
    from sim_nodes.solver import list_scenarios

    for name in list_scenarios():
        print(name)
    return 0
