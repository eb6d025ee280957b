"""The packages of src/rapt import one another without a cycle, counting every import
statement: module-level, inside functions, and under `if TYPE_CHECKING:`.

A node is a subpackage (rapt.syntax, rapt.model, ...) or a top-level module (rapt.pipeline,
rapt.vocabulary, ...); an edge A -> B is any import in A of something in B.
"""
from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src" / "rapt"


def _unit(module: str) -> str:
    """rapt.syntax.parser -> syntax; rapt.pipeline -> pipeline; rapt -> rapt (the facade)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else parts[0]


def _module_name(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def import_graph() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {}
    for path in sorted(SRC.rglob("*.py")):
        name = _module_name(path)
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        here = _unit(name)
        edges = graph.setdefault(here, set())
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[:len(base) - node.level + 1]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                targets = [mod] if node.module or node.level else []
                if mod == "rapt":  # `from rapt import x`: x is a unit
                    targets = [f"rapt.{a.name}" for a in node.names]
            for t in targets:
                if t == "rapt" or t.startswith("rapt."):
                    there = _unit(t)
                    if there != here:
                        edges.add(there)
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if m not in state:
                found = visit(m)
                if found:
                    return found
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state:
            found = visit(n)
            if found:
                return found
    return None


def test_the_package_import_graph_is_acyclic() -> None:
    graph = import_graph()
    assert {"syntax", "model", "network", "reduce", "solve", "algebra", "relations", "vocabulary",
            "records", "constructors"} <= set(graph)
    cycle = _cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle or [])


def test_the_layers_point_down() -> None:
    """`record` (the dataclass decorator), the trusted constructors and the closed
    vocabularies import nothing of rapt;
    the diagnostics and the algebra import nothing of the language;
    the relation table stands on the algebra alone; the syntax knows no model; nothing imports
    the command line, and the pipeline is imported only from the top (the CLI, the view, the
    facade)."""
    graph = import_graph()
    assert graph["records"] == set()
    assert graph["constructors"] == set()
    assert graph["vocabulary"] == set()
    assert graph["diagnostics"] <= {"records"}
    assert graph["algebra"] <= {"records", "constructors"}
    assert graph["relations"] <= {"records", "vocabulary", "algebra"}
    assert graph["syntax"] <= {"records", "vocabulary", "relations", "diagnostics"}
    for unit, deps in graph.items():
        assert "cli" not in deps or unit == "__main__", unit
        if "pipeline" in deps:
            assert unit in ("cli", "view", "rapt"), unit


def test_the_checker_finds_a_cycle() -> None:
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None
