"""Moving recordings between the formats labs have (CSV, ISO-MME) and rosbag2 bags, and
loading either side of a comparison from any of them."""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from msgs_py.bags import BagContents, BagError, read_bag, write_channelset_bag
from msgs_py.blocks import FILTER_NONE
from msgs_py.channelset import ChannelSet
from rig_nodes.core.io.atomic import atomic_directory
from rig_nodes.core.io.csv_io import read_channel_csv, write_channel_csv
from rig_nodes.core.io.isomme import read_isomme, to_channelsets, write_isomme

ISOMME_KEY = "rigtwin.isomme"  # metadata.yaml custom_data: the ISO-MME headers, for export


@dataclass
class Recording:
    """A recording as the comparison sees it: channels, events and criteria when known."""

    label: str
    channels: ChannelSet
    events: dict[str, float] = field(default_factory=dict)
    criteria: list[dict] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)  # why it is incomplete; empty: complete
    status: dict = field(default_factory=dict)  # per stage: StreamStatus.as_dict()

    @property
    def complete(self) -> bool:
        return not self.problems


def is_bag(path: Path) -> bool:
    return (path.is_dir() and (path / "metadata.yaml").is_file()) or path.suffix in (".mcap", ".db3")


def load_recording(path: Path, prefer: str = "filtered") -> Recording:
    """A bag (folder or .mcap/.db3 file; its filtered blocks when it has them) or a channel CSV."""
    if not path.exists():
        raise FileNotFoundError(f"no such file or bag: {path}")
    if is_bag(path):
        contents = read_bag(path)
        return Recording(contents.test_id or path.stem, contents.channels(prefer),
                         contents.events, contents.criteria, contents.problems(),
                         {stage: st.as_dict() for stage, st in contents.status.items()})
    if path.suffix.lower() == ".csv":
        return Recording(path.stem, read_channel_csv(path))
    raise ValueError(f"{path}: not a bag (folder with metadata.yaml, .mcap, .db3) or a .csv file")


def import_csv(src: Path, out: Path) -> Path:
    chset = read_channel_csv(src)
    return write_channelset_bag(out, chset, test_id=src.stem, scenario="imported-csv",
                                custom_data={"rigtwin.source": f"csv:{src.name}"})



def import_isomme(src: Path, out: Path, partial: bool = False) -> Path:
    test = read_isomme(src, partial=partial)
    groups, origins = to_channelsets(test)
    if len(groups) != 1:
        rates = sorted({g.fs for g in groups})
        raise ValueError(f"{src}: channels on {len(groups)} different time bases (fs {rates}); "
                         "a bag stage holds one")
    chset = groups[0]
    meta = {"test_name": test.name, "test_header": test.header,
            "channel_list_header": test.channel_list_header,
            "channels": {n: {"code": o.code, "header": o.header} for n, o in origins.items()}}
    return write_channelset_bag(out, chset, test_id=test.name, scenario="imported-isomme",
                                filter_type=FILTER_NONE,
                                custom_data={ISOMME_KEY: json.dumps(meta),
                                             "rigtwin.source": f"isomme:{src.name}"})


def _bag_for_export(bag: Path) -> tuple[BagContents, ChannelSet]:
    if not is_bag(bag):
        raise BagError(f"{bag}: not a bag (folder with metadata.yaml, .mcap, .db3)")
    contents = read_bag(bag)
    return contents, contents.channels("raw")


def export_csv(bag: Path, out: Path) -> Path:
    contents, chset = _bag_for_export(bag)
    with atomic_directory(out) as tmp:
        write_channel_csv(tmp / "channels.csv", chset)
        if contents.events:
            (tmp / "events.json").write_text(json.dumps(contents.events, indent=2) + "\n")
    return out


def export_isomme(bag: Path, out: Path) -> Path:
    contents, chset = _bag_for_export(bag)
    meta = json.loads(contents.custom.get(ISOMME_KEY, "{}"))
    channels = meta.get("channels", {})
    codes = {n: c["code"] for n, c in channels.items() if n in chset.channels}
    headers = {n: c["header"] for n, c in channels.items() if n in chset.channels}
    return write_isomme(out, chset, codes or None, meta.get("test_header"), headers or None,
                        test_name=meta.get("test_name") or contents.test_id or bag.stem,
                        channel_list_header=meta.get("channel_list_header"))
