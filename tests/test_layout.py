"""The package's layers: an import runs only down them (LAYERS, the lowest first).

The top package's shared modules (errors, __init__) sit below every layer, the command line
(cli, __main__) above them all. Written by the relayout script with the subpackages.
Beside them, the house rule on signatures: no function over MAX_POSITIONAL positional
parameters outside the compiled loops (numba's njit functions, whose helpers take arrays).
"""

import ast

from conftest import ROOT

from granular1d.engine import codehash

# lowest first; "": the top package's shared modules (errors, __init__)
LAYERS = ["", "engine", "stats", "pipeline", "paper", "report"]
ENTRY_POINTS = {"granular1d.cli", "granular1d.__main__"}


def layer(name):
    if name in ENTRY_POINTS:
        return len(LAYERS)
    parts = name.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 1 and parts[1] in LAYERS else 0


def test_every_import_runs_down_the_layers():
    upward = []
    for path in sorted(codehash.PACKAGE.rglob("*.py")):
        module = codehash.module_name(path)
        upward += [f"{module} imports {name}" for name in sorted(codehash.imports(path))
                   if layer(name) > layer(module)]
    assert upward == []


def test_every_module_lives_in_a_layer():
    """A new module goes into a subpackage; the top keeps the entry points and errors."""
    top = {codehash.module_name(p) for p in codehash.PACKAGE.glob("*.py")}
    assert top == {"granular1d", "granular1d.errors"} | ENTRY_POINTS
    assert {p.parent.name for p in codehash.PACKAGE.glob("*/__init__.py")} == set(LAYERS[1:])


MAX_POSITIONAL = 8


def _compiled(node):
    """A numba.njit (or njit(...)) function: a compiled loop's helper."""
    for deco in node.decorator_list:
        target = deco.func if isinstance(deco, ast.Call) else deco
        if ast.unparse(target) in ("numba.njit", "njit", "numba.jit", "jit"):
            return True
    return False


def long_signatures(paths):
    """'path:line name (n)' of every non-compiled function with more than MAX_POSITIONAL
    positional parameters (self and cls not counted, keyword-only not counted)."""
    out = []
    for path in paths:
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) or _compiled(node):
                continue
            params = [a.arg for a in node.args.posonlyargs + node.args.args]
            n = len(params) - (params[:1] in (["self"], ["cls"]))
            if n > MAX_POSITIONAL:
                out.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({n})")
    return out


def test_no_long_positional_signature():
    """A long argument list becomes keyword-only (`*`) or a small record."""
    paths = [p for folder in ("src", "workflow", "benchmarks")
             for p in sorted((ROOT / folder).rglob("*.py"))]
    assert len(paths) > 50
    assert long_signatures(paths) == []
