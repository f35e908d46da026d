"""HDF5 storage of one run, with its provenance in the file's attributes.

Layout (docs/data.md): one dataset per recording under /series, each with attributes
`unit`, `description` (granular1d.engine.units) and `sha256`; attributes on the root: every
parameter (also as one JSON string `params_json`), the seed and replica, the package
version, the git commit, the wall time and the event counts. The file is written
under a temporary name in the same directory and renamed when complete, so an
interrupted run never leaves a file that looks finished; it is readable by the group
(mode 0666 less the umask, 0644 by default).

Two checksums guard each dataset: HDF5's fletcher32 filter (h5py verifies it on every
read, so flipped bytes on disk fail to read) and a SHA-256 of the array in its `sha256`
attribute (catches a dataset rewritten through HDF5 itself, which refreshes
fletcher32). The root attributes, these SHA-256s among them (`series_sha256`), are
covered by one checksummed record: `record_json` holds every root attribute as JSON,
`record_sha256` the SHA-256 of that text, so an attribute edited, added or deleted after
the run (`param_T_wall`, `count_collisions`, `wall_s`, `spawn_key`, ...) no longer matches
the record. `read_run` checks all of it and names the file and the dataset or attribute
in every error.

Format (root attribute `format`): 2 since the attribute record; files of format 1 (no
record) are refused, to be rerun.
"""

import hashlib
import io
import json
import os
import platform
import subprocess
import tempfile
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path

import h5py
import numpy as np

from .. import __version__
from ..errors import RunFileError
from .units import dataset_attrs

FORMAT = 2  # run-file layout: 2 = root attributes in the checksummed record
RECORD = ("record_json", "record_sha256")  # the record itself: outside the record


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


def _plain(value):
    """An attribute value as h5py reads it back, as plain JSON-able Python."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value.item() if hasattr(value, "item") else value


def _json(value):
    return json.dumps(_plain(value), sort_keys=True)


def _file_mode():
    """What open() would give a new file: 0666 less the process umask."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextmanager
def atomic_write(path):
    """Write `path` all or nothing: yields a temporary path beside it (its directory made if
    needed; name `<name>.<random>.part<suffix>`, so a writer that reads the format from
    the suffix still does; mode 0666 less the umask, as open() would give), renamed over
    `path` when the block ends. Any exception, KeyboardInterrupt included, removes the
    temporary and leaves `path` as it was (absent, or its previous content)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".part" + path.suffix,
                               dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        os.chmod(tmp, _file_mode())  # mkstemp makes 0600
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_run(path, result, attrs):
    """Write an engine result ({"series", "counts", "attrs", "params"}) and `attrs`."""
    path = Path(path)
    try:
        meta = {**provenance(), "created_utc": datetime.now(timezone.utc).isoformat(
            timespec="seconds"), **result["attrs"], **attrs}
        # HDF5 writes into memory, Python writes the bytes: a full disk is then a plain
        # OSError (HDF5 failing to write its own file left it open and crashed at exit)
        buffer = io.BytesIO()
        with h5py.File(buffer, "w") as f:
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
            f.attrs["series_sha256"] = json.dumps({name: ds.attrs["sha256"]
                                                   for name, ds in group.items()})
            f.attrs["format"] = FORMAT
            f.attrs["complete"] = True
            # the record from the attributes as written, read back: what read_run compares
            record = json.dumps({key: _plain(v) for key, v in f.attrs.items()}, sort_keys=True)
            f.attrs["record_json"] = record
            f.attrs["record_sha256"] = hashlib.sha256(record.encode()).hexdigest()
        with atomic_write(path) as tmp, open(tmp, "wb") as out:
            out.write(buffer.getbuffer())
    except OSError as err:  # disk full, quota, file size limit: say so, leave nothing behind
        raise RunFileError(f"{path}: cannot write the run file ({err.strerror or err}); "
                           "free space or choose another folder, then rerun") from None
    return path


def _read_record(f):
    """The root attributes, checked against the checksummed record; RunFileError naming
    the attribute that was edited, added or deleted after the run."""
    if "record_json" not in f.attrs:
        raise RunFileError(f"no attribute record (format {f.attrs.get('format', 1)}, written "
                           f"before format {FORMAT} checksummed the attributes); rerun the "
                           "simulation")
    text = _plain(f.attrs["record_json"])
    if hashlib.sha256(text.encode()).hexdigest() != _plain(f.attrs.get("record_sha256")):
        raise RunFileError("attribute record_json: checksum mismatch, the record was changed "
                           "after the run; rerun the simulation")
    record = json.loads(text)
    attrs = {key: v for key, v in f.attrs.items() if key not in RECORD}
    for key in sorted(set(record) | set(attrs)):
        if key not in attrs:
            raise RunFileError(f"attribute {key}: deleted after the run (the checksummed "
                               f"record has {record[key]!r}); rerun the simulation")
        if key not in record:
            raise RunFileError(f"attribute {key}: added after the run (not in the "
                               "checksummed record); rerun the simulation")
        if _json(attrs[key]) != json.dumps(record[key], sort_keys=True):
            raise RunFileError(f"attribute {key} = {_plain(attrs[key])!r} but the checksummed "
                               f"record says {record[key]!r}: changed after the run; rerun "
                               "the simulation")
    return record


def _read_verified(f):
    if not f.attrs.get("complete", False):
        raise RunFileError("incomplete run file (no 'complete' attribute)")
    attrs = _read_record(f)
    hashes = json.loads(attrs["series_sha256"])
    if sorted(hashes) != sorted(f["series"]):
        raise RunFileError(f"series: datasets {sorted(f['series'])} but the checksummed record "
                           f"lists {sorted(hashes)}: changed after the run; rerun the simulation")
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
        if array_sha256(data) != stored or stored != hashes[name]:
            raise RunFileError(f"series/{name}: checksum mismatch, the data were changed "
                               "after the run; rerun the simulation")
        series[name] = data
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
