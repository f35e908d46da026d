"""What one results folder holds, for the report: its tables (``None`` when the file is
missing), their provenance, its figures and the Snakemake benchmark TSVs (job wall and CPU
seconds), and the cost of an artifact from those. Reads files, judges nothing."""

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

@dataclass
class Results:
    """What one results folder holds: tables (absent when the file is), provenance,
    figures, benchmark TSVs."""
    folder: Path
    tables: dict = field(default_factory=dict)
    provenance: dict = field(default_factory=dict)
    figures: dict = field(default_factory=dict)
    benchmarks: pd.DataFrame = field(default_factory=pd.DataFrame)
    fidelity: str = ""

    def table(self, name):
        """The table `name` as a DataFrame, None when its file is missing."""
        return self.tables.get(name)


def benchmark_table(folder):
    """Every Snakemake benchmark TSV under `folder`/benchmarks as one DataFrame: rule,
    scene, case, seed (simulate jobs), s (wall seconds), cpu_time. A job that ran a case's
    replicas a..b (simulate/{scene}/{case}/seeds{a}-{b}.tsv, one_job_per_case) counts as
    one row per replica, each with an equal share of the job's time."""
    rows = []
    root = Path(folder) / "benchmarks"
    for path in sorted(root.rglob("*.tsv")) if root.is_dir() else []:
        try:
            bench = pd.read_csv(path, sep="\t")
        except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError):
            continue
        rel = path.relative_to(root).with_suffix("").parts
        row = {"rule": rel[0], "scene": None, "case": None, "seed": None, "file": str(path)}
        seeds = [None]
        if rel[0] == "simulate" and len(rel) == 4:
            row.update(scene=rel[1], case=rel[2])
            span = re.fullmatch(r"seeds(\d+)-(\d+)", rel[3])
            seeds = (range(int(span[1]), int(span[2]) + 1) if span
                     else [int(re.sub(r"\D", "", rel[3]) or -1)])
        elif len(rel) > 1:
            row["rule"] = "/".join(rel)
        for seed in seeds:
            row = dict(row, seed=seed)
            for col in ("s", "cpu_time"):
                row[col] = float(bench[col].sum()) / len(seeds) if col in bench else math.nan
            rows.append(row)
    cols = ["rule", "scene", "case", "seed", "file", "s", "cpu_time"]
    return pd.DataFrame(rows, columns=cols)


def load_results(folder):
    """Read one results folder (results/{fidelity}). A missing table is absent; one that
    exists but does not parse raises (a broken file is not a step not yet run)."""
    folder = Path(folder)
    res = Results(folder=folder, benchmarks=benchmark_table(folder), fidelity=folder.name)
    for name in sorted(p.stem for p in (folder / "tables").glob("*.csv")):
        res.tables[name] = pd.read_csv(folder / "tables" / f"{name}.csv")
        try:
            res.provenance[name] = json.loads((folder / "tables" / f"{name}.provenance.json")
                                              .read_text())
        except (OSError, ValueError):
            res.provenance[name] = None
    for png in sorted((folder / "figures").glob("*.png")):
        res.figures[png.stem] = png
    return res


RUN_IDENTITY = ("scene", "case")


def _matches(value, wanted):
    """A run's value among a row filter's or the rows' values (numbers to round-off)."""
    for w in wanted:
        try:
            if math.isclose(float(value), float(w), rel_tol=1e-12):
                return True
        except (TypeError, ValueError):
            if str(value) == str(w):
                return True
    return False


def row_runs(res, table, rows, row_filter=None):
    """{(scene, case, replica)} of the runs behind `rows` (a DataFrame) of `table`: the runs
    the table's own provenance lists, narrowed to the rows' `scene` and `case` where the
    table has those columns (two scenes may share a case name: table1's rigid and soft
    walls), else to the run parameters the claim's `row_filter` names (table2_crossings'
    rho). Empty when the provenance lists no runs."""
    runs = (res.provenance.get(table) or {}).get("runs") or []
    ident = [c for c in RUN_IDENTITY if c in rows.columns]
    keys = set()
    for run in runs:
        params = json.loads(run.get("params_json") or "{}")
        if ident:
            ok = any(all(str(run.get(c)) == str(r[c]) for c in ident)
                     for _, r in rows.iterrows())
        else:
            ok = all(_matches(params[c], want if isinstance(want, list) else [want])
                     for c, want in (row_filter or {}).items() if c in params)
        if ok:
            keys.add((run.get("scene"), run.get("case"), int(run.get("replica", -1))))
    return keys


def cost_seconds(res, artifact, runs=(), column="s"):
    """Seconds an artifact cost (`column`: "s" wall, "cpu_time" CPU): its rule's benchmark
    plus the simulate jobs of `runs` ({(scene, case, replica)}, ``row_runs``). NaN when
    not run."""
    bench = res.benchmarks
    if bench.empty:
        return math.nan
    own = bench.loc[bench["rule"] == artifact, column]
    sim = bench[bench["rule"] == "simulate"]
    mask = [(s, c, int(d)) in runs for s, c, d in zip(sim["scene"], sim["case"], sim["seed"])]
    total = (float(own.sum()) + float(sim.loc[mask, column].sum()) if len(sim)
             else float(own.sum()))
    return total if (len(own) or any(mask)) else math.nan


def error_cost_exponent(res):
    """p of the measured law err ~ CPU^p: one slope of ln err against ln CPU seconds over the
    statistical study of error_vs_cost.csv (each quantity its own intercept); (p, how), with
    the random-sampling -1/2 when the table is missing or too short."""
    t = res.table("error_vs_cost")
    if t is None or not {"study", "quantity", "err", "cpu_s"} <= set(t.columns):
        return -0.5, "err ~ CPU^-1/2 (error_vs_cost.csv not made)"
    t = t[(t["study"] == "statistical") & (t["err"] > 0) & (t["cpu_s"] > 0)]
    x = np.log(t["cpu_s"].to_numpy(float))
    y = np.log(t["err"].to_numpy(float))
    for q in t["quantity"].unique():
        m = (t["quantity"] == q).to_numpy()
        x[m], y[m] = x[m] - x[m].mean(), y[m] - y[m].mean()
    if len(x) < 3 or not np.any(x):
        return -0.5, "err ~ CPU^-1/2 (error_vs_cost.csv too short)"
    p = float(np.dot(x, y) / np.dot(x, x))
    return p, f"err ~ CPU^{p:.2f}, measured over {len(x)} points of error_vs_cost.csv"
