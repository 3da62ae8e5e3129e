"""Function bodies short enough to read at once: none over 80 lines in src/, at most 3 over 60."""

import ast

from .conftest import ROOT

LIMIT, LONG, MAX_LONG = 80, 60, 3


def body_lengths() -> dict[str, int]:
    """Lines of every function body in src/, its docstring not counted."""
    lengths = {}
    for path in sorted((ROOT / "src").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            body = node.body
            docstring = isinstance(body[0], ast.Expr) and isinstance(
                getattr(body[0], "value", None), ast.Constant
            )
            first = body[1] if docstring and len(body) > 1 else body[0]
            name = f"{path.relative_to(ROOT)}:{node.lineno} {node.name}"
            lengths[name] = node.end_lineno - first.lineno + 1
    return lengths


def test_function_bodies_are_short():
    lengths = body_lengths()
    assert len(lengths) > 300  # the scan sees the package
    too_long = {name: n for name, n in lengths.items() if n > LIMIT}
    assert not too_long, too_long
    long = {name: n for name, n in lengths.items() if n > LONG}
    assert len(long) <= MAX_LONG, long
