"""The report's rows: every claim of config/paper.yaml judged by its rule on the rows of the
tables it names (granular1d.report.claims, granular1d.report.verdicts), one row per claim.

A claim whose table file is missing is "not run" (the artifact's rule has not run yet); a
table that exists but lacks a column the rule reads is a broken pipeline, not a step to
come, and raises ``ReportError`` naming the claim, the table and the column.
"""

import math

import numpy as np
import pandas as pd

from .claims import PM_KINDS
from .inputs import cost_seconds, error_cost_exponent, row_runs
from .verdicts import RULES, VERDICTS, not_run

COLUMNS = ["key", "section", "where", "says", "paper", "paper ± means", "ours", "verdict",
           "why", "evidence", "cost [s]", "CPU [s]", "paper's error",
           "CPU to the paper's error [s]"]


class ReportError(RuntimeError):
    """A table the pipeline wrote does not hold what a claim reads."""


def select(frame, row):
    """The rows of `frame` where every column equals its value (or one of a list)."""
    keep = np.ones(len(frame), dtype=bool)
    for column, want in (row or {}).items():
        values = want if isinstance(want, list) else [want]
        keep &= frame[column].isin(values).to_numpy()
    return frame[keep]


def judge(claim, res):
    """The claim's Verdict on a Results folder (module docstring)."""
    rule = RULES[claim.rule]
    missing = sorted({spec["table"] for spec in claim.inputs.values()
                      if res.table(spec["table"]) is None})
    if missing:
        return not_run(", ".join(f"{t}.csv" for t in missing) + " not made yet")
    data = {}
    for name, columns in rule.reads(claim.args).items():
        spec = claim.inputs[name]
        frame = res.table(spec["table"])
        row = spec.get("row") or {}
        absent = [c for c in [*columns, *row] if c not in frame.columns]
        if absent:
            raise ReportError(f"claim {claim.key}: {spec['table']}.csv has no column "
                              f"{', '.join(absent)} (the rule {claim.rule} reads it)")
        chosen = select(frame, row)
        if chosen.empty:
            return not_run(f"no row {row} in {spec['table']}.csv")
        data[name] = chosen[list(dict.fromkeys(columns))]
    return rule(claim, data, **claim.args)


def _cost(claim, res, artifact_of, column):
    """Seconds behind the claim's first input: the rule of the artifact that writes its
    table, and the simulate jobs of the runs the claim's rows of that table use
    (report_inputs.row_runs: the table's provenance, the rows' scene and case)."""
    spec = next(iter(claim.inputs.values()))
    frame = res.table(spec["table"])
    rows = select(frame, spec.get("row")) if frame is not None else pd.DataFrame()
    runs = row_runs(res, spec["table"], rows, spec.get("row"))
    return cost_seconds(res, artifact_of.get(spec["table"], spec["table"]), runs, column)


def cpu_to_reach(cpu, err, target, exponent):
    """CPU seconds that bring our error `err` (at `cpu` seconds) to `target` along
    err ~ CPU^exponent; NaN when a number is missing."""
    if not (cpu > 0 and err > 0 and target > 0 and exponent < 0):
        return math.nan
    return cpu * (target / err) ** (1.0 / exponent)


def report_rows(claims, res, artifact_of=None):
    """One row per claim, in paper.yaml's order (``COLUMNS``)."""
    rows = []
    exponent, _ = error_cost_exponent(res)
    for claim in claims:
        v = judge(claim, res)
        ran = v.verdict != "not run"
        cpu = _cost(claim, res, artifact_of or {}, "cpu_time") if ran else math.nan
        rows.append({
            "key": claim.key, "section": claim.section, "where": claim.where,
            "says": claim.says, "paper": claim.printed, "paper ± means": PM_KINDS[claim.pm],
            "ours": v.ours, "verdict": v.verdict, "why": v.reason, "evidence": v.evidence,
            "cost [s]": _cost(claim, res, artifact_of or {}, "s") if ran else math.nan,
            "CPU [s]": cpu, "paper's error": v.target_err,
            "CPU to the paper's error [s]": cpu_to_reach(cpu, v.err, v.target_err, exponent)})
    return pd.DataFrame(rows, columns=COLUMNS)


def counts(rows):
    """{verdict: number of rows} in the taxonomy's order."""
    c = rows["verdict"].value_counts()
    return {v: int(c.get(v, 0)) for v in VERDICTS}


# The headline's words for each verdict (a count before it).
PLURAL = {"agrees": "agree", "differs, explained": "differ (explained)",
          "differs, unexplained": "differ (unexplained)", "provisional": "provisional",
          "not comparable": "not comparable", "not run": "not run"}


def summary_line(rows):
    """'n published numbers and claims: a agree, ...' (the report's headline)."""
    c = counts(rows)
    return (f"{len(rows)} published numbers and claims: "
            + ", ".join(f"{n} {PLURAL[v]}" for v, n in c.items()) + ".")
