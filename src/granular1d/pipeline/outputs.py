"""Writing figures and tables with their provenance, atomically.

Tables are CSV with a sidecar JSON of provenance; figures carry it in the PNG text
chunks and the PDF metadata. Every file is written under a temporary name and
renamed when complete.
"""

import json
from pathlib import Path

from ..engine.store import atomic_write, provenance


def _atomic(path, write):
    with atomic_write(path) as tmp:
        write(tmp)


def write_table(frame, csv_path, meta_path, **extra):
    """Write a pandas DataFrame as CSV and its provenance (plus `extra`) as JSON."""
    meta = provenance(**extra, columns=list(frame.columns))
    _atomic(csv_path, lambda p: frame.to_csv(p, index=False, float_format="%.6g"))
    _atomic(meta_path, lambda p: Path(p).write_text(json.dumps(meta, indent=2, default=str)))
    return meta


def _freeze_layout(fig):
    """After the first draw (called from its draw event), keep what it placed: the layout
    engine's axes positions and where each axes legend went (loc "best" searches every
    line's points). The second format is then drawn without placing anything again (half
    the saving time of a constrained-layout figure with long curves); positions are in
    figure and axes fractions, so the same at any dpi."""
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is not None:
            anchor, box = legend.get_bbox_to_anchor(), legend.legendPatch
            legend.set_loc(((box.get_x() - anchor.x0) / anchor.width,
                            (box.get_y() - anchor.y0) / anchor.height))
    fig.set_layout_engine("none")


def save_figure(fig, png_path, pdf_path, **extra):
    """Save a matplotlib figure as PNG and PDF with provenance in their metadata; the PDF
    keeps the PNG's layout (``_freeze_layout``)."""
    meta = provenance(**extra)
    text = json.dumps(meta, default=str)

    def freeze_once(event):  # in the draw, where the legends' boxes match its dpi
        fig.canvas.mpl_disconnect(hook)
        _freeze_layout(fig)

    hook = fig.canvas.mpl_connect("draw_event", freeze_once)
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
    """Write a text file (a report page, a JSON record) atomically."""
    _atomic(path, lambda p: Path(p).write_text(text))
