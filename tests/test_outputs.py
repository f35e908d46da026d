"""granular1d.pipeline.outputs: figures keep one layout across formats and carry provenance."""

import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

from granular1d.pipeline.outputs import save_figure  # noqa: E402


def _legend_box(fig, ax):
    """The legend's drawn box in figure fractions (the last draw's pixels / its dpi)."""
    patch, w, h = ax.get_legend().legendPatch, *fig.get_size_inches()
    dpi = fig._last_draw_dpi
    return np.array([patch.get_x() / (w * dpi), patch.get_y() / (h * dpi)])


def test_pdf_keeps_the_png_layout_placed_once_and_both_carry_provenance(tmp_path):
    fig, axes = plt.subplots(1, 2, figsize=(6, 3), constrained_layout=True)
    t = np.linspace(0, 1, 2000)
    axes[0].plot(t, np.sin(8 * t), label="a curve in the upper part")
    axes[0].plot(t, 1 + t, label="a line")
    axes[0].legend()  # loc "best"
    axes[1].set_ylabel("a long label\nover two lines")
    boxes = {}

    def record(event):
        fig._last_draw_dpi = event.renderer.dpi if hasattr(event.renderer, "dpi") else 72.0
        boxes[len(boxes)] = ([ax.get_position().bounds for ax in fig.axes],
                             _legend_box(fig, axes[0]))

    fig.canvas.mpl_connect("draw_event", record)
    engine, layouts = fig.get_layout_engine(), []
    execute = engine.execute
    engine.execute = lambda f: (layouts.append(f), execute(f))[1]
    png, pdf = tmp_path / "f.png", tmp_path / "f.pdf"
    save_figure(fig, png, pdf, artifact="test")
    (png_axes, png_legend), (pdf_axes, pdf_legend) = boxes[0], boxes[1]
    assert len(layouts) == 1  # placed once, for the PNG
    np.testing.assert_allclose(pdf_axes, png_axes, atol=1e-12)
    np.testing.assert_allclose(pdf_legend, png_legend, atol=1e-3)
    # constrained layout did run for the PNG: the second axes moved right of its default
    assert png_axes[1][0] > 0.55
    meta = json.loads(Image.open(png).text["Description"])
    assert meta["artifact"] == "test" and "git_commit" in meta
    assert b"granular1d" in pdf.read_bytes() and not list(tmp_path.glob("*.part*"))
    plt.close(fig)
