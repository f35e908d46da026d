"""The comparison report (rule report): Markdown and a self-contained HTML page built by
granular1d.report.render from the fidelity's results folder and the claims of config/paper.yaml."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from importlib.metadata import version  # noqa: E402
from pathlib import Path  # noqa: E402

from granular1d.pipeline.outputs import write_text  # noqa: E402
from granular1d.report.render import build  # noqa: E402
from granular1d.engine.store import provenance  # noqa: E402

sm = snakemake  # noqa: F821
prov = provenance()
versions = {"granular1d": prov["package_version"], "python": prov["python"]}
versions.update({name: version(name) for name in ("numpy", "scipy", "numba", "h5py", "pandas",
                                                  "matplotlib", "snakemake", "jinja2")})
folder = Path(sm.output.md).parents[1]
md, html = build(folder, sm.input.paper, sm.input.tables, sm.input.artifacts,
                 {"git_commit": prov["git_commit"], "versions": versions})
write_text(md, sm.output.md)
write_text(html, sm.output.html)
print(md)
