"""HDF5 storage of one run, with its provenance in the file's attributes.

Layout: one dataset per recording under /series, attributes on the root: every
parameter (also as one JSON string `params_json`), the seed and replica, the package
version, the git commit, the wall time and the event counts. The file is written
under a temporary name in the same directory and renamed when complete, so an
interrupted run never leaves a file that looks finished.
"""

import json
import os
import platform
import subprocess
import tempfile
from pathlib import Path

import h5py
import numpy as np

from . import __version__


def git_commit(path="."):
    """Commit of the working tree at `path` ('-dirty' when it has changes), or 'unknown'."""
    try:
        def git(*args):
            return subprocess.run(["git", *args], cwd=path, capture_output=True, text=True,
                                  timeout=10, check=True).stdout.strip()
        commit = git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
        return commit + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def provenance(**extra):
    """Attributes every output carries: package version, git commit, machine, plus extras."""
    import numba
    import scipy

    return {
        "package": "granular1d",
        "package_version": __version__,
        "git_commit": git_commit(Path(__file__).resolve().parent),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "numba": numba.__version__,
        "scipy": scipy.__version__,
        "h5py": h5py.__version__,
        "machine": platform.machine(),
        **extra,
    }


def _attr(value):
    if isinstance(value, (dict, list, tuple)):
        return json.dumps(value)
    return value


def write_run(path, result, attrs):
    """Write an engine result ({"series", "counts", "attrs", "params"}) and `attrs`."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".part", dir=path.parent)
    os.close(fd)
    try:
        with h5py.File(tmp, "w") as f:
            group = f.create_group("series")
            for name, data in result["series"].items():
                group.create_dataset(name, data=np.asarray(data))
            meta = {**provenance(), **result["attrs"], **attrs}
            meta["params_json"] = json.dumps(result["params"], sort_keys=True)
            for key, value in result["params"].items():
                f.attrs[f"param_{key}"] = value
            for key, value in result["counts"].items():
                f.attrs[f"count_{key}"] = value
            for key, value in meta.items():
                f.attrs[key] = _attr(value)
            f.attrs["complete"] = True
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def read_run(path):
    """Return (series dict of arrays, attrs dict, params dict) of a complete run file."""
    with h5py.File(path, "r") as f:
        if not f.attrs.get("complete", False):
            raise OSError(f"{path}: incomplete run file")
        series = {name: f["series"][name][()] for name in f["series"]}
        attrs = {key: (v.item() if hasattr(v, "item") else v) for key, v in f.attrs.items()}
    return series, attrs, json.loads(attrs["params_json"])
