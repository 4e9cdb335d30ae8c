"""The package is a picture of the loop: its parts stand in layers (none imports from a
layer above it), no module imports itself round a circle, the README's tree is the real
one, and every relative link of the README and docs/ resolves."""

from __future__ import annotations

import ast
import re
from pathlib import Path

from conftest import ROOT

PACKAGE = ROOT / "ladfn_sumo"
# lowest first: a part may import from its own layer and those below, never from above
LAYERS = [
    {"errors", "geometry", "metrics", "tum"},
    {"simulation"},
    {"world"},
    {"sensor"},
    {"cosim"},
    {"odometry", "control"},
    {"planning"},
    {"config"},
    {"recording"},
    {"loop"},
    {"scenes"},
    {"experiments"},
    {"run", "compile"},
]


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _imports(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """The package's modules that ``name`` imports, at its top or inside functions."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("ladfn_sumo")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("ladfn_sumo"):
            for alias in node.names:  # `from ladfn_sumo.x import y`: y a module of x, or a name in x
                sub = f"{node.module}.{alias.name}"
                found.add(sub if sub in modules else node.module)
    return {m for m in found if m in modules and m != name}


def _part(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _layer(module: str) -> int:
    part = _part(module)
    return next(k for k, layer in enumerate(LAYERS) if part in layer) if part != "__init__" else -1


def test_every_part_has_a_layer_and_none_imports_from_above():
    modules = _modules()
    parts = {_part(m) for m in modules} - {"__init__"}
    assert parts <= set().union(*LAYERS), f"parts without a layer: {parts - set().union(*LAYERS)}"
    upward = [f"{m} -> {i}" for m, p in modules.items() for i in _imports(m, p, modules)
              if _part(m) != "__init__" and _layer(i) > _layer(m)]
    assert upward == []


def test_no_module_imports_itself_round_a_circle():
    modules = _modules()
    graph = {m: _imports(m, p, modules) for m, p in modules.items()}
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    circles = []

    def visit(module: str, path: list[str]) -> None:
        state[module] = 1
        for other in sorted(graph[module]):
            if other.startswith(module + "."):  # a package's __init__ re-exporting its own modules
                continue
            if state.get(other) == 1:
                circles.append(path[path.index(other):] + [other])
            elif other not in state:
                visit(other, path + [other])
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])
    assert circles == []


def test_the_readme_tree_is_the_package_folders():
    text = (ROOT / "README.md").read_text()
    tree = re.search(r"```\nladfn_sumo/\n(.*?)```", text, re.S)
    assert tree, "README: no tree of ladfn_sumo/ in a code block"
    listed = set(re.findall(r"^  (\w+)/", tree.group(1), re.M))
    real = {p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").is_file()}
    assert listed == real


def test_every_relative_link_of_the_readme_and_the_docs_resolves():
    pages = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
    assert len(pages) > 1, "docs/ holds no pages"
    broken = []
    for page in pages:
        for target in re.findall(r"\]\(([^)\s]+)\)", page.read_text()):
            if re.match(r"[a-z]+://|#|mailto:", target):
                continue
            if not (page.parent / target.split("#")[0]).exists():
                broken.append(f"{page.relative_to(ROOT)}: {target}")
    assert broken == []


def test_the_configuration_reference_is_the_models_and_every_key_is_explained():
    from ladfn_sumo.config import RunConfig, reference, reference_markdown

    assert reference_markdown() in (ROOT / "docs" / "configuration.md").read_text()
    rows = reference()
    assert [key for key, _, meaning in rows if not meaning] == []
    assert {key.split(".")[0] for key, _, _ in rows} == set(RunConfig.model_fields)
