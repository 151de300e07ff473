"""The import graph of pugu/ holds to the layers docs/architecture.md declares.

The layer table is read from the "Layers" section of docs/architecture.md
(first row the bottom layer), and the graph is built from the source with
`ast`: every import counts, at module level, inside functions and under
``TYPE_CHECKING``, with relative imports resolved. A module importing its own
parent package is left out, as ``../shared/tools/import_cycles.py`` does.
"""

from __future__ import annotations

import ast
import graphlib
import re
from collections.abc import Iterator, Mapping
from pathlib import Path

import pytest

from pugu import display

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "pugu"
ARCHITECTURE = ROOT / "docs" / "architecture.md"
SECTION = re.compile(r"^## Layers\n(.*?)^## ", re.S | re.M)
ROW = re.compile(r"^\|([^|]*)\|([^|]*)\|", re.M)
NAME = re.compile(r"`([\w.]+)`")
NOT_THERE_YET = {"pugu.fast"}
"""Names the table may give before their package exists (then claim nothing)."""

Layers = list[tuple[str, list[str]]]
Graph = dict[str, set[str]]


def read_layers(text: str) -> Layers:
    """The (layer, names) rows of the Layers table, bottom layer first."""
    section = SECTION.search(text)
    assert section, "docs/architecture.md has no '## Layers' section"
    rows = []
    for layer, modules in ROW.findall(section.group(1)):
        names = NAME.findall(modules)
        if names:
            rows.append((layer.strip(), names))
    return rows


def module_files(package: Path) -> dict[str, Path]:
    """Every module of `package` by dotted name (a package by its own name)."""
    modules = {}
    for path in sorted(package.rglob("*.py")):
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        modules[".".join(parts)] = path
    return modules


def _known(name: str, modules: Mapping[str, Path]) -> str | None:
    """The longest prefix of dotted `name` that is a module, if any."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def _base(module: str, node: ast.ImportFrom, modules: Mapping[str, Path]) -> str:
    """The absolute module name a ``from ... import`` statement starts at."""
    if not node.level:
        return node.module or ""
    here = module.split(".")
    if modules[module].name != "__init__.py":
        here.pop()
    here = here[: len(here) - (node.level - 1)]
    return ".".join([*here, *([node.module] if node.module else [])])


def imported(
    module: str, node: ast.Import | ast.ImportFrom, modules: Mapping[str, Path]
) -> Iterator[str]:
    """The modules of the package that one import statement imports."""
    if isinstance(node, ast.Import):
        names = [alias.name for alias in node.names]
    else:
        base = _base(module, node, modules)
        names = [base, *(f"{base}.{alias.name}" for alias in node.names)]
    for name in names:
        found = _known(name, modules)
        if found is not None:
            yield found


def import_graph(package: Path) -> Graph:
    """Each module's imports of other modules, its own parents left out."""
    modules = module_files(package)
    graph: Graph = {name: set() for name in modules}
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import | ast.ImportFrom):
                for target in imported(name, node, modules):
                    if target != name and not name.startswith(target + "."):
                        graph[name].add(target)
    return graph


def _claims(name: str, module: str) -> bool:
    if name.endswith(".__init__"):
        return module == name.removesuffix(".__init__")
    return module == name or module.startswith(name + ".")


def layer_of(module: str, layers: Layers) -> int | None:
    """The row whose most specific name claims `module`, or None."""
    claims = [
        (len(name), row)
        for row, (_, names) in enumerate(layers)
        for name in names
        if _claims(name, module)
    ]
    return max(claims)[1] if claims else None


@pytest.fixture(scope="module")
def layers() -> Layers:
    return read_layers(ARCHITECTURE.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def graph() -> Graph:
    return import_graph(PACKAGE)


def test_the_table_names_each_module_once(layers: Layers) -> None:
    names = [name for _, row in layers for name in row]
    assert len(layers) >= 10 and len(names) == len(set(names))


def test_every_module_is_claimed_by_a_layer(layers: Layers, graph: Graph) -> None:
    unclaimed = sorted(m for m in graph if layer_of(m, layers) is None)
    assert unclaimed == [], "add them to the Layers table of docs/architecture.md"


def test_there_is_no_import_circle(graph: Graph) -> None:
    try:
        graphlib.TopologicalSorter(graph).prepare()
    except graphlib.CycleError as circle:
        pytest.fail(f"import circle: {' -> '.join(circle.args[1])}")


def test_imports_go_down_the_layers(layers: Layers, graph: Graph) -> None:
    upward = []
    for module, targets in sorted(graph.items()):
        row = layer_of(module, layers)
        for target in sorted(targets):
            above = layer_of(target, layers)
            if row is not None and above is not None and above > row:
                upward.append(
                    f"{module} ({layers[row][0]}) imports {target} ({layers[above][0]})"
                )
    assert upward == []


def test_no_command_module_imports_the_cli_package() -> None:
    modules = module_files(PACKAGE)
    offenders = []
    for name, path in modules.items():
        if not name.startswith("pugu.cli."):
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                hits = [a.name for a in node.names if a.name == "pugu.cli"]
            elif isinstance(node, ast.ImportFrom):
                hits = [_base(name, node, modules)]
            else:
                continue
            if "pugu.cli" in hits:
                offenders.append(f"{name}:{node.lineno}")
    assert offenders == [], "import from pugu.cli.exits or pugu.cli.signals"


def _late_imports(tree: ast.AST) -> Iterator[ast.Call]:
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            function = node.func
            called = function.attr if isinstance(function, ast.Attribute) else None
            if isinstance(function, ast.Name):
                called = function.id
            if called in ("import_module", "__import__"):
                yield node


def _names_no_pugu_module(call: ast.Call) -> bool:
    """Whether a late import names, as a literal, a module outside pugu."""
    first = call.args[0] if call.args else None
    return (
        isinstance(first, ast.Constant)
        and isinstance(first.value, str)
        and not first.value.startswith("pugu")
    )


def test_only_display_imports_a_pugu_module_by_name() -> None:
    found = [
        f"{name}:{call.lineno}"
        for name, path in module_files(PACKAGE).items()
        if name != "pugu.display"
        for call in _late_imports(ast.parse(path.read_text(encoding="utf-8")))
        if not _names_no_pugu_module(call)
    ]
    assert found == []


def _renderers_named(graph: Graph) -> set[str]:
    """The renderer names passed to `display.html`, `.pretty` and `.text`."""
    names = set()
    for name, path in module_files(PACKAGE).items():
        if "pugu.display" not in graph[name]:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr in ("html", "pretty", "text")
            ):
                names |= {
                    arg.value
                    for arg in node.args
                    if isinstance(arg, ast.Constant) and isinstance(arg.value, str)
                }
    return names


def test_display_is_bound_late_to_a_face(layers: Layers, graph: Graph) -> None:
    engines = next(row for row, (name, _) in enumerate(layers) if name == "engines")
    face = display.RENDERERS
    row = layer_of(face, layers)
    assert face in graph and row is not None and row > engines
    source = ast.parse(module_files(PACKAGE)[face].read_text(encoding="utf-8"))
    defined = {n.name for n in source.body if isinstance(n, ast.FunctionDef)}
    named = _renderers_named(graph)
    assert {"state_html", "task_plan_text", "plan_result_html"} <= named
    assert "plan_result_text" in named  # print(result) in a script (issue 24)
    assert named <= defined


def test_the_graph_sees_every_kind_of_import(tmp_path: Path) -> None:
    package = tmp_path / "pkg"
    (package / "sub").mkdir(parents=True)
    files = {
        "__init__.py": "",
        "a.py": "def f():\n    from .sub import b\n",
        "c.py": "import typing\nif typing.TYPE_CHECKING:\n    import pkg.a\n",
        "sub/__init__.py": "from . import b\n",
        "sub/b.py": "from .. import c\nfrom ..a import f\nfrom pkg import sub\n",
    }
    for name, text in files.items():
        (package / name).write_text(text)
    assert import_graph(package) == {
        "pkg": set(),
        "pkg.a": {"pkg.sub", "pkg.sub.b"},
        "pkg.c": {"pkg.a"},
        "pkg.sub": {"pkg.sub.b"},
        "pkg.sub.b": {"pkg.c", "pkg.a"},
    }


def test_every_name_of_the_table_claims_a_module(layers: Layers, graph: Graph) -> None:
    empty = {
        name
        for _, names in layers
        for name in names
        if not any(_claims(name, module) for module in graph)
    }
    assert empty <= NOT_THERE_YET
