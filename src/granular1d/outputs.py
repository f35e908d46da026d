"""Writing figures and tables with their provenance, atomically.

Tables are CSV with a sidecar JSON of provenance; figures carry it in the PNG text
chunks and the PDF metadata. Every file is written under a temporary name and
renamed when complete.
"""

import json
import os
from pathlib import Path

from .store import provenance


def _atomic(path, write):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part" + path.suffix)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_table(frame, csv_path, meta_path, **extra):
    """Write a pandas DataFrame as CSV and its provenance (plus `extra`) as JSON."""
    meta = provenance(**extra, columns=list(frame.columns))
    _atomic(csv_path, lambda p: frame.to_csv(p, index=False, float_format="%.6g"))
    _atomic(meta_path, lambda p: Path(p).write_text(json.dumps(meta, indent=2, default=str)))
    return meta


def save_figure(fig, png_path, pdf_path, **extra):
    """Save a matplotlib figure as PNG and PDF with provenance in their metadata."""
    meta = provenance(**extra)
    text = json.dumps(meta, default=str)
    _atomic(png_path, lambda p: fig.savefig(p, dpi=150, format="png",
                                            metadata={"Description": text}))
    _atomic(pdf_path, lambda p: fig.savefig(p, format="pdf",
                                            metadata={"Subject": text, "Creator": "granular1d"}))
    return meta


def run_summary(attrs):
    """The provenance of a run file worth repeating in a derived artifact."""
    keys = ("scene", "case", "replica", "base_seed", "spawn_key", "git_commit",
            "package_version", "wall_s", "cpu_s", "params_json")
    return {k: attrs[k] for k in keys if k in attrs}


def write_text(text, path):
    """Write a text file (a report page) atomically."""
    _atomic(path, lambda p: Path(p).write_text(text))
