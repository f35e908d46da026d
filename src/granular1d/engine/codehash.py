"""Hashes of the code a result depends on, blind to docstrings, comments and layout.

The pipeline passes them to its rules as `params`, so Snakemake reruns a step exactly when
the code it runs changed: a module's hash is the SHA-256 of its syntax tree with every
docstring removed (`ast` already drops comments and formatting), and a step's hash covers
the package modules it imports, followed transitively through the package. Modules go
by their dotted names, as imported (granular1d.engine.rigid); a package counts as its
__init__.py, and importing a module runs the __init__.py of the packages around it.
"""

import ast
import hashlib
from functools import cache
from pathlib import Path

NAME = __name__.split(".")[0]  # the top package (another name for a git ref's copy)
PACKAGE = Path(__file__).resolve().parents[__name__.count(".") - 1]  # its folder


def module_path(name):
    """The file of package module `name`, a dotted name (a package: its __init__.py)."""
    parts = name.split(".")
    if parts[0] != NAME:
        raise ValueError(f"{name}: not a module of {NAME}")
    base = PACKAGE.joinpath(*parts[1:])
    return base / "__init__.py" if base.is_dir() else base.with_name(base.name + ".py")


def module_name(path):
    """The dotted name of the package module in file `path`."""
    parts = Path(path).resolve().relative_to(PACKAGE).with_suffix("").parts
    return ".".join((NAME, *(parts[:-1] if parts[-1] == "__init__" else parts)))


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


def imports(path):
    """Dotted names of the package modules a file imports (anywhere in it, also inside
    functions). A package module's relative imports count from its own package; another
    file (a workflow script) counts its absolute imports of the package."""
    path = Path(path).resolve()
    package = None
    if path.is_relative_to(PACKAGE):
        package = module_name(path).split(".")
        package = package if path.name == "__init__.py" else package[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == NAME)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if package is None or node.level > len(package):
                    continue
                base = package[:len(package) - node.level + 1]
                base = ".".join(base + ([node.module] if node.module else []))
            elif (node.module or "").split(".")[0] == NAME:
                base = node.module
            else:
                continue
            found.add(base)  # from package import module: the module as well
            found.update(f"{base}.{a.name}" for a in node.names
                         if module_path(f"{base}.{a.name}").exists())
    return found


@cache
def _package_imports(name):
    return frozenset(imports(module_path(name)))


def closure(modules, exclude=()):
    """The package modules `modules` need, transitively, leaving out `exclude`: what
    they import and the packages those live in."""
    todo, seen = list(modules), set()
    while todo:
        name = todo.pop()
        if name in seen or name in exclude:
            continue
        seen.add(name)
        todo.extend(_package_imports(name))
        if "." in name:
            todo.append(name.rsplit(".", 1)[0])  # its package's __init__.py runs first
    return sorted(seen)


def code_hash(modules, exclude=()):
    """SHA-256 (hex) of the stripped sources of `modules` and everything they import."""
    digest = hashlib.sha256()
    for name in closure(modules, exclude):
        digest.update(f"{name}\n{stripped_source(module_path(name))}\n".encode())
    return digest.hexdigest()


def script_hash(script, exclude=()):
    """code_hash of the package modules a workflow script imports."""
    return code_hash(imports(script), exclude)
