"""The comparison report: every published number and claim beside ours, with a verdict.

Jobs, one module each: config/paper.yaml's claims, parsed and checked (``claims``); the
taxonomy and the rules that judge a claim (``verdicts``); what a results folder holds
(``report_inputs``); one row per claim (``report_rows``). This module lays the rows out
(``document``: the headline, one summary table, then one section per artifact with its
figures, the rows that decide its claims, a few sentences and links to its full tables)
and renders that document through the Jinja2 templates in templates/: Markdown (figures
and tables linked) and a standalone HTML page (figures and CSVs embedded as data: URIs).
"""

import base64
from pathlib import Path

import jinja2

from ..pipeline import artifacts as artifact_registry
from . import claims as claims_mod
from .inputs import error_cost_exponent, load_results
from .rows import PLURAL, counts, report_rows, summary_line
from .verdicts import AGREES, EVIDENCE, VERDICTS

TEMPLATES = Path(__file__).resolve().parent / "templates"
# The taxonomy as the report states it, verdict by verdict.
TAXONOMY = {
    "agrees": "ours and the paper's agree within the stated errors (|z| <= 2)",
    "differs, explained": "they differ, and a number shows why (" + ", ".join(EVIDENCE) + ")",
    "differs, unexplained": "they differ and nothing here explains it",
    "provisional": "our run is not steady or not converged; the row says what run settles it",
    "not comparable": "ours does not measure what the paper's number is",
    "not run": "the table the claim names is not there yet",
}
assert tuple(TAXONOMY) == VERDICTS


def data_uri(path, mime):
    """A file as a data: URI, so the HTML page stands alone."""
    return f"data:{mime};base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")


def short_reason(text, limit=110):
    """The first clause of a reason, for the one-line summary (the section has it all):
    up to the first "; " outside parentheses, without a parenthesis it leaves open."""
    depth, opened, end = 0, [], len(text)
    for i, ch in enumerate(text):
        if ch == "(":
            depth += 1
            opened.append(i)
        elif ch == ")" and depth:
            depth -= 1
            opened.pop()
        elif text.startswith("; ", i) and depth == 0:
            end = i
            break
    first = text[:end] if end < len(text) or not opened else text[:opened[0]].rstrip()
    return first if len(first) <= limit else first[: limit - 1].rstrip() + "…"


def _artifact_files(artifacts, kind):
    """{artifact: [stems of its outputs of `kind` ("figures" or "tables")]}."""
    ext = ".png" if kind == "figures" else ".csv"
    return {name: [Path(o).stem for o in a["outputs"] if o.startswith(kind + "/")
                   and o.endswith(ext)] for name, a in artifacts.items()}


def document(claims, res, meta, artifacts, readings=()):
    """The report as plain data for the templates."""
    artifact_of = {stem: name for name, stems in _artifact_files(artifacts, "tables").items()
                   for stem in stems}
    rows = report_rows(claims, res, artifact_of)
    records = rows.to_dict("records")
    for r in records:
        r["short"] = short_reason(r["why"])
        r["css"] = r["verdict"].replace(",", "").replace(" ", "-")
    figures = _artifact_files(artifacts, "figures")
    tables = _artifact_files(artifacts, "tables")
    sections = []
    for name, art in artifacts.items():
        mine = [r for r in records if r["section"] == name]
        figs = [{"stem": s, "path": res.figures[s]} for s in figures[name] if s in res.figures]
        csvs = [{"stem": s, "path": res.folder / "tables" / f"{s}.csv"} for s in tables[name]
                if res.table(s) is not None]
        if name == "report" or not (mine or figs or csvs):
            continue
        sections.append({"name": name, "shows": art["shows"], "rows": mine, "figures": figs,
                         "tables": csvs, "counts": counts(rows[rows.section == name])})
    total = float(res.benchmarks["s"].sum()) if not res.benchmarks.empty else float("nan")
    cpu = float(res.benchmarks["cpu_time"].sum()) if not res.benchmarks.empty else float("nan")
    commits = sorted({run.get("git_commit", "unknown") for prov in res.provenance.values()
                      if prov for run in prov.get("runs", [])})
    return {"fidelity": res.fidelity, "headline": summary_line(rows), "counts": counts(rows),
            "n_claims": len(rows), "rows": records, "sections": sections,
            "taxonomy": TAXONOMY, "meta": meta, "commits": commits, "total_s": total,
            "cpu_s": cpu, "n_benchmarks": len(res.benchmarks), "readings": list(readings),
            "cost_law": error_cost_exponent(res)[1],
            "agrees": AGREES, "plural": PLURAL}


def _environment():
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES),
                             autoescape=jinja2.select_autoescape(["html.j2"]),
                             undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True)
    env.filters["md"] = lambda text: str(text).replace("|", "\\|").replace("\n", " ")
    env.filters["png_uri"] = lambda path: data_uri(path, "image/png")
    env.filters["csv_uri"] = lambda path: data_uri(path, "text/csv")
    env.filters["seconds"] = lambda x: "-" if x != x else f"{x:.1f}"
    env.filters["anchor"] = lambda key: "claim-" + str(key).replace(".", "-")
    return env


def render(doc, template):
    """One of templates/report.{md,html}.j2 on a document."""
    return _environment().get_template(template).render(**doc)


def build(folder, paper_path, tables_path, artifacts_path, meta):
    """(markdown, html) of the report on one results folder."""
    artifacts = artifact_registry.load(artifacts_path)
    claims = claims_mod.load(paper_path, tables_path, sections=set(artifacts))
    readings = claims_mod.read_tree(paper_path).get("readings", [])
    doc = document(claims, load_results(folder), meta, artifacts, readings)
    return render(doc, "report.md.j2"), render(doc, "report.html.j2")
