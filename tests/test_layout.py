"""The package's layers: an import runs only down them (LAYERS, the lowest first).

The top package's shared modules (errors, __init__) sit below every layer, the command line
(cli, __main__) above them all. Written by the relayout script with the subpackages.
"""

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
