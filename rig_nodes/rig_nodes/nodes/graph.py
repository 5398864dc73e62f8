"""The twin graph's node parameters, and starting nodes as separate processes the way `ros2 run`
finds the executables: the ament index names the package's prefix, and the executable is
<prefix>/lib/<pkg>/<exe>."""
from __future__ import annotations

import contextlib
import itertools
import os
import random
import signal
import subprocess
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from ipaddress import IPv4Address
from pathlib import Path

import yaml

from msgs_py.errors import InputError
from msgs_py.runs import new_run_id

# a node that ends by itself first waits until its last report has reached the recorder, and
# until the recorder of its run says it holds it (another graph's recorder on the same domain,
# of the same name, would count as a matched subscription too)
RECORDER_REPORT_SUBSCRIPTIONS = 1


def twin_parameters(bag: Path, *, transport: str = "blocks", comparator: bool = False,
                    viewers: int = 0, evaluator_source: str = "raw",
                    run_id: str | None = None) -> dict[str, dict]:
    """Parameters of the twin's nodes by name (recorder, evaluator, cfc_filter, simulator and,
    with ``comparator``, the comparator), for processes and in-process alike: the simulator
    starts once the filter, the evaluator (which filters each criterion's channels at its own
    class) and the recorder take its raw stream, the recorder the filtered one, and the END
    event reaches the filter, the evaluator, the recorder (and the comparator); the recorder
    closes the bag once both stages have reached END. ``viewers``: nodes outside the twin that take every stream too (a
    Foxglove view): the simulator waits for them as well, or it could start before the filter
    is there, and the evaluator's final report waits until they are matched too, or the
    evaluator could end before a viewer has discovered it and the viewer never get the final
    report. ``evaluator_source`` "filtered": the evaluator takes the filter's stage instead
    (its criteria then at that stage's class). Every node gets the run's id (``run_id``, a
    fresh one by default): another graph on the same ROS domain is then foreign traffic to it."""
    on_raw = evaluator_source == "raw"
    run = {"run_id": run_id or new_run_id()}
    final_report = {"exit_when_done": True, "await_receipt": True,
                    "report_subscribers": RECORDER_REPORT_SUBSCRIPTIONS}
    twin = {
        "recorder": {"output": str(bag), "stop_after_final": True,
                     "expect_stages": ["raw", "filtered"], "wait_for_comparison": comparator},
        "evaluator": {**final_report, "source": evaluator_source,
                      "report_subscribers": RECORDER_REPORT_SUBSCRIPTIONS + viewers},
        "cfc_filter": {"transport": transport},
        "simulator": {"transport": transport, "wait_for_subscribers": 2 + on_raw + viewers,
                      "wait_for_filtered_subscribers": 2 - on_raw + viewers,
                      "wait_for_event_subscribers": 3 + int(comparator) + viewers,
                      # counts alone are met by another graph's nodes on the same domain
                      "expect_consumers": ["/recorder", "/evaluator", "/cfc_filter"]
                      + (["/comparator"] if comparator else [])},
    }
    if comparator:  # its reference side is the run's too: the player replays it as part of it
        twin["comparator"] = {**final_report, "reference_run_id": run["run_id"]}
    return {name: {**params, **run} for name, params in twin.items()}


@dataclass(frozen=True)
class Process:
    """One node of a graph: a name, the `ros2 run` package and executable, its parameters."""

    name: str
    package: str
    executable: str
    params: dict


def twin_processes(bag: Path, *, scenario: str, test_id: str, paced: bool = True,
                   transport: str = "blocks", overrides: list[str] | None = None,
                   reference: Path | None = None, report_dir: Path | None = None,
                   report_path: Path | None = None, foxglove_port: int | None = None,
                   viewers: int = 0, start_delay: float = 0.5,
                   evaluator_source: str = "raw", run_id: str | None = None) -> list[Process]:
    """The whole twin graph of one test, in start order (the simulator last), for `rigtwin demo`
    and `ros2 launch rig_nodes twin.launch.py` alike: recorder, (comparator + bag player
    against ``reference``), evaluator (criteria at their standards' classes), CFC filter
    (CFC 180), (Foxglove view), simulator.
    ``viewers``: Foxglove views (or other nodes taking every stream) started apart. Every
    node is of one run, ``run_id`` (a fresh one by default); the player replays the reference
    as part of it."""
    compare = reference is not None
    viewers += foxglove_port is not None
    run_id = run_id or new_run_id()
    twin = twin_parameters(bag, transport=transport, comparator=compare, viewers=viewers,
                           evaluator_source=evaluator_source, run_id=run_id)
    procs = [Process("recorder", "rig_nodes", "recorder", twin["recorder"])]
    if compare:
        procs += [
            Process("comparator", "rig_nodes", "comparator",
                    {**twin["comparator"], "report_dir": str(report_dir or "")}),
            Process("player", "rig_nodes", "player",
                    {"bag": str(Path(reference).resolve()), "namespace": "ref",
                     "rate": 1.0 if paced else 0.0, "wait_for_subscribers": 1,
                     "stages": ["filtered"], "run_id": run_id})]
    procs += [Process("evaluator", "rig_nodes", "evaluator",
                      {**twin["evaluator"], "report_path": str(report_path or "")}),
              Process("cfc_filter", "rig_nodes", "cfc_filter", {**twin["cfc_filter"], "cfc": 180})]
    if foxglove_port is not None:
        procs.append(Process("foxglove_view", "rig_nodes", "foxglove_view",
                             {"port": int(foxglove_port), "exit_when_done": False,
                              "run_id": run_id}))
    procs.append(Process("simulator", "sim_nodes", "simulator",
                         {**twin["simulator"], "scenario": scenario, "paced": paced,
                          "test_id": test_id, "start_delay": start_delay,
                          "overrides": list(overrides or []) or [""]}))
    return procs


def executable(package: str, name: str) -> Path:
    """Resolve PKG EXE exactly like ros2run: ament index → prefix → lib/PKG/EXE."""
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        prefix = Path(get_package_prefix(package))
    except PackageNotFoundError:
        raise FileNotFoundError(f"package {package!r} is not in the ament index "
                                "(is env.sh sourced and the workspace built?)") from None
    path = prefix / "lib" / package / name
    if not os.access(path, os.X_OK):
        raise FileNotFoundError(f"no executable {name!r} in {prefix / 'lib' / package}")
    return path


DOMAIN_ENV = "ROS_DOMAIN_ID"
# the largest domain id Fast DDS can map to UDP ports (its port formula passes 65535 above it)
MAX_DOMAIN_ID = 232


def user_domain_id() -> int | None:
    """The ROS_DOMAIN_ID the user set (None: not set, or empty); ValueError, one line, if it is not
    a domain id."""
    text = os.environ.get(DOMAIN_ENV, "").strip()
    if not text:
        return None
    if not text.isdigit() or int(text) > MAX_DOMAIN_ID:
        raise InputError(f"{DOMAIN_ENV}={text!r} is not a ROS domain id (0..{MAX_DOMAIN_ID})")
    return int(text)


@contextlib.contextmanager
def coordinated_domain_id() -> Iterator[int]:
    """A domain id (1..100) that no other run or test on this host holds while the context lasts:
    ros-domain-coordinator's reservation (a bound local port per domain, the mechanism
    launch_testing uses), tried from a random start so that runs that do not coordinate (another
    tool's fixed domain) are not always met on the same one."""
    from domain_coordinator import domain_id

    tries = itertools.count(random.randrange(100))
    reservation = domain_id(selector=lambda: next(tries) % 100 + 1)
    try:
        domain = reservation.__enter__()
    except RuntimeError:
        raise RuntimeError("no free ROS domain id on this host (1..100 are all held by other "
                           f"runs); set {DOMAIN_ENV} to choose one") from None
    try:
        yield domain
    finally:
        # never thrown into the reservation: it would take an OSError of ours for a busy port
        reservation.__exit__(None, None, None)


def cross_host_env(peers: Sequence[str]) -> dict[str, str]:
    """The discovery settings of a graph that crosses hosts, as ROS 2 documents them: discovery on
    this host (no multicast: rmw_fastrtps clears the multicast locators) plus unicast discovery of
    the named ``peers`` (IPv4 addresses of the other hosts) through ROS_STATIC_PEERS. Everything
    else stays as the user set it, their FASTRTPS_DEFAULT_PROFILES_FILE included (env.sh's
    default is config/fastdds.xml, the 20 ms heartbeat)."""
    if not peers:
        raise InputError("--cross-host needs at least one peer address")
    for peer in peers:
        try:
            IPv4Address(peer)
        except ValueError:
            raise InputError(f"peer {peer!r} is not an IPv4 address") from None
    return {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_STATIC_PEERS": ";".join(peers)}


# A participant SIGKILLed leaves its shared-memory port behind; the next one of the same
# participant id finds it unhealthy, removes it and creates a new one, while the writers that
# had the old one mapped go on writing into it (Fast DDS 2.14's SharedMemGlobal::open_port; the
# defect eProsima/Fast-DDS#4728 proposed to mend; #5053 and #5469 report it). UDP ports are the
# kernel's: a new socket gets what is sent to the port. rmw_fastrtps adds shared memory to every
# participant of the LOCALHOST range, so only the subnet range drops it.
UDP_ONLY_ENV = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET", "FASTDDS_BUILTIN_TRANSPORTS": "UDPv4"}


def _restart_marker(name: str) -> str:
    return f"--- {name} restarted ---\n"


@dataclass
class Graph:
    """Processes of one run, all on one ROS domain with discovery kept on the local host, or,
    given cross-host ``peers`` (cross_host_env), discovering those peers by unicast too.
    ``netns``: a network namespace to start the processes in (``ip netns exec``; tests that stand
    two hosts up on one machine). ``udp_only``: Fast DDS's UDPv4 transport alone, discovery on
    the subnet (rmw_fastrtps gives every LOCALHOST participant shared memory too, and Fast DDS
    2.14's shared memory can leave a node restarted right after a SIGKILL deaf to the nodes that
    wrote to its predecessor: :data:`UDP_ONLY_ENV`).

    The domain: ``domain_id`` if given; else the ROS_DOMAIN_ID the user set; else a coordinated
    one (coordinated_domain_id), held until ``stop()``."""

    log_dir: Path
    domain_id: int | None = None
    procs: dict[str, subprocess.Popen] = field(default_factory=dict)
    peers: Sequence[str] | None = None
    netns: str | None = None
    udp_only: bool = False
    _reservation: contextlib.ExitStack = field(default_factory=contextlib.ExitStack, init=False,
                                               repr=False)
    _discovery: dict[str, str] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        if self.domain_id is None:
            self.domain_id = user_domain_id()
        if self.domain_id is None:
            self.domain_id = self._reservation.enter_context(coordinated_domain_id())
        if self.udp_only and self.peers is not None:
            raise ValueError("a graph across hosts takes rmw_fastrtps's localhost transports; "
                             "udp_only is for one host")
        self._discovery = (cross_host_env(self.peers) if self.peers is not None
                           else UDP_ONLY_ENV if self.udp_only
                           else {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"})

    def env(self) -> dict[str, str]:
        env = dict(os.environ)
        env[DOMAIN_ENV] = str(self.domain_id)
        env.pop("ROS_STATIC_PEERS", None)  # only the peers named for this graph
        env.update(self._discovery)
        env.pop("ROS_LOCALHOST_ONLY", None)
        env["PYTHONUNBUFFERED"] = "1"
        return env

    def start(self, name: str, package: str, exe: str, params: dict) -> subprocess.Popen:
        self.log_dir.mkdir(parents=True, exist_ok=True)
        params_file = self.log_dir / f"{name}.params.yaml"
        params_file.write_text(yaml.safe_dump({"/**": {"ros__parameters": params}}))
        # a node restarted in this graph appends to its predecessor's log, which holds how that
        # one ended
        restarted = name in self.procs
        with open(self.log_dir / f"{name}.log", "ab" if restarted else "wb") as log:
            if restarted:
                log.write(_restart_marker(name).encode())
                log.flush()  # before the child's own handle writes
            wrap = ["ip", "netns", "exec", self.netns] if self.netns else []
            proc = subprocess.Popen([*wrap, str(executable(package, exe)), "--ros-args", "--params-file",
                                     str(params_file)], env=self.env(), stdout=log,
                                    stderr=subprocess.STDOUT, start_new_session=True)
        self.procs[name] = proc
        return proc

    def wait(self, names: list[str], deadline: float) -> None:
        """Wait for the named processes to exit by themselves; raise on failure or time-out."""
        for name in names:
            proc = self.procs[name]
            try:
                code = proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                raise TimeoutError(f"{name} did not finish in time; its last log line: "
                                   f"{self.last_log_line(name)}") from None
            if code != 0:
                raise self._failure(name, code)

    def check(self) -> None:
        """Raise, as :meth:`wait` does, if a process has already exited with an error (a watch
        loop then stops at once, not at its time-out)."""
        for name, proc in self.procs.items():
            code = proc.poll()
            if code not in (None, 0):
                raise self._failure(name, code)

    def _failure(self, name: str, code: int) -> Exception:
        if _disk_full(self.log_dir):  # its log may be empty: the disk took nothing more
            # the system refused the graph's files (exit 2, as for a file it cannot open)
            return OSError(f"the disk mounted at {_mount_point(self.log_dir)} is full "
                           f"(no space left on device): the graph could not write its "
                           f"bag, reports and logs in {self.log_dir.parent} ({name} "
                           f"stopped with code {code})")
        return RuntimeError(f"{name} exited with code {code}: {self.last_log_line(name)}")

    def last_log_line(self, name: str) -> str:
        """The last line the current process of ``name`` wrote (not a predecessor's)."""
        text = (self.log_dir / f"{name}.log").read_text(errors="replace")
        lines = text.rpartition(_restart_marker(name))[2].strip().splitlines()
        return lines[-1] if lines else "(no output)"

    def stop(self, grace_s: float = 5.0) -> None:
        """SIGINT every process still running (nodes finalise on it), then SIGKILL stragglers;
        then release the domain's reservation."""
        running = [p for p in self.procs.values() if p.poll() is None]
        for p in running:
            p.send_signal(signal.SIGINT)
        deadline = time.monotonic() + grace_s
        for p in running:
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self._reservation.close()


# less free space than this under the output folder counts as a full disk (a bag chunk is
# 64 KiB: not even one more fits)
FULL_DISK_BYTES = 64 * 1024


def _disk_full(folder: Path) -> bool:
    try:
        fs = os.statvfs(folder)
    except OSError:
        return False
    return fs.f_bavail * fs.f_frsize < FULL_DISK_BYTES


def _mount_point(path: Path) -> Path:
    path = path.resolve()
    while not os.path.ismount(path) and path != path.parent:
        path = path.parent
    return path
