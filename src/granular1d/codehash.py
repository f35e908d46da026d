"""Hashes of the code a result depends on, blind to docstrings, comments and layout.

The pipeline passes them to its rules as `params`, so Snakemake reruns a step exactly when
the code it runs changed: a module's hash is the SHA-256 of its syntax tree with every
docstring removed (`ast` already drops comments and formatting), and a step's hash covers
the package modules it imports, followed transitively through the package.
"""

import ast
import hashlib
from functools import cache
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
NAME = PACKAGE.name


def _module_path(name):
    return PACKAGE / ("__init__.py" if name == "__init__" else f"{name}.py")


def _strip_docstrings(tree):
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                    and isinstance(body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return tree


def stripped_source(path):
    """The code of a Python file without docstrings, comments and formatting."""
    path = Path(path)
    stat = path.stat()
    return _stripped(str(path.resolve()), stat.st_mtime_ns, stat.st_size)


@cache
def _stripped(path, mtime_ns, size):
    # keyed on the file's mtime and size: the workflow hashes the same modules for every
    # rule, and parsing them again each time was most of its parse time
    return ast.unparse(_strip_docstrings(ast.parse(Path(path).read_text())))


def imports(path, relative_to_package=False):
    """Names of the package modules a file imports (anywhere in it, also inside functions)."""
    found = set()
    for node in ast.walk(ast.parse(Path(path).read_text())):
        if isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == NAME:
                    found.add(parts[1] if len(parts) > 1 else "__init__")
        elif isinstance(node, ast.ImportFrom):
            relative = node.level == 1 and relative_to_package
            parts = (node.module or "").split(".")
            if relative or parts[0] == NAME:
                sub = parts[0] if relative else (parts[1] if len(parts) > 1 else "")
                if sub:
                    found.add(sub)
                else:  # from granular1d import x / from . import x: a module or a name
                    for alias in node.names:
                        found.add(alias.name if _module_path(alias.name).exists()
                                  else "__init__")
    return found


@cache
def _package_imports(name):
    return frozenset(imports(_module_path(name), relative_to_package=True))


def closure(modules, exclude=()):
    """The package modules `modules` need, transitively, leaving out `exclude`."""
    todo, seen = list(modules), set()
    while todo:
        name = todo.pop()
        if name in seen or name in exclude:
            continue
        seen.add(name)
        todo.extend(_package_imports(name))
    return sorted(seen)


def code_hash(modules, exclude=()):
    """SHA-256 (hex) of the stripped sources of `modules` and everything they import."""
    digest = hashlib.sha256()
    for name in closure(modules, exclude):
        digest.update(f"{name}\n{stripped_source(_module_path(name))}\n".encode())
    return digest.hexdigest()


def script_hash(script, exclude=()):
    """code_hash of the package modules a workflow script imports."""
    return code_hash(imports(script), exclude)
