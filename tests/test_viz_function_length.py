"""The project's limit of 80 lines a function, held in motorider_pin/viz/."""

from __future__ import annotations

import ast
from pathlib import Path

import motorider_pin.viz

MAX_LINES = 80


def test_no_viz_function_over_80_lines():
    folder = Path(motorider_pin.viz.__file__).parent
    long = [
        f"{path.name}:{node.lineno} {node.name} ({node.end_lineno - node.lineno + 1} lines)"
        for path in sorted(folder.glob("*.py"))
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
        and node.end_lineno - node.lineno + 1 > MAX_LINES
    ]
    assert not long, "functions over 80 lines: " + "; ".join(long)
