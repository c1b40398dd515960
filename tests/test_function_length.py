"""No function in src/ is over 80 lines of code, docstrings, comments and blank lines aside
(issue 10, "Done when"). A nested function's lines count for its enclosing function too."""
from __future__ import annotations

import ast
import io
import tokenize
from pathlib import Path

import pytest

MAX_CODE_LINES = 80
SRC = Path(__file__).resolve().parents[1] / "src" / "aeroservo"
_NON_CODE = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT,
             tokenize.ENCODING, tokenize.ENDMARKER}
_SCOPES = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Module)


def _docstring_lines(tree: ast.AST) -> set[int]:
    lines = set()
    for node in ast.walk(tree):
        first = node.body[0] if isinstance(node, _SCOPES) and node.body else None
        if (isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
                and isinstance(first.value.value, str)):
            lines.update(range(first.lineno, first.end_lineno + 1))
    return lines


def function_lengths(source: str) -> dict[str, int]:
    """``{"name@line": lines of code}`` for every function in ``source``."""
    tree = ast.parse(source)
    code = set()
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type not in _NON_CODE:
            code.update(range(tok.start[0], tok.end[0] + 1))
    code -= _docstring_lines(tree)
    return {f"{node.name}@{node.lineno}": len(code & set(range(node.lineno, node.end_lineno + 1)))
            for node in ast.walk(tree) if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))}


def test_counter_skips_docstrings_and_comments():
    source = 'def f(x):\n    """Doc.\n\n    More.\n    """\n    # why\n\n    y = (x +\n         1)\n    return y\n'
    assert function_lengths(source) == {"f@1": 4}


# the package's modules and its subpackages' (claims/, workflow/)
@pytest.mark.parametrize("path", sorted(SRC.glob("*.py")) + sorted(SRC.glob("*/*.py")),
                         ids=lambda p: p.relative_to(SRC).as_posix())
def test_no_function_over_limit(path):
    too_long = {name: n for name, n in function_lengths(path.read_text()).items() if n > MAX_CODE_LINES}
    assert not too_long, f"{path.relative_to(SRC)}: functions over {MAX_CODE_LINES} lines of code: {too_long}"
