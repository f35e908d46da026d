"""The package as it was at a git ref, importable beside the working copy (for old-vs-new
benchmarks and bit-identity checks): `engine_at("334e0ae", "soft")`.

`git archive REF src/granular1d` is unpacked once into $TMPDIR/granular1d-at-<sha> as the
package `granular1d_<sha>` (its imports are relative, so it imports its own modules; numba
caches its compiled loops there)."""

import importlib
import io
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

from granular1d.engine.params import ENGINE_MODULES

ROOT = Path(__file__).resolve().parents[1]


def engine_at(ref, engine="soft"):
    """The module of `engine` (rigid, soft) as of git `ref`: where the working copy has
    it, or at the package's top (the flat layout of the refs before its subpackages)."""
    sha = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--verify", f"{ref}^{{commit}}"],
                         check=True, capture_output=True, text=True).stdout.strip()[:12]
    base = Path(tempfile.gettempdir()) / f"granular1d-at-{sha}"
    package = base / f"granular1d_{sha}"
    if not (package / "__init__.py").exists():
        tar = subprocess.run(["git", "-C", str(ROOT), "archive", sha, "src/granular1d"],
                             check=True, capture_output=True).stdout
        with tempfile.TemporaryDirectory(dir=base.parent) as tmp:
            with tarfile.open(fileobj=io.BytesIO(tar)) as tf:
                tf.extractall(tmp, filter="data")
            base.mkdir(exist_ok=True)
            (Path(tmp) / "src" / "granular1d").rename(package)
    if str(base) not in sys.path:
        sys.path.insert(0, str(base))
    inner = ENGINE_MODULES[engine].split(".", 1)[1]
    name = inner if (package / f"{inner.replace('.', '/')}.py").exists() else engine
    return importlib.import_module(f"granular1d_{sha}.{name}")
