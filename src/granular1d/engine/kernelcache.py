"""numba's on-disk cache of this package's kernels, keyed on all the code a kernel is built from.

numba keys a cached kernel on the source file of the function alone, so a kernel that inlines
code of another module (the engines inline the wall laws of `walls`) would load stale from the
cache after that module changed, and a reverted edit would keep the edited kernel. Importing
this module (every module with `cache=True` kernels does, before its first decorator) puts a
cache locator in front of numba's own for the files of this package: a kernel of module `m`
(dotted name) is cached in `__pycache__/numba/m-<key>/`, where the key is `codehash.code_hash([m])`,
the hash of `m` and of every package module it imports (docstrings and comments aside). Edited code
compiles anew, and reverted code finds the cache that was built from it. numba's own checks
(its version, the function's file stamp, the argument types) still apply inside each folder.
`engine_code(m)` is that key: run files record it as `engine_code`.

The base folder is the package's `__pycache__`, or `$NUMBA_CACHE_DIR/granular1d` when set.
"""

import os
from functools import cache
from pathlib import Path

from numba.core import caching

from .codehash import PACKAGE, code_hash, module_name


@cache
def engine_code(module):
    """The cache key of a package module's kernels: code_hash of it and its imports."""
    return code_hash([module])


def cache_folder(module):
    """Where the kernels of package module `module` are cached."""
    base = os.environ.get("NUMBA_CACHE_DIR")
    root = Path(base) / PACKAGE.name if base else PACKAGE / "__pycache__"
    return root / "numba" / f"{module}-{engine_code(module)[:16]}"


class KeyedLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
    """numba cache locator for the functions of this package's own files."""

    def __init__(self, py_func, py_file):
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        self._cache_path = str(cache_folder(module_name(py_file)))

    def get_cache_path(self):
        return self._cache_path

    @classmethod
    def from_function(cls, py_func, py_file):
        if not Path(py_file).resolve().is_relative_to(PACKAGE):
            return None  # not ours: numba's own locators decide
        self = cls(py_func, py_file)
        self.ensure_cache_path()  # an unwritable cache is an error here, not a silent fallback
        return self


if KeyedLocator not in caching.CacheImpl._locator_classes:
    caching.CacheImpl._locator_classes.insert(0, KeyedLocator)
