"""The twin across two hosts: two network namespaces joined by a veth pair, unicast UDP only.

The simulator runs in one namespace; the filter, evaluator and recorder in the other. Each side
discovers the other as rmw documents it (rig_nodes.nodes.graph.cross_host_env:
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, so no multicast, and ROS_STATIC_PEERS naming the other
side; the Fast DDS profile of env.sh, its 20 ms heartbeat, stays). Shown here: the samples
crossed the link (its byte counters); the final criteria and the bag equal those of a one-host
run; with 5 % of the
packets dropped at random on the link (iptables, both directions) RELIABLE delivers every
sample; with best-effort streams under the same loss every consumer reports exactly the samples
it did not get (counted here from the bag, independently of the nodes' bookkeeping).

Needs root, ``ip`` (network namespaces) and, for the loss cases, ``iptables``; skips elsewhere.
The namespaces are removed whatever happens.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from msgs_py import interfaces
from msgs_py.bags import INCOMPLETE_REASON_KEY, open_bag, read_bag
from msgs_py.cdr import decode_blocks
from msgs_py.topics import stage_of
from rig_nodes.nodes.graph import Graph, coordinated_domain_id, cross_host_env, twin_processes
from tests.conftest import SHORT_TEST_OVERRIDES

LOSS = 0.05  # probability that a packet on the link is dropped, each direction
# the link's two ends; the addresses exist only inside the two namespaces this test makes
SIM_IP, FAR_IP = "10.77.0.1", "10.77.0.2"
FINAL_TIMEOUT_S = 3.0  # the evaluator's wait for channels short of END (best-effort losses)


def _ip(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=True)


@dataclass(frozen=True)
class Link:
    sim_ns: str
    far_ns: str
    sim_if: str
    far_if: str


def _delete(names: list[str]) -> None:
    for ns in names:
        subprocess.run(["ip", "netns", "delete", ns], capture_output=True)  # takes its veth end along


@pytest.fixture(scope="module")
def link(request):
    """Two namespaces ("hosts") joined by a veth pair, loopback up in each."""
    if os.geteuid() != 0:
        pytest.skip("needs root to create network namespaces")
    # ip and iptables live in sbin, which a root shell's PATH may lack
    patch = pytest.MonkeyPatch()
    patch.setenv("PATH", os.pathsep.join([os.environ.get("PATH", ""), "/usr/sbin", "/sbin"]))
    request.addfinalizer(patch.undo)
    if shutil.which("ip") is None:
        pytest.skip("needs the `ip` command (iproute2)")
    tag = f"rt{os.getpid() % 100000}"
    lk = Link(f"{tag}sim", f"{tag}far", f"{tag}a", f"{tag}b")
    made = []
    try:
        for ns in (lk.sim_ns, lk.far_ns):
            _ip("netns", "add", ns)
            made.append(ns)
        _ip("link", "add", lk.sim_if, "netns", lk.sim_ns, "type", "veth", "peer", "name", lk.far_if,
            "netns", lk.far_ns)
        for ns, dev, address in ((lk.sim_ns, lk.sim_if, SIM_IP), (lk.far_ns, lk.far_if, FAR_IP)):
            _ip("-n", ns, "addr", "add", f"{address}/30", "dev", dev)
            _ip("-n", ns, "link", "set", dev, "up")
            _ip("-n", ns, "link", "set", "lo", "up")
    except subprocess.CalledProcessError as err:
        _delete(made)
        pytest.skip(f"cannot set up network namespaces: {err.stderr.strip()}")
    try:
        yield lk
    finally:
        _delete(made)


@pytest.fixture
def lossy(link):
    """LOSS random packet drop on the link, both directions (data one way, acknowledgements and
    repairs the other), for the length of one test."""
    if shutil.which("iptables") is None:
        pytest.skip("needs iptables for random packet drop (apt-get install iptables)")
    rules = [(link.sim_ns, link.sim_if), (link.far_ns, link.far_if)]
    rule = ["-m", "statistic", "--mode", "random", "--probability", str(LOSS), "-j", "DROP"]
    added = []
    try:
        for ns, dev in rules:
            subprocess.run(["ip", "netns", "exec", ns, "iptables", "-A", "INPUT", "-i", dev, *rule],
                           capture_output=True, text=True, check=True)
            added.append((ns, dev))
    except subprocess.CalledProcessError as err:
        for ns, dev in added:
            subprocess.run(["ip", "netns", "exec", ns, "iptables", "-D", "INPUT", "-i", dev, *rule],
                           capture_output=True)
        pytest.skip(f"iptables cannot drop packets here: {err.stderr.strip()}")
    yield link
    for ns, dev in added:
        subprocess.run(["ip", "netns", "exec", ns, "iptables", "-D", "INPUT", "-i", dev, *rule],
                       capture_output=True)


def _dropped(link: Link) -> int:
    """Packets the link's DROP rules have dropped so far (both ends)."""
    total = 0
    for ns in (link.sim_ns, link.far_ns):
        out = subprocess.run(["ip", "netns", "exec", ns, "iptables", "-L", "INPUT", "-v", "-x", "-n"],
                             capture_output=True, text=True).stdout
        total += sum(int(line.split()[0]) for line in out.splitlines() if "DROP" in line)
    return total


def _run_twin(out: Path, link: Link | None, reliability: str = "reliable") -> Path:
    """One short paced test; the simulator on the link's sim side, the rest on its far side
    (or everything on this host without ``link``). Returns the bag.

    ``reliability`` is that of the raw stream across the link (the simulator, the filter's and
    the recorder's subscriptions). The filtered stream stays reliable on its host: a
    best-effort stream loses samples there too under bursts (measured), and the evaluator must
    get exactly what the filter sent for its count to be checked against the filter's."""
    bag = out / "bag"
    with coordinated_domain_id() as domain:
        if link is None:
            sim = far = Graph(out / "logs", domain)
        else:
            sim = Graph(out / "logs", domain, peers=[FAR_IP], netns=link.sim_ns)
            far = Graph(out / "logs", domain, peers=[SIM_IP], netns=link.far_ns)
        _run_on(sim, far, bag, out, reliability)
    return bag


def _run_on(sim: Graph, far: Graph, bag: Path, out: Path, reliability: str) -> None:
    procs = twin_processes(bag, scenario="drop-3m05", test_id="netns", paced=True,
                           overrides=list(SHORT_TEST_OVERRIDES), report_path=out / "report.json",
                           evaluator_source="filtered")
    deadline = time.monotonic() + 90
    try:
        for proc in procs:
            params = {**proc.params, "reliability": reliability}
            if proc.name == "cfc_filter":
                params["output_reliability"] = "reliable"
            if proc.name == "evaluator":
                params["reliability"] = "reliable"
            if proc.name == "evaluator" and reliability == "best_effort":
                params["final_timeout"] = FINAL_TIMEOUT_S
            (sim if proc.name == "simulator" else far).start(proc.name, proc.package,
                                                               proc.executable, params)
        sim.wait(["simulator"], deadline)
        far.wait(["evaluator", "recorder"], deadline)
    finally:
        sim.stop()
        far.stop()


@pytest.fixture(scope="module")
def one_host(tmp_path_factory) -> Path:
    return _run_twin(tmp_path_factory.mktemp("one-host"), None)


def _criteria(bag: Path) -> dict[str, float | None]:
    contents = read_bag(bag)
    assert contents.criteria_final
    return {c["name"]: c["value"] for c in contents.criteria}


def _assert_equal_runs(bag: Path, reference: Path) -> None:
    ours, ref = read_bag(bag), read_bag(reference)
    assert ours.complete, ours.problems()
    assert ours.criteria_final and ours.criteria_completeness.complete
    for stage in ("raw", "filtered"):
        a, b = getattr(ours, stage), getattr(ref, stage)
        assert a.fs == b.fs and a.t0 == b.t0 and sorted(a.channels) == sorted(b.channels)
        for cid in b.channels:
            np.testing.assert_array_equal(a.channels[cid], b.channels[cid], err_msg=f"{stage} {cid}")
    assert _criteria(bag) == pytest.approx(_criteria(reference), rel=1e-12, nan_ok=True)


def _received_bytes(link: Link) -> int:
    """Bytes the far end of the link has received so far."""
    return int(subprocess.run(["ip", "netns", "exec", link.far_ns, "cat",
                               f"/sys/class/net/{link.far_if}/statistics/rx_bytes"],
                              capture_output=True, text=True, check=True).stdout)


def test_across_hosts_the_criteria_and_the_bag_equal_a_one_host_run(tmp_path, link, one_host):
    before = _received_bytes(link)
    bag = _run_twin(tmp_path, link)
    # the raw stream crossed the veth (not the shared memory both namespaces could reach)
    raw = read_bag(bag).raw
    assert _received_bytes(link) - before > sum(x.nbytes for x in raw.channels.values())
    _assert_equal_runs(bag, one_host)


def _raw_latency_ms(bag: Path) -> np.ndarray:
    """How late each raw block reached the recorder: its receive time less the time its last
    sample was acquired (the simulator publishes a block then; both clocks are this machine's).
    A repaired block arrives late by its repair time."""
    late = []
    with open_bag(bag) as reader:
        for conn, log_ns, raw in reader.messages():
            if conn.msgtype == interfaces.SAMPLE_BLOCK and stage_of(conn.topic) == "raw":
                blocks, stamp_ns, _, _ = decode_blocks(raw, False)
                late.append((log_ns - stamp_ns) * 1e-6 - blocks[0].data.size / blocks[0].sample_rate * 1e3)
    return np.asarray(late)


def test_reliable_streams_deliver_every_sample_through_5_percent_packet_loss(tmp_path, lossy,
                                                                               one_host):
    before = _dropped(lossy)
    bag = _run_twin(tmp_path, lossy)
    dropped = _dropped(lossy) - before
    late, base = _raw_latency_ms(bag), _raw_latency_ms(one_host)
    print(f"\nreliable, {LOSS:.0%} random packet drop: {dropped} packets dropped, 0 samples lost; "
          f"raw blocks reach the recorder {np.median(late):.1f} ms late in the median, "
          f"{late.max():.0f} ms at worst (one host: {np.median(base):.1f} / {base.max():.0f} ms)")
    assert dropped > 0  # the link did lose packets
    _assert_equal_runs(bag, one_host)


def _received(bag: Path) -> tuple[dict[str, dict[str, set[int]]], int, int]:
    """Sample indices in the bag per stage and channel, counted straight from its messages
    (not with the nodes' StreamProgress), and the first index ARMED names and END's."""
    got: dict[str, dict[str, set[int]]] = {"raw": {}, "filtered": {}}
    first = end = None
    with open_bag(bag) as reader:
        for conn, _, raw in reader.messages():
            if conn.msgtype in (interfaces.SAMPLE_BLOCK, interfaces.SAMPLE_FRAME):
                for b in decode_blocks(raw, conn.msgtype == interfaces.SAMPLE_FRAME)[0]:
                    got[stage_of(conn.topic)].setdefault(b.channel_id, set()).update(
                        range(b.first_index, b.first_index + b.data.size))
            elif conn.msgtype == interfaces.TEST_EVENT:
                msg = reader.deserialize(raw, conn.msgtype)
                if msg.event == 3:  # END: one past the last sample
                    end = int(msg.sample_index)
                elif msg.event == 0 and msg.first_sample_known:  # ARMED
                    first = int(msg.first_sample_index)
    return got, first, end


def _filter_reported(bag: Path) -> dict[str, int]:
    """The filter's final status on /diagnostics (recorded in the bag): samples lost per channel."""
    with open_bag(bag) as reader:
        conns = [c for c in reader.connections if c.msgtype == interfaces.DIAGNOSTIC_ARRAY]
        for _conn, _, raw in reader.messages(connections=conns):
            for status in reader.deserialize(raw, interfaces.DIAGNOSTIC_ARRAY).status:
                if status.name == "/cfc_filter" and status.message.startswith("raw samples of"):
                    values = {kv.key: kv.value for kv in status.values}
                    return {k.removeprefix("lost/"): int(v) for k, v in values.items()
                            if k.startswith("lost/")}
    raise AssertionError("the filter's final status is not in the bag")


def test_best_effort_consumers_report_exactly_the_samples_they_missed(tmp_path, lossy, one_host):
    """Every sample the link drops stays lost; each consumer counts exactly those it lacks."""
    bag = _run_twin(tmp_path, lossy, reliability="best_effort")
    reference = read_bag(one_host)
    start = round(reference.raw.t0 * reference.raw.fs)  # the DAQ's first sample, every channel
    got, armed_first, end = _received(bag)
    assert armed_first == start and end == start + reference.raw.n_samples
    channels = sorted(reference.raw.channels)
    # truth: what the recorder's bag lacks, per stage and channel, from the test's start to END
    truth = {stage: {c: (end - start) - len({i for i in got[stage].get(c, ()) if start <= i < end})
                     for c in channels} for stage in ("raw", "filtered")}
    lost_raw, lost_filtered = sum(truth["raw"].values()), sum(truth["filtered"].values())
    # the recorder: its own streams (raw across the link, filtered from the filter beside it)
    reason = read_bag(bag).custom.get(INCOMPLETE_REASON_KEY, "")
    recorder = {stage: int(m.group(1)) if (m := re.search(rf":{stage}: (\d+) samples missing", reason))
                else 0 for stage in ("raw", "filtered")}
    # the filter: the raw samples it missed (its output carries the same holes)
    filter_lost = {c: _filter_reported(bag).get(c, 0) for c in channels}
    # the evaluator: report.json
    evaluator = json.loads((tmp_path / "report.json").read_text())
    print(f"\nbest effort, {LOSS:.0%} random packet drop: raw samples missing from the bag "
          f"{lost_raw} (recorder reports {recorder['raw']}); filtered {lost_filtered} (filter "
          f"reports {sum(filter_lost.values())} raw lost, evaluator {evaluator['lost_samples']}, "
          f"recorder {recorder['filtered']})")
    assert lost_raw > 0 and lost_filtered > 0  # the link lost samples both consumers needed
    assert recorder == {"raw": lost_raw, "filtered": lost_filtered}
    # the evaluator takes the filter's output reliably: it lacks exactly what the filter lacked,
    # counted from the filtered stream's indices and END, apart from the filter's own count
    assert {c: evaluator["lost_by_channel"].get(c, 0) for c in channels} == filter_lost
    # the recorder takes the filtered stream best-effort: at least the filter's holes
    assert all(truth["filtered"][c] >= filter_lost[c] for c in channels)
    assert evaluator["verdict"] == "incomplete" and evaluator["complete"] is False


def test_crossing_hosts_is_an_explicit_option_with_checked_peers(rigtwin, tmp_path, ros_domain,
                                                                monkeypatch):
    """`rigtwin demo --cross-host PEERS` adds the named unicast peers to local-host discovery;
    a peer that is not an address is one line and exit 2, before anything runs. The user's own
    Fast DDS profile stays in effect, and peers set in the shell never leak into a local graph."""
    rigtwin("demo", "--out", tmp_path / "run", "--cross-host", "lab-pc").assert_one_line_error(
        "peer 'lab-pc' is not an IPv4 address")
    assert not (tmp_path / "run").exists()
    assert cross_host_env(["10.77.0.2", "10.77.0.6"])["ROS_STATIC_PEERS"] == "10.77.0.2;10.77.0.6"
    monkeypatch.setenv("FASTRTPS_DEFAULT_PROFILES_FILE", "/lab/our-dds.xml")
    monkeypatch.setenv("ROS_STATIC_PEERS", "192.0.2.7")
    local = Graph(Path("logs")).env()
    assert local["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST" and "ROS_STATIC_PEERS" not in local
    cross = Graph(Path("logs"), peers=["10.77.0.2"]).env()
    assert cross["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert cross["ROS_STATIC_PEERS"] == "10.77.0.2"
    assert cross["FASTRTPS_DEFAULT_PROFILES_FILE"] == "/lab/our-dds.xml"
    assert local["ROS_DOMAIN_ID"] == cross["ROS_DOMAIN_ID"] == str(ros_domain)
    udp = Graph(Path("logs"), udp_only=True).env()  # no shared memory: the subnet range
    assert udp["FASTDDS_BUILTIN_TRANSPORTS"] == "UDPv4" and "ROS_STATIC_PEERS" not in udp
    assert udp["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
    with pytest.raises(ValueError, match="udp_only is for one host"):
        Graph(Path("logs"), peers=["10.77.0.2"], udp_only=True)
