"""The code's shape: no import cycle among the modules, no long function, every file formatted
(ruff, snakefmt), every rule with its docstring."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "src" / "sievedem"
MAX_FUNCTION_LINES = 60


# the package's floors, lowest first: a module imports only from its own floor or lower ones
FLOORS = [
    {"core"},
    {"geometry"},
    {"run"},
    {"stages"},
    {"config", "config_checks", "designs", "optimise", "calibrate"},
    {"studies"},
    {"outputs"},
    {"cli", "show", "rerun"},
]
MAX_TOP_LEVEL_MODULES = 10


def module_name(path: Path) -> str:
    """`sievedem.a.b` for src/sievedem/a/b.py (a package's __init__ by the package's name)."""
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}


def imports_of(path: Path) -> set[str]:
    """The sievedem modules a module imports anywhere in it (function-level imports too)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module == "sievedem" or node.module.startswith("sievedem."):
                for a in node.names:  # a module of a package, or a name in a module
                    dotted = f"{node.module}.{a.name}"
                    found.add(dotted if dotted in MODULES else node.module)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("sievedem.")}
    return (found & set(MODULES)) - {module_name(path), "sievedem"}


def floor(module: str) -> int:
    part = module.split(".")[1]
    return next(i for i, names in enumerate(FLOORS) if part in names)


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of `graph` as a list of modules, or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(module: str) -> list[str] | None:
        state[module] = 1
        path.append(module)
        for other in sorted(graph.get(module, ())):
            if state.get(other) == 1:
                return path[path.index(other) :] + [other]
            if other not in state and (cycle := visit(other)):
                return cycle
        path.pop()
        state[module] = 2
        return None

    for module in sorted(graph):
        if module not in state and (cycle := visit(module)):
            return cycle
    return None


def test_find_cycle_finds_one():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None


def test_no_import_cycle_in_the_package():
    graph = {name: imports_of(path) for name, path in MODULES.items()}
    assert find_cycle(graph) is None, " -> ".join(find_cycle(graph))


def test_every_module_sits_on_a_floor_and_imports_nothing_above_it():
    """The folders show the data flow (docs/layout.md): nothing imports upwards."""
    upward = [
        f"{name} -> {other}"
        for name, path in MODULES.items()
        if name != "sievedem"
        for other in imports_of(path)
        if floor(other) > floor(name)
    ]
    assert not upward, upward


def test_the_top_level_is_small():
    top = sorted(p.name for p in PACKAGE.glob("*.py"))
    assert len(top) <= MAX_TOP_LEVEL_MODULES, top


def test_no_function_longer_than_60_lines():
    long = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_FUNCTION_LINES:
                    long.append(f"{module_name(path)}:{node.lineno} {node.name} ({lines} lines)")
    assert not long, long


def test_code_and_rules_are_formatted():
    """ruff (the Python) and snakefmt (the Snakefile and the rules files; its settings in
    pyproject.toml) leave every file unchanged."""
    bin_dir = Path(sys.executable).parent
    for cmd in (
        [bin_dir / "ruff", "check", "--quiet", "src", "tests", "workflow/scripts"],
        [bin_dir / "ruff", "format", "--check", "--quiet", "src", "tests", "workflow/scripts"],
        [bin_dir / "snakefmt", "--check", "Snakefile", "workflow/rules"],
    ):
        proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
        assert proc.returncode == 0, f"{' '.join(map(str, cmd[:2]))}:\n{proc.stdout}{proc.stderr}"


def test_every_rule_says_what_it_makes():
    """A one-line docstring opens every rule and checkpoint (a `use rule` has none)."""
    missing = []
    for path in [REPO / "Snakefile", *sorted((REPO / "workflow/rules").glob("*.smk"))]:
        lines = path.read_text().splitlines()
        for i, line in enumerate(lines):
            if re.match(r"\s*(rule|checkpoint) \w+:", line):
                doc = lines[i + 1].strip()
                if not (doc.startswith('"""') and doc.endswith('"""') and len(doc) > 6):
                    missing.append(f"{path.name}:{i + 1} {line.strip()}")
    assert not missing, missing
