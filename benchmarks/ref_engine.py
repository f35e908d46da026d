"""The granular1d package as of a git ref, importable beside the working one, so scripts
can run old and new engines side by side in one process (bench.py --against REF,
compare_rigid.py).

`load(ref, "rigid")` extracts src/granular1d at `ref` (git archive) once into
$TMPDIR/granular1d-refs/<commit>/granular1d_<commit[:10]>/ (the package imports itself
relatively, so it works under another name; numba's cache lives beside it and is reused
by later calls) and imports the module from there.
"""

import importlib
import io
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def commit(ref):
    """Full commit id of a git ref of this repository."""
    return subprocess.check_output(["git", "-C", str(ROOT), "rev-parse", "--verify",
                                    f"{ref}^{{commit}}"], text=True).strip()


def load(ref, module):
    """Module `module` (e.g. "rigid", "soft") of the package at git ref `ref`."""
    sha = commit(ref)
    name = f"granular1d_{sha[:10]}"
    base = Path(tempfile.gettempdir()) / "granular1d-refs" / sha
    if not (base / name).is_dir():
        data = subprocess.check_output(["git", "-C", str(ROOT), "archive", sha,
                                        "src/granular1d"])
        base.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(dir=base.parent))
        with tarfile.open(fileobj=io.BytesIO(data)) as tar:
            tar.extractall(tmp, filter="data")
        base.mkdir(parents=True, exist_ok=True)
        try:
            os.replace(tmp / "src" / "granular1d", base / name)
        except OSError:  # another process extracted it meanwhile
            pass
        shutil.rmtree(tmp, ignore_errors=True)
    if str(base) not in sys.path:
        sys.path.insert(0, str(base))
    return importlib.import_module(f"{name}.{module}")
