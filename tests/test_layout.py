"""The package's module graph: a folder per pipeline stage, each importing only the stages
below it; no import cycles; nothing below the CLI imports it.

Edges are every import statement of the package's own modules, at any depth (function-level
imports included) plus ``importlib.import_module`` calls with a literal name, resolved to
the package's modules. Implicit imports of parent packages are not edges (Python runs a
parent's ``__init__`` first by construction, so counting them would make every submodule a
cycle with its package).
"""

from __future__ import annotations

import ast
from pathlib import Path

from conftest import REPO

PACKAGE = "motorider_pin"
#: The pipeline's stages, lowest first: a module may import its own stage and those below.
#: ``base`` holds the shared utilities (errors, atomic output, number and file formats); the
#: package's ``__init__`` (the public facade) sits above what it exports, below what uses it.
STAGES = (
    "base", "rider", "tyres", "params", "description", "model", "dynamics", "stability",
    "control", "simulation", "facade", "viz", "studies", "sweep", "cli",
)
BASE = ("errors", "io", "formats")
#: The only imports of a higher stage: a result's ``plot`` method hands off to the plotting
#: module, imported inside the method when a plot is asked for (as python-control's
#: ``TimeResponseData.plot`` does), so that results plot themselves while nothing below viz/
#: loads Matplotlib.
HAND_OFFS = {
    (f"{PACKAGE}.stability.eigen_sweep", f"{PACKAGE}.viz.plots"),
    (f"{PACKAGE}.simulation.result", f"{PACKAGE}.viz.plots"),
}
#: Limits of the layout (issue "one law, one home"): top-level modules and folders of the
#: package, and levels of the import graph between them.
MAX_ROOMS = 18
MAX_LEVELS = 11


def _modules() -> dict[str, tuple[Path, bool]]:
    out = {}
    for path in sorted((REPO / PACKAGE).rglob("*.py")):
        parts = list(path.relative_to(REPO).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        if is_package:
            parts = parts[:-1]
        out[".".join(parts)] = (path, is_package)
    return out


def _imports() -> dict[str, set[str]]:
    modules = _modules()
    edges: dict[str, set[str]] = {name: set() for name in modules}
    for name, (path, is_package) in modules.items():
        here = name.split(".") if is_package else name.split(".")[:-1]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = here[: len(here) - node.level + 1] if node.level else []
                module = ".".join(base + ([node.module] if node.module else []))
                targets = [module] + [f"{module}.{alias.name}" for alias in node.names]
            elif (
                isinstance(node, ast.Call)
                and getattr(node.func, "attr", getattr(node.func, "id", "")) == "import_module"
                and node.args
                and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, str)
            ):
                targets = [node.args[0].value]
            edges[name].update(t for t in targets if t in modules and t != name)
    # A hand-off (HAND_OFFS) is a call-time import of a higher stage, not a dependency of the
    # module: it is checked by test_hand_offs_are_function_level_only, not drawn as an edge.
    for source, target in HAND_OFFS:
        edges[source].discard(target)
    return edges


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def _stage(module: str) -> str:
    parts = module.split(".")
    if len(parts) == 1:
        return "facade"
    top = parts[1]
    if top in BASE:
        return "base"
    assert top in STAGES, f"{module}: not in a stage folder (tests/test_layout.py STAGES)"
    return top


def _rooms() -> set[str]:
    return {m.split(".")[1] for m in _modules() if "." in m}


def test_every_module_is_in_a_stage():
    assert not [m for m in _modules() if "." in m and m.split(".")[1] not in (*STAGES, *BASE)]
    assert len(_rooms()) <= MAX_ROOMS, sorted(_rooms())


def _upward(edges: dict[str, set[str]]) -> list[str]:
    rank = {s: i for i, s in enumerate(STAGES)}
    return sorted(
        f"{source} ({_stage(source)}) -> {target} ({_stage(target)})"
        for source, targets in edges.items()
        for target in targets
        if rank[_stage(target)] > rank[_stage(source)]
    )


def test_stages_import_only_stages_below():
    assert _upward(_imports()) == []


def test_hand_offs_are_function_level_only():
    """A hand-off is an import inside a function, never at module level, and it exists."""
    for source, target in HAND_OFFS:
        path = _modules()[source][0]
        text = path.read_text(encoding="utf-8")
        assert f"from {target} import" in text, (source, target)
        top = ast.parse(text).body
        names = {a.name for n in top if isinstance(n, ast.Import) for a in n.names} | {
            n.module for n in top if isinstance(n, ast.ImportFrom)
        }
        assert target not in names, source


def test_import_levels():
    """The longest chain of imports between the package's top-level rooms."""
    room = {m: (m.split(".")[1] if "." in m else "__init__") for m in _modules()}
    edges: dict[str, set[str]] = {}
    for source, targets in _imports().items():
        edges.setdefault(room[source], set()).update(
            room[t] for t in targets if room[t] != room[source]
        )
    depth: dict[str, int] = {}

    def level(r: str) -> int:
        if r not in depth:
            depth[r] = 1 + max((level(t) for t in edges.get(r, ())), default=0)
        return depth[r]

    assert max(level(r) for r in edges) <= MAX_LEVELS, depth


def test_the_stage_check_sees_an_upward_import():
    # The checker itself: the model importing the dynamics is upward, the reverse is not.
    model, reduced = f"{PACKAGE}.model.vehicle", f"{PACKAGE}.dynamics.reduced"
    assert _upward({model: {reduced}}) == [f"{model} (model) -> {reduced} (dynamics)"]
    assert _upward({reduced: {model}, f"{PACKAGE}.cli.main": {f"{PACKAGE}.io"}}) == []


def test_no_import_cycles():
    assert _cycles(_imports()) == []


def test_nothing_below_the_cli_imports_it():
    cli = f"{PACKAGE}.cli"
    upward = sorted(
        f"{source} -> {target}"
        for source, targets in _imports().items()
        if not (source == cli or source.startswith(cli + "."))
        for target in targets
        if target == cli or target.startswith(cli + ".")
    )
    assert upward == []


def test_the_graph_sees_function_level_imports():
    # The checker itself: an import inside a function (cli's lazy plotting) is an edge.
    assert f"{PACKAGE}.viz.plots" in _imports()[f"{PACKAGE}.cli.eigen"]


#: The project's limit on a function's length (argument tables aside: none is longer now).
MAX_FUNCTION_LINES = 80


def test_no_function_over_80_lines():
    long = [
        f"{name}:{node.lineno} {node.name} ({node.end_lineno - node.lineno + 1} lines)"
        for name, (path, _) in _modules().items()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
        and node.end_lineno - node.lineno + 1 > MAX_FUNCTION_LINES
    ]
    assert not long, "functions over 80 lines: " + "; ".join(long)
