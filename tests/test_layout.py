"""The layers hold: cores import without ROS, no import circles, imports point down the layers.

Layers, bottom up: msgs_py (catalogue, codecs, bag I/O) < msgs_py.ros (ROS runtime);
sim_nodes.solver < sim_nodes (simulator node); rig_nodes.core < rig_nodes.report <
rig_nodes.nodes < rig_nodes.cli. A module may import its own layer and the layers below it.
"""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = {"msgs_py": ROOT / "msgs_py", "sim_nodes": ROOT / "sim_nodes", "rig_nodes": ROOT / "rig_nodes"}
# Modules that hold the ROS runtime; everything else must import with rclpy unavailable.
ROS_LAYERS = ("msgs_py.ros", "sim_nodes.simulator_node", "rig_nodes.nodes")
# The process-graph helper starts executables; it imports no rclpy, so it is held to that too.
ROS_FREE_IN_NODES = ("rig_nodes.nodes.graph",)
# Lower number = lower layer: an import may only go to the same or a lower rank.
RANKS = (("msgs_py.ros", 1), ("msgs_py", 0), ("sim_nodes.solver", 2), ("sim_nodes", 5),
         ("rig_nodes.core", 3), ("rig_nodes.report", 4), ("rig_nodes.nodes", 5),
         ("rig_nodes.cli", 6))


def _modules() -> dict[str, Path]:
    found = {}
    for package, root in PACKAGES.items():
        for path in sorted((root / package).rglob("*.py")):
            parts = list(path.relative_to(root).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            elif parts[-1] == "__main__":
                continue
            found[".".join(parts)] = path
    return found


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """Every project module ``name`` imports, at any depth of its code (lazy imports too)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base
                       for a in node.names]
        else:
            continue
        out.update(t for t in targets if t in MODULES and t != name)
    return out


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _rank(module: str) -> int:
    return next(rank for prefix, rank in RANKS if module == prefix or module.startswith(prefix + "."))


def _is_ros_runtime(module: str) -> bool:
    if module in ROS_FREE_IN_NODES:
        return False
    return any(module == p or module.startswith(p + ".") for p in ROS_LAYERS)


def test_every_module_is_placed_in_a_layer():
    for module in MODULES:
        if module in PACKAGES:
            continue
        _rank(module)


def test_imports_point_down_the_layers():
    wrong = [f"{a} -> {b}" for a, targets in GRAPH.items() for b in targets
             if a not in PACKAGES and b not in PACKAGES and _rank(b) > _rank(a)]
    assert not wrong, wrong


def test_no_node_imports_the_command_line():
    wrong = [f"{a} -> {b}" for a, targets in GRAPH.items() if a.startswith("rig_nodes.nodes")
             for b in targets if b.startswith("rig_nodes.cli")]
    assert not wrong, wrong


def test_no_import_circles():
    state: dict[str, int] = {}
    cycles = []

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(GRAPH[node]):
            if state.get(nxt) == 1:
                cycles.append(" -> ".join(stack[stack.index(nxt):] + [nxt]))
            elif nxt not in state:
                visit(nxt, stack + [nxt])
        state[node] = 2

    for module in sorted(GRAPH):
        if module not in state:
            visit(module, [module])
    assert not cycles, cycles


def test_the_graph_sees_imports():
    # guards the checks above against passing on an empty graph
    assert "rig_nodes.core.criteria" in GRAPH["rig_nodes.report.json_report"]
    assert "msgs_py.ros.runtime" in GRAPH["rig_nodes.nodes.filter"]
    assert _is_ros_runtime("rig_nodes.nodes.filter") and not _is_ros_runtime("rig_nodes.core.cfc")


BLOCK_ROS = """
import importlib, sys
class _NoRos:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {"rclpy", "rigtwin_interfaces", "diagnostic_msgs", "rcl_interfaces",
                                  "builtin_interfaces", "std_msgs"}:
            raise ImportError(f"{name} is not available to the cores")
sys.meta_path.insert(0, _NoRos())
for name in sys.argv[1:]:
    importlib.import_module(name)
"""


def test_cores_import_with_rclpy_unavailable():
    cores = sorted(m for m in MODULES if not _is_ros_runtime(m))
    assert "rig_nodes.core.cfc" in cores and "msgs_py.bags" in cores and "rig_nodes.cli.main" in cores
    proc = subprocess.run([sys.executable, "-c", BLOCK_ROS, *cores], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]


@pytest.mark.parametrize("module", ["rig_nodes.nodes.filter", "msgs_py.ros.runtime"])
def test_the_block_really_blocks_ros(module):
    proc = subprocess.run([sys.executable, "-c", BLOCK_ROS, module], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode != 0 and "not available to the cores" in proc.stderr
