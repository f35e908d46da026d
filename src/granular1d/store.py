"""HDF5 storage of one run, with its provenance in the file's attributes.

Layout (docs/data.md): one dataset per recording under /series, each with attributes
`unit`, `description` (granular1d.units) and `sha256`; attributes on the root: every
parameter (also as one JSON string `params_json`), the seed and replica, the package
version, the git commit, the wall time and the event counts. The file is written
under a temporary name in the same directory and renamed when complete, so an
interrupted run never leaves a file that looks finished; it is readable by the group
(mode 0666 less the umask, 0644 by default).

Two checksums guard each dataset: HDF5's fletcher32 filter (h5py verifies it on every
read, so flipped bytes on disk fail to read) and a SHA-256 of the array in its `sha256`
attribute (catches a dataset rewritten through HDF5 itself, which refreshes
fletcher32). `read_run` checks both and names the file in every error.
"""

import hashlib

import json
import os
import platform
import subprocess
import tempfile
from datetime import datetime, timezone
from pathlib import Path

import h5py
import numpy as np

from . import __version__
from .errors import RunFileError
from .units import dataset_attrs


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


def array_sha256(data):
    """SHA-256 of an array's dtype, shape and bytes (what the `sha256` attribute holds)."""
    data = np.ascontiguousarray(data)
    digest = hashlib.sha256(f"{data.dtype.str}{data.shape}".encode())
    digest.update(data.tobytes())
    return digest.hexdigest()


def _file_mode():
    """What open() would give a new file: 0666 less the process umask."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def write_run(path, result, attrs):
    """Write an engine result ({"series", "counts", "attrs", "params"}) and `attrs`."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".part", dir=path.parent)
    os.close(fd)
    try:
        os.chmod(tmp, _file_mode())  # mkstemp makes 0600
        meta = {**provenance(), "created_utc": datetime.now(timezone.utc).isoformat(
            timespec="seconds"), **result["attrs"], **attrs}
        with h5py.File(tmp, "w") as f:
            group = f.create_group("series")
            for name, data in result["series"].items():
                data = np.asarray(data)
                ds = group.create_dataset(name, data=data, fletcher32=data.ndim > 0)
                ds.attrs.update(dataset_attrs(meta.get("engine"), name))
                ds.attrs["sha256"] = array_sha256(data)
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


def _read_verified(f):
    if not f.attrs.get("complete", False):
        raise RunFileError("incomplete run file (no 'complete' attribute)")
    series = {}
    for name, ds in f["series"].items():
        try:
            data = ds[()]  # h5py checks fletcher32 here
        except OSError as err:
            raise RunFileError(f"series/{name}: the fletcher32 checksum fails, the bytes on "
                               f"disk are damaged ({err}); rerun the simulation") from None
        stored = ds.attrs.get("sha256")
        if stored is None:
            raise RunFileError(f"series/{name}: no sha256 attribute (written before "
                               "checksums); rerun the simulation")
        if array_sha256(data) != stored:
            raise RunFileError(f"series/{name}: checksum mismatch, the data were changed "
                               "after the run; rerun the simulation")
        series[name] = data
    attrs = {key: (v.item() if hasattr(v, "item") else v) for key, v in f.attrs.items()}
    return series, attrs, json.loads(attrs["params_json"])


def read_run(path):
    """Return (series dict of arrays, attrs dict, params dict) of a complete, intact run
    file; RunFileError naming the file otherwise (missing, truncated, corrupted,
    incomplete, or without checksums)."""
    if not Path(path).is_file():
        raise RunFileError(f"{path}: no such file")
    try:
        with h5py.File(path, "r") as f:
            return _read_verified(f)
    except RunFileError as err:
        raise RunFileError(f"{path}: {err}") from None
    except (OSError, KeyError, ValueError, TypeError) as err:
        # h5py says "truncated file", "data error detected by fletcher32 checksum", ...
        raise RunFileError(f"{path}: cannot read run file: {err}") from None
