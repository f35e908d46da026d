"""The comparison report: every published number and claim beside ours, with a verdict.

A verdict says what the paper's "±" means (``PM_KINDS``) and decides from that:
- an error of the mean (soft Table I): z = (ours - paper) / hypot(our error, paper's error);
- an rms fluctuation of the instantaneous value (rigid Table I, SPEC) or no error at all:
  the paper's ± is not an error of its mean, so z uses OUR standard error only, and our
  rms is shown beside the paper's ±;
- an exact law (alpha = 2): z with our error;
- a value read from a fit window (Table II): agrees when our local slope reaches the
  paper's value, at the gamma t where it does;
- a qualitative claim: holds or not, by a test on our numbers stated in the row.
|z| <= ``N_SIGMA`` agrees; otherwise a value the scan may have misread (``alternatives``
in config/paper.yaml) that we do match makes the row "ambiguous in scan", else it
disagrees, with the reason stated. A missing result file gives "not yet run", never an
error.

Everything here is a pure function of DataFrames and dicts except ``load_results`` (reads
one results folder) and ``figure_data_uri``; ``build`` returns (markdown, html).
"""

import base64
import html
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = [
    "AGREES", "AMBIGUOUS", "DISAGREES", "MISSING", "N_SIGMA", "PM_KINDS", "Results",
    "benchmark_table", "build", "claim_verdict", "load_results", "paper_keys", "pm",
    "render_html", "render_markdown", "report_rows", "summary_line", "verdict",
]

AGREES, DISAGREES, AMBIGUOUS, MISSING = "agrees", "disagrees", "ambiguous in scan", "not yet run"
N_SIGMA = 2.0
PM_KINDS = {
    "mean": "error of the mean",
    "spread": "rms fluctuation of the instantaneous value, not an error of the mean",
    "none": "no error printed",
    "law": "exact value of a law",
    "window": "read from a fit over a window the paper does not state",
    "claim": "qualitative claim",
    "setting": "a run setting",
}
# Tables the report knows (a section each); any other CSV in tables/ is listed at the end.
KNOWN_TABLES = ("table1", "fig1", "fig2", "gaussian_wall", "table2", "table2_windows",
                "table2_slope", "fig3", "eq17", "velocity_dist", "wall_particle", "fig4",
                "fig5", "fig6", "energy_loading", "error_vs_cost", "stability")
EXTRA_SECTIONS = {
    "error_vs_cost": ("Error against run time", "The statistical error of selected numbers "
                      "against simulated length and CPU seconds, and the soft engine's "
                      "time-step error (`snakemake error_vs_cost`)."),
    "stability": ("Numerical stability", "Stiff and extreme cases, each run for real: the "
                  "measure and 'stable' or the exact error raised (`snakemake stability`)."),
}


# --------------------------------------------------------------------------- verdicts

def verdict(ours, ours_err, paper, paper_err=None, kind="mean", alternatives=(),
            n_sigma=N_SIGMA):
    """Verdict on one number: dict(verdict, z, reason).

    kind "mean": z = (ours - paper) / hypot(ours_err, paper_err); kinds "spread", "none",
    "law": z = (ours - paper) / ours_err (the paper's ± is no error of its mean, so it does
    not enter). |z| <= n_sigma agrees; else a matching reading in `alternatives` makes it
    ambiguous in scan; else it disagrees. NaN ours: not yet run; no error of ours: no z.
    """
    if kind not in ("mean", "spread", "none", "law"):
        raise ValueError(f"verdict: kind {kind!r} has no z-score; use mean, spread, none, law")
    if ours is None or not np.isfinite(ours):
        return {"verdict": MISSING, "z": math.nan, "reason": "no value of ours"}
    pe = paper_err if (kind == "mean" and paper_err is not None) else 0.0
    den = math.hypot(ours_err if ours_err is not None and np.isfinite(ours_err) else 0.0, pe)
    if not den > 0:
        return {"verdict": MISSING, "z": math.nan,
                "reason": "no error estimate of ours (one replica?): no verdict"}
    errs = "our s.e. and the paper's ±" if kind == "mean" else "our s.e. only"
    z = (ours - paper) / den
    if abs(z) <= n_sigma:
        return {"verdict": AGREES, "z": z, "reason": f"|z| = {abs(z):.1f} <= {n_sigma:g} ({errs})"}
    for alt in alternatives or ():
        z_alt = (ours - alt) / den
        if abs(z_alt) <= n_sigma:
            return {"verdict": AMBIGUOUS, "z": z,
                    "reason": f"|z| = {abs(z):.1f} against the printed {paper:g}, but "
                              f"|z| = {abs(z_alt):.1f} against the reading {alt:g} ({errs})"}
    return {"verdict": DISAGREES, "z": z, "reason": f"|z| = {abs(z):.1f} > {n_sigma:g} ({errs})"}


def claim_verdict(holds, evidence):
    """A qualitative claim: holds True/False from a stated test, None when not yet run."""
    if holds is None:
        return {"verdict": MISSING, "z": math.nan, "reason": evidence}
    return {"verdict": AGREES if holds else DISAGREES, "z": math.nan, "reason": evidence}


def pm(x, err=None, digits=2):
    """'x ± err' rounded to `digits` significant digits of err (or 4 of x without err)."""
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "-"
    if err is None or not np.isfinite(err) or err <= 0:
        return f"{x:.4g}"
    dec = max(0, digits - 1 - int(math.floor(math.log10(err))))
    return f"{x:.{dec}f} ± {err:.{dec}f}"


# --------------------------------------------------------------------------- inputs

@dataclass
class Results:
    """What one results folder holds: tables (None when missing), provenance, figures,
    benchmark TSVs."""
    folder: Path
    tables: dict = field(default_factory=dict)
    provenance: dict = field(default_factory=dict)
    figures: dict = field(default_factory=dict)
    benchmarks: pd.DataFrame = field(default_factory=pd.DataFrame)
    fidelity: str = ""

    def table(self, name):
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
    """Read one results folder (results/{fidelity}); a missing or unreadable file is None."""
    folder = Path(folder)
    res = Results(folder=folder, benchmarks=benchmark_table(folder), fidelity=folder.name)
    names = set(KNOWN_TABLES) | {p.stem for p in (folder / "tables").glob("*.csv")}
    for name in sorted(names):
        csv = folder / "tables" / f"{name}.csv"
        try:
            res.tables[name] = pd.read_csv(csv)
        except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError):
            res.tables[name] = None
        try:
            res.provenance[name] = json.loads((folder / "tables" / f"{name}.provenance.json")
                                              .read_text())
        except (OSError, ValueError):
            res.provenance[name] = None
    for png in sorted((folder / "figures").glob("*.png")):
        res.figures[png.stem] = png
    return res


def cost_seconds(res, artifact, case=None, scene=None):
    """Wall seconds an artifact cost: its rule's benchmark plus the simulate jobs of the
    runs its provenance lists (only `case` / `scene` when given). NaN when not run."""
    bench = res.benchmarks
    if bench.empty:
        return math.nan
    own = bench.loc[bench["rule"] == artifact, "s"]
    runs = (res.provenance.get(artifact) or {}).get("runs", [])
    keys = {(r.get("scene"), r.get("case"), int(r.get("replica", -1))) for r in runs
            if (case is None or r.get("case") == case)
            and (scene is None or r.get("scene") == scene)}
    sim = bench[bench["rule"] == "simulate"]
    mask = [(s, c, int(d)) in keys for s, c, d in zip(sim["scene"], sim["case"], sim["seed"])]
    total = float(own.sum()) + float(sim.loc[mask, "s"].sum()) if len(sim) else float(own.sum())
    return total if (len(own) or any(mask)) else math.nan


# --------------------------------------------------------------------------- rows

ENTRY_FIELDS = {"value", "alpha", "clump", "claim"}


def paper_keys(paper):
    """Every published number or claim of config/paper.yaml as a dotted key: a dict with a
    value, alpha, clump or claim field is one entry, a list item is a Table II row
    (table2.rho{rho}_gamma{gamma}), any other number is an entry of its own; strings (what
    the text says of a panel) are shown beside the figures, not judged."""
    keys = []

    def walk(prefix, node):
        if isinstance(node, dict) and not (ENTRY_FIELDS & node.keys()):
            for k, v in node.items():
                walk(f"{prefix}.{k}" if prefix else k, v)
        elif isinstance(node, list):
            for item in node:
                keys.append(f"{prefix}.rho{item['rho']}_gamma{item['gamma']}")
        elif not isinstance(node, str):  # a string is the paper's words, not a number
            keys.append(prefix)
    walk("", paper)
    return keys


def _row(key, artifact, what, paper, kind, ours="-", rms="-", v=None, cost=math.nan,
         paper_pm=""):
    v = v or {"verdict": MISSING, "z": math.nan, "reason": ""}
    return {"key": key, "artifact": artifact, "what": what, "paper": paper,
            "paper ± means": PM_KINDS[kind] if paper_pm == "" else paper_pm, "ours": ours,
            "our rms": rms, "verdict": v["verdict"], "why": v["reason"], "cost [s]": cost}


def _get(frame, **match):
    """The one row of `frame` matching every column = value (None if none)."""
    if frame is None:
        return None
    sel = np.ones(len(frame), dtype=bool)
    for col, val in match.items():
        sel &= (frame[col] == val).to_numpy()
    return None if not sel.any() else frame[sel].iloc[0]


def _table1_rows(res, paper):
    t1, gw = res.table("table1"), res.table("gaussian_wall")
    rows = []
    for system in ("rigid", "soft"):
        for th, ref in paper["table1"][system].items():
            key = f"table1.{system}.{th}"
            kind = "spread" if system == "rigid" else "mean"
            printed = pm(ref["value"], ref["err"]).replace(" ± ", " ± ")
            r = _get(t1, system=system, thermostat=th)
            if r is None:
                rows.append(_row(key, "table1", f"Table I {system}, {th} wall: T", printed, kind,
                                 v=claim_verdict(None, "table1.csv not yet run")))
                continue
            v = verdict(r["ours"], r["ours_err"], ref["value"], ref["err"], kind,
                        ref.get("alternatives", ()))
            if ref.get("doubtful"):
                v["reason"] += f"; scan: {ref['doubtful']}"
            if system == "rigid" and th == "gaussian":
                v["reason"] += "; " + _gaussian_reason(gw, ref["value"])
            rms = pm(r["rms"]) if "rms" in r else "-"
            rows.append(_row(key, "table1", f"Table I {system}, {th} wall: T", printed, kind,
                             pm(r["ours"], r["ours_err"]), rms, v,
                             cost_seconds(res, "table1", case=th, scene=f"table1_{system}")))
    steps = paper["table1"]["soft_average_steps"]
    soft = None if t1 is None else t1[t1["system"] == "soft"]
    if soft is None or "avg_steps_min" not in soft:
        v = claim_verdict(None, "table1.csv not yet run")
        ours = "-"
    else:
        n = int(soft["avg_steps_min"].min())
        v = claim_verdict(n >= steps, f"shortest soft average: {n} steps "
                          f"({res.fidelity} profile)")
        ours = f"{n}"
    rows.append(_row("table1.soft_average_steps", "table1",
                     "Table I soft: averaged over steps after equilibration", f"{steps}",
                     "setting", ours, v=v))
    return rows


def _gaussian_reason(gw, target):
    r = None if gw is None or gw.empty else gw.iloc[0]
    if r is None:
        return "no steady state; gaussian_wall.csv not yet run"
    when = "observed" if r["observed"] else "extrapolated"
    return (f"no steady state: 1/T = a + b ln t with b = {pm(r['b'], r['b_err'])}; ours reaches "
            f"{target:g} at t = {r['t_target']:.3g} ({when}; run to t = {r['t_max']:.3g})")


def _fig1_rows(res, paper=None):
    t1 = res.table("table1")
    rows = []
    claims = [("fig1.gaussian_cools", "Fig. 1(a): the Gaussian wall cools the gas below T_wall"),
              ("fig1.constant_unit_speed",
               "Fig. 1(b): constant wall: T = 1 but every speed becomes sqrt(T_wall)"),
              ("fig1.stochastic_frequency_hold",
               "Fig. 1(c, d): frequency and stochastic walls hold T = T_wall")]
    rigid = None if t1 is None else t1[t1["system"] == "rigid"].set_index("thermostat")
    for key, what in claims:
        v = claim_verdict(None, "table1.csv not yet run")
        ours, cost = "-", math.nan
        if rigid is not None:
            if key == "fig1.gaussian_cools":
                g = rigid.loc["gaussian"]
                v = claim_verdict(bool(g["ours"] + N_SIGMA * g["ours_err"] < 1.0),
                                  f"T + {N_SIGMA:g} s.e. < 1 (Table I runs)")
                ours = pm(g["ours"], g["ours_err"])
                cost = cost_seconds(res, "table1", "gaussian", "table1_rigid")
            elif key == "fig1.constant_unit_speed":
                c = rigid.loc["constant"]
                frac = c["unit_speed_fraction"]
                v = claim_verdict(bool(frac >= 0.99),
                                  f"fraction of final speeds equal to sqrt(T_wall) = {frac:.3f} "
                                  f"(>= 0.99), T = {pm(c['ours'], c['ours_err'])}")
                ours = f"{frac:.3f}"
                cost = cost_seconds(res, "table1", "constant", "table1_rigid")
            else:
                zs = {th: (rigid.loc[th, "ours"] - 1.0) / rigid.loc[th, "ours_err"]
                      for th in ("frequency_a", "stochastic")}
                v = claim_verdict(all(abs(z) <= N_SIGMA for z in zs.values()),
                                  ", ".join(f"{th}: z = {z:.1f} against T = 1"
                                            for th, z in zs.items()))
                ours = ", ".join(pm(rigid.loc[th, "ours"], rigid.loc[th, "ours_err"]) for th in zs)
                cost = sum(cost_seconds(res, "table1", th, "table1_rigid") for th in zs)
        rows.append(_row(key, "fig1", what, "holds", "claim", ours, v=v, cost=cost))
    return rows


def _fig2_rows(res, paper):
    f2 = res.table("fig2")
    r = None if f2 is None or f2.empty else f2.iloc[0]
    value = paper["fig2"]["mean_ke_T"]
    cost = cost_seconds(res, "fig2")
    if r is None:
        miss = claim_verdict(None, "fig2.csv not yet run")
        return [_row("fig2.mean_ke_T", "fig2", "Fig. 2: system mean T", f"{value}", "none",
                     v=miss),
                _row("fig2.no_equipartition", "fig2",
                     "Fig. 2: the particle at the wall well below the mean", "holds", "claim",
                     v=miss)]
    v = verdict(r["mean_T"], r["mean_T_err"], value, None, "none")
    gap = (r["mean_T"] - r["first_T"]) / math.hypot(r["first_T_err"], r["mean_T_err"])
    c = claim_verdict(bool(gap > N_SIGMA), f"T_1 = {pm(r['first_T'], r['first_T_err'])}, "
                      f"{gap:.1f} s.e. below the mean")
    return [_row("fig2.mean_ke_T", "fig2", "Fig. 2: system mean T", f"{value}", "none",
                 pm(r["mean_T"], r["mean_T_err"]), v=v, cost=cost),
            _row("fig2.no_equipartition", "fig2",
                 "Fig. 2: the particle at the wall well below the mean", "holds", "claim",
                 pm(r["first_T"], r["first_T_err"]), v=c, cost=cost)]


def _table2_rows(res, paper):
    t2, slope = res.table("table2"), res.table("table2_slope")
    rows = []
    for ref in paper["table2"]:
        key = f"table2.rho{ref['rho']}_gamma{ref['gamma']}"
        what = f"Table II: alpha, rho = {ref['rho']}, gamma = {ref['gamma']}"
        r, s = _get(t2, rho=ref["rho"], gamma=ref["gamma"]), _get(slope, rho=ref["rho"],
                                                                  gamma=ref["gamma"])
        if s is None:
            rows.append(_row(key, "table2", what, f"{ref['alpha']}", "window",
                             v=claim_verdict(None, "table2_slope.csv not yet run")))
            continue
        fixed = ("" if r is None else f"; config window gamma t [{r['fit_gt_min']:.3g}, "
                 f"{r['fit_gt_max']:.3g}]: alpha = {pm(r['alpha'], r['alpha_err'])}")
        if s["reached"]:
            v = claim_verdict(True, f"our local slope equals {ref['alpha']} at gamma t = "
                              f"{s['gt_cross']:.3g}{fixed}")
            ours = f"reached at gamma t = {s['gt_cross']:.3g}"
        else:
            v = claim_verdict(False, f"never reached: max {s['slope_max']:.3f} at gamma t = "
                              f"{s['gt_at_max']:.3g} (run to gamma t = {s['gt_end']:.3g}){fixed}")
            ours = f"never reached: max {s['slope_max']:.3f}"
        rows.append(_row(key, "table2", what, f"{ref['alpha']}", "window", ours, v=v,
                         cost=cost_seconds(res, "table2", case=s.get("case"))))
    return rows


def _eq17_rows(res, paper=None):
    eq = res.table("eq17")
    if eq is None:
        miss = claim_verdict(None, "eq17.csv not yet run")
        return [_row("eq17.prefactor", "eq17", "Eq. (17): T0 / (1 + 2 e rho U0 t)^2",
                     "holds", "claim", v=miss),
                _row("eq17.alpha", "eq17", "rigid cooling: alpha = 2", "2", "law", v=miss)]
    rows = []
    for r in eq.itertuples():
        factor = math.sqrt(2) * (1 - r.e)
        haff_err = r.C_err / r.C_haff
        z1 = (r.ratio_to_eq17 - 1) / r.ratio_err
        zf = (r.ratio_to_eq17 - factor) / r.ratio_err
        zh = (r.ratio_to_haff - 1) / haff_err
        # Share of the discrepancy with Eq. (17) (in ln C) that the Haff rate removes.
        explained = 1 - abs(math.log(r.ratio_to_haff)) / abs(math.log(r.ratio_to_eq17))
        haff = (f"C / C_Haff = {pm(r.ratio_to_haff, haff_err)} (z = {zh:.1f} against the Haff "
                f"rate)")
        if abs(z1) <= N_SIGMA:
            v = claim_verdict(True, f"C / C_17 = {pm(r.ratio_to_eq17, r.ratio_err)}; {haff}")
        elif explained > 0.5:
            v = claim_verdict(False, f"the printed prefactor misses sqrt(2)(1 - e) = {factor:.4f}"
                              f" (the Haff rate of a 1D gas): C / C_17 = "
                              f"{pm(r.ratio_to_eq17, r.ratio_err)}, z = {zf:.1f} against the "
                              f"factor; {haff}: the Haff rate removes {explained:.0%} of the "
                              f"gap (in ln C), not a failed law")
        else:
            v = claim_verdict(False, f"C / C_17 = {pm(r.ratio_to_eq17, r.ratio_err)}, {haff}: "
                              "the Haff rate does not explain it")
        cost = cost_seconds(res, "eq17", case=r.case)
        rows.append(_row(f"eq17.prefactor.{r.case}", "eq17",
                         f"Eq. (17): T0 / (1 + 2 e rho U0 t)^2, N = {r.N}, e = {r.e}",
                         "holds", "claim", f"C / C_17 = {pm(r.ratio_to_eq17, r.ratio_err)}",
                         v=v, cost=cost))
        err = math.hypot(r.alpha_err, r.alpha_sys)
        va = verdict(r.alpha, err, 2.0, None, "law")
        va["reason"] = va["reason"].replace("our s.e. only", "our s.e. with the window systematic")
        rows.append(_row(f"eq17.alpha.{r.case}", "eq17", f"rigid cooling: alpha = 2, N = {r.N}",
                         "2", "law", pm(r.alpha, err), v=va, cost=cost))
    return rows


def _velocity_rows(res, paper=None):
    vd = res.table("velocity_dist")
    what = "soft cooling: no bimodal velocity distribution"
    if vd is None:
        return [_row("velocity_dist.no_bimodal", "velocity_dist", what, "holds", "claim",
                     v=claim_verdict(None, "velocity_dist.csv not yet run"))]
    soft = vd[vd["system"] == "soft"]
    bc = ", ".join(f"{c}: BC = {b:.2f}" for c, b in zip(soft["case"],
                                                       soft["bimodality_coefficient"]))
    v = claim_verdict(not bool(soft["bimodal"].any()),
                      f"Sarle's bimodality coefficient < 5/9 for every soft case ({bc})")
    return [_row("velocity_dist.no_bimodal", "velocity_dist", what, "holds", "claim",
                 f"max BC = {soft['bimodality_coefficient'].max():.2f}", v=v,
                 cost=cost_seconds(res, "velocity_dist"))]


def _flag(value):
    return str(value).strip().lower() in ("true", "1", "yes", "clump")


# Fig. 4's panels as config/paper.yaml states them (used until it does).
FIG4_PANELS = {"a_reflecting": {"clump": False, "reads": "stays near 0"},
               "b_stochastic": {"clump": True, "reads": "moves right and stays: a clump"},
               "c_stochastic": {"clump": False, "reads": "fluctuates about 0, uniform"},
               "variant": {"clump": False, "reads": "larger oscillation, no clear clump"}}


def _fig4_rows(res, paper=None):
    """Clump / no clump per panel from fig4.csv's own verdict (its rule: the majority of the
    particles in the right-most tenth), and the variant's larger oscillation and period."""
    f4 = res.table("fig4")
    entries = (paper or {}).get("fig4", FIG4_PANELS)
    rows = []
    for case, ref in entries.items():
        if not isinstance(ref, dict):
            continue
        paper_says = "clump" if ref["clump"] else "no clump"
        what = f"Fig. 4 {case}: {ref.get('reads', paper_says)}"
        r = _get(f4, case=case)
        if r is None:
            rows.append(_row(f"fig4.{case}", "fig4", what, paper_says, "claim",
                             v=claim_verdict(None, "fig4.csv not yet run")))
            continue
        holds = r["verdict"] == paper_says
        evidence = (f"{r['verdict']}: right-most tenth holds "
                    f"{pm(r['frac_right'], r['frac_right_err'])} of the particles (clump rule "
                    f">= 0.5), <x> = {pm(r['com_mean'], r['com_err'])}")
        if case == "variant":
            larger = str(r.get("larger_oscillation", "")).strip().lower() == "yes"
            holds = holds and larger
            evidence += (f"; rms of <x> {pm(r['osc_ratio_to_c'], r['osc_ratio_err'])} times "
                         f"panel (c)'s: larger oscillation {'yes' if larger else 'no'}")
        rows.append(_row(f"fig4.{case}", "fig4", what, paper_says, "claim", r["verdict"],
                         v=claim_verdict(bool(holds), evidence),
                         cost=cost_seconds(res, "fig4", case=case)))
    period = (paper or {}).get("fig4", {}).get("variant_period_collision_times")
    if period is not None:
        r = _get(f4, case="variant")
        what = "Fig. 4 variant: period of <x> in collision times"
        if r is None:
            rows.append(_row("fig4.variant_period_collision_times", "fig4", what, f"{period}",
                             "none", v=claim_verdict(None, "fig4.csv not yet run")))
        else:
            err = r["period_in_collision_times"] * r["period_err"] / r["period"]
            rows.append(_row("fig4.variant_period_collision_times", "fig4", what, f"{period}",
                             "none", pm(r["period_in_collision_times"], err),
                             v=verdict(r["period_in_collision_times"], err, period, None, "none"),
                             cost=cost_seconds(res, "fig4", case="variant")))
    n_min = [k for k in (paper or {}).get("fig4", {}) if k.startswith("clustering_N_min")]
    for key in n_min:
        rows.append(_row(f"fig4.{key}", "fig4", "N_min of clustering at e = 0.005 "
                         "(McNamara & Young, quoted)", f"{paper['fig4'][key]}", "none",
                         v=claim_verdict(None, "quoted from McNamara & Young; no run here "
                                         "scans N (N = 100 is below it)")))
    return rows


def _fig5_rows(res, paper):
    f5 = res.table("fig5")
    rows = []
    for name, ref in paper.get("fig5", {}).items():
        if not (isinstance(ref, dict) and "value" in ref):
            continue
        thermostat = "stochastic" if name.startswith("stochastic") else "wall_particle_nh"
        r = None
        if f5 is not None and {"thermostat", "gamma"} <= set(f5.columns):
            r = _get(f5, thermostat=thermostat, gamma=0.01)
        what = f"Fig. 5: T at gamma = 0.01, {thermostat}"
        if r is None:
            rows.append(_row(f"fig5.{name}", "fig5", what, pm(ref["value"], ref["err"]), "mean",
                             v=claim_verdict(None, "fig5.csv not yet run")))
            continue
        v = verdict(r["T_mean"], r["T_err"], ref["value"], ref["err"], "mean")
        if not _flag(r["steady"]):  # the mean is then no steady-state value: say why
            v = {**v, "reason": f"{v['reason']}; the panel has not reached its steady state "
                                f"({r['reason']}, run to t = {r['t_end']:g})"}
        rows.append(_row(f"fig5.{name}", "fig5", what, pm(ref["value"], ref["err"]), "mean",
                         pm(r["T_mean"], r["T_err"]), v=v, cost=cost_seconds(res, "fig5")))
    return rows


def _claim_from_table(res, artifact, key, what, column):
    """A claim whose table carries its own verdict column (True/False) and evidence."""
    t = res.table(artifact)
    if t is None or column not in t:
        return _row(key, artifact, what, "holds", "claim",
                    v=claim_verdict(None, f"{artifact}.csv not yet run"))
    holds = bool(t[column].map(_flag).all())
    evidence = "; ".join(str(e) for e in t.get("evidence", pd.Series(dtype=str)).dropna())
    return _row(key, artifact, what, "holds", "claim", "holds" if holds else "does not hold",
                v=claim_verdict(holds, evidence or f"{column} in {artifact}.csv"),
                cost=cost_seconds(res, artifact))


def _guarded(builder, res, paper):
    """A builder's rows; when a table lacks what it reads, the same rows as not yet run
    (the builder run on no tables), with the reason."""
    try:
        return builder(res, paper)
    except (KeyError, IndexError, TypeError, ValueError, AttributeError) as err:
        rows = builder(Results(folder=res.folder, fidelity=res.fidelity), paper)
        for row in rows:
            row["why"] = f"a table lacks what the report reads ({type(err).__name__}: {err})"
        return rows


def _fig6_rows(res, paper):
    """Exponential profile: ln T falls linearly over the left half, for both thermostats
    (slope below zero by more than 2 errors, reduced chi^2 of the line below 3)."""
    what = "Fig. 6: exponential temperature profiles (ln T linear in X/L, left half)"
    t = res.table("fig6")
    if t is None or not {"slope", "slope_err", "chi2_red", "l", "l_err"} <= set(t.columns):
        return [_row("fig6", "fig6", what, "holds", "claim",
                     v=claim_verdict(None, "fig6.csv not yet run"))]
    holds = bool(((t.slope < -2 * t.slope_err) & (t.chi2_red < 3)).all())
    evidence = "; ".join(f"{r.thermostat}: decay length {pm(r.l, r.l_err)} (X/L), slope "
                         f"{pm(r.slope, r.slope_err)}, chi2_red {r.chi2_red:.2f}"
                         for r in t.itertuples())
    return [_row("fig6", "fig6", what, "holds", "claim", "holds" if holds else "does not hold",
                 v=claim_verdict(holds, evidence), cost=cost_seconds(res, "fig6"))]


def _energy_rows(res, paper):
    """Energy loading: the stochastic wall's input per boundary event at least min_ratio
    (config/paper.yaml's reading of "several orders of magnitude") times the NH wall's."""
    what = "energy loading: stochastic wall orders of magnitude above the NH wall particle"
    t = res.table("energy_loading_ratio")
    if t is None or not {"gamma", "ratio_per_event", "ratio_per_event_err"} <= set(t.columns):
        return [_row("energy_loading", "energy_loading", what, "holds", "claim",
                     v=claim_verdict(None, "energy_loading_ratio.csv not yet run"))]
    min_ratio = (paper or {}).get("energy_loading", {}).get("min_ratio", 100)
    holds = bool((t.ratio_per_event - 2 * t.ratio_per_event_err >= min_ratio).all())
    evidence = "; ".join(f"gamma = {r.gamma:g}: per event "
                         f"{pm(r.ratio_per_event, r.ratio_per_event_err)}, per unit time "
                         f"{pm(r.ratio_per_time, r.ratio_per_time_err)}"
                         for r in t.itertuples())
    evidence += f" (claim read as a ratio >= {min_ratio} by more than 2 errors)"
    return [_row("energy_loading", "energy_loading", what, "holds", "claim",
                 "holds" if holds else "does not hold", v=claim_verdict(holds, evidence),
                 cost=cost_seconds(res, "energy_loading"))]


BUILDERS = (_fig1_rows, _table1_rows, _fig2_rows, _table2_rows, _eq17_rows, _fig4_rows,
            _fig5_rows, _fig6_rows, _energy_rows, _velocity_rows)


def report_rows(res, paper):
    """One row per published number and qualitative claim, in the paper's order."""
    return pd.DataFrame([row for b in BUILDERS for row in _guarded(b, res, paper)])


def summary_line(rows):
    """'n rows: a agree, d disagree (reason stated), m ambiguous in the scan, k not yet run'."""
    c = rows["verdict"].value_counts()
    return (f"{len(rows)} published numbers and claims: {c.get(AGREES, 0)} agree, "
            f"{c.get(DISAGREES, 0)} disagree (each with its reason), {c.get(AMBIGUOUS, 0)} "
            f"ambiguous in the scan, {c.get(MISSING, 0)} not yet run.")


# --------------------------------------------------------------------------- figures

def _sentence(fn, res):
    try:
        return fn(res)
    except (KeyError, IndexError, TypeError, ValueError, AttributeError):
        return "not yet run (its table is missing or lacks a column)"


def _ours_fig1(res):
    f = res.table("fig1")
    return "Mean T over the second half: " + ", ".join(
        f"{r.case} {r.T_second_half:.3f}" for r in f.itertuples()) + "."


def _ours_fig2(res):
    r = res.table("fig2").iloc[0]
    return (f"System mean T = {pm(r['mean_T'], r['mean_T_err'])}; the particle at the wall "
            f"T_1 = {pm(r['first_T'], r['first_T_err'])}.")


def _ours_gaussian(res):
    r = res.table("gaussian_wall").iloc[0]
    return (f"1/T grows like ln t: slope b = {pm(r['b'], r['b_err'])}; T = {r['T_end']:.3f} at "
            f"the end (t = {r['t_max']:.3g}); T = 0.15 at t = {r['t_target']:.3g} "
            f"({'observed' if r['observed'] else 'extrapolated'}).")


def _ours_fig3(res):
    r = _get(res.table("table2"), rho=0.83, gamma=0.001)
    return (f"alpha = {pm(r['alpha'], r['alpha_err'])} over gamma t [{r['fit_gt_min']:.3g}, "
            f"{r['fit_gt_max']:.3g}] ({r['window_source']}), local slope spread "
            f"{r['slope_spread']:.3f} there.")


def _ours_slope(res):
    s = res.table("table2_slope")
    return "Largest local slope per case: " + "; ".join(
        f"rho {r.rho}, gamma {r.gamma}: {r.slope_max:.2f} at gamma t = {r.gt_at_max:.3g}"
        for r in s.itertuples()) + "."


def _ours_eq17(res):
    return " ".join(f"N = {r.N}: C / C_17 = {pm(r.ratio_to_eq17, r.ratio_err)}, C / C_Haff = "
                    f"{r.ratio_to_haff:.3f}, alpha = {pm(r.alpha, r.alpha_err)}."
                    for r in res.table("eq17").itertuples())


def _ours_velocity(res):
    return "Bimodality coefficient (bimodal above 5/9): " + ", ".join(
        f"{r.system} {r.case} {r.bimodality_coefficient:.2f}"
        for r in res.table("velocity_dist").itertuples()) + "."


def _ours_wall_particle(res):
    t = res.table("wall_particle")
    r = t[t["thermostat"] == "wall particle velocity"].iloc[0]
    return (f"The wall particle's <v^2> = {r['v2']:.3f}, <v^4>/<v^2>^2 = {r['kurtosis']:.2f} "
            f"(Maxwellian 3), chi2 per bin {r['chi2_per_bin']:.2f}.")


def _ours_generic(name):
    def sentence(res):
        t = res.table(name)
        return f"{len(t)} rows in {name}.csv (table in its section)." if t is not None else \
            "not yet run"
    return sentence


# stem -> (title, what the paper says it shows, function giving what ours shows)
FIGURES = {
    "fig1": ("Fig. 1", "The Gaussian wall cools the rigid gas below T_wall; the constant wall "
             "holds T = 1 with every speed exactly sqrt(T_wall); stochastic and frequency walls "
             "hold T = 1.", _ours_fig1),
    "gaussian_wall": ("Gaussian wall against ln t", "Table I gives T = 0.15 ± 0.05 for the "
                      "rigid Gaussian wall, as if it were a steady state.", _ours_gaussian),
    "fig2": ("Fig. 2", "No equipartition next to a Gaussian wall: the particle at the wall is "
             "well below the system mean T = 0.62.", _ours_fig2),
    "fig3": ("Fig. 3", "ln T against ln t is a straight line after a transient: T ~ t^-alpha "
             "(alpha = 1.90 at rho = 0.83, weak dissipation).", _ours_fig3),
    "local_slope": ("Local slope behind Table II", "Table II gives one alpha per density and "
                    "dissipation strength (1.16, 1.39, 1.90, 1.59).", _ours_slope),
    "eq17": ("Eq. (17)", "Rigid cooling follows T0 / (1 + 2 e rho U0 t)^2, alpha = 2.",
             _ours_eq17),
    "velocity_dist": ("Velocity distributions", "No bimodal velocity distribution for soft "
                      "particles (McNamara and Young find one for rigid).", _ours_velocity),
    "wall_particle": ("Wall particle + Nose-Hoover", "The tethered wall particle with its "
                      "Nose-Hoover thermostat holds T = 0.99 ± 0.01 (Table I).",
                      _ours_wall_particle),
    "fig4": ("Fig. 4", "Centre of mass: (a) stays near 0, (b) moves right and stays (a clump), "
             "(c) fluctuates about 0.", _ours_generic("fig4")),
    "fig5": ("Fig. 5", "Steady profiles: flat at gamma = 0.001; T = 0.427(6) stochastic, "
             "0.28(1) NH at gamma = 0.01; at gamma = 0.1 NH cools to ~0, the stochastic wall "
             "forms a clump.", _ours_generic("fig5")),
    "fig6": ("Fig. 6", "ln T against X/L is a straight line over the left half: exponential "
             "temperature profiles.", _ours_generic("fig6")),
    "energy_loading": ("Energy loading", "The stochastic wall loads energy several orders of "
                       "magnitude faster than the NH wall particle.",
                       _ours_generic("energy_loading")),
}


def figure_data_uri(path):
    """A PNG as a data: URI, so the HTML page stands alone."""
    return "data:image/png;base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")


# --------------------------------------------------------------------------- document

def _readings(res):
    """The readings of the scan we adopt, one line each with its evidence."""
    t1 = res.table("table1")
    freq = "table1.csv not yet run"
    if t1 is not None and "rms" in t1:
        rig = t1[t1["system"] == "rigid"].set_index("thermostat")
        freq = (f"our rigid rms {rig.loc['frequency_a', 'rms']:.3f} (a) and "
                f"{rig.loc['frequency_b', 'rms']:.3f} (b) against the printed ± 0.13 and 0.09")
    f5 = _get(res.table("fig5"), thermostat="stochastic", gamma=0.01) \
        if res.table("fig5") is not None and "thermostat" in res.table("fig5") else None
    dis = (f"ours T = {pm(f5['T_mean'], f5['T_err'])} against the quoted 0.427(6) (Fig. 5, "
           "stochastic wall, rho = 0.2, gamma = 0.01)" if f5 is not None else
           "Fig. 5 not yet run here; a reference run gave T = 0.44 with D^(1/2) and 0.92 "
           "(flat profiles) with D^(3/2) against the quoted 0.427")
    return [
        ("Dissipation -gamma D^(1/2) dD/dt (the scan garbles the exponent; the viscoelastic "
         "form of Brilliantov et al. the paper cites)", dis),
        ("The wall particle is tethered at x0 = -2^(1/6), one WCA cut-off left of the box edge, "
         "and has mass 1 (the paper puts it at 0, mass unstated)",
         "the lattice start then overlaps nothing; x0 = 0 makes the gas about 1 % denser"),
        ("Frequency thermostat pairing: rigid period 0.0243 and soft every 100th step are "
         "row (a), rigid 2.4299 and soft every step row (b)", freq),
        ("Hard rods of length sigma in a box L are point particles in a box L - N sigma",
         "an exact mapping in 1D (positions shift by i sigma; velocities and collision times "
         "are unchanged), so the point-particle runs stand for rods"),
        ("Table II: weak = gamma 0.001, strong = gamma 0.1; gamma 0.01 is shown too",
         "gamma 0.001 as in Fig. 3, 0.1 the largest gamma of Fig. 5"),
        ("Table I rigid ± is the rms fluctuation of the instantaneous T",
         "ours " + (", ".join(f"{th} {r:.3f}" for th, r in zip(
             t1[t1.system == "rigid"].thermostat, t1[t1.system == "rigid"].rms))
             if t1 is not None and "rms" in t1 else "table1.csv not yet run")
         + " against the printed 0.05, 0.14, 0.03, 0.13, 0.09; sqrt(2/N) = 0.141 for N = 100"),
    ]


def _window_table(res):
    w = res.table("table2_windows")
    if w is None:
        return None
    w = w.copy()
    w["window"] = [f"[{a:g}, {b:g}]" for a, b in zip(w["gt_min"], w["gt_max"])]
    w["alpha"] = [pm(a, e) if c else "-" for a, e, c in
                  zip(w["alpha"], w["alpha_ci68"], w["covered"])]
    return w.pivot_table(index=["rho", "gamma"], columns="window", values="alpha",
                         aggfunc="first", sort=False).reset_index()


def _fmt_cost(x):
    return "-" if not np.isfinite(x) else f"{x:.1f}"


def document(res, paper, meta):
    """The report as a list of blocks: (kind, payload) with kind in h1, h2, p, ul, table,
    figure."""
    rows = report_rows(res, paper)
    shown = rows.assign(**{"cost [s]": rows["cost [s]"].map(_fmt_cost)})
    total = float(res.benchmarks["s"].sum()) if not res.benchmarks.empty else math.nan
    commits = sorted({run.get("git_commit", "unknown") for prov in res.provenance.values()
                      if prov for run in prov.get("runs", [])})
    blocks = [
        ("h1", f"granular1d: the paper's numbers beside ours ({res.fidelity} profile)"),
        ("p", "**" + summary_line(rows) + "**"),
        ("ul", [f"profile: {res.fidelity}",
                f"git commit: {meta.get('git_commit', 'unknown')} (report); runs made at "
                + (", ".join(commits) if commits else "-"),
                "packages: " + ", ".join(f"{k} {v}" for k, v in meta.get("versions", {}).items()),
                f"total wall time of the run (sum of {len(res.benchmarks)} benchmark files): "
                f"{_fmt_cost(total)} s",
                "verdicts: |z| <= 2 agrees; the paper's ± enters z only when it is an error "
                "of the mean; 'ambiguous in scan' = matches a value the scan may have misread"]),
        ("h2", "Verdicts"),
        ("table", shown.drop(columns=["artifact"])),
        ("h2", "Readings we adopt"),
        ("ul", [f"{what}. Evidence: {ev}." for what, ev in _readings(res)]),
    ]
    for name, title, intro in (("table1", "Table I", "ours = replica mean ± standard error; "
                                "rms = fluctuation of the instantaneous T"),
                               ("table2", "Table II (config window)", "alpha over the "
                                "profile's window"),
                               (None, "Table II over common windows in gamma t",
                                "alpha ± t-quantile 68 % half-width over replicas; - = the "
                                "run does not reach the window"),
                               ("table2_slope", "Table II: where our local slope equals the "
                                "paper's alpha", "")):
        blocks.append(("h2", title))
        t = _window_table(res) if name is None else res.table(name)
        if intro:
            blocks.append(("p", intro))
        blocks.append(("table", t) if t is not None else ("p", "*not yet run*"))
    blocks.append(("h2", "Figures"))
    for stem, (title, paper_says, ours_fn) in FIGURES.items():
        png = res.figures.get(stem)
        ours = _sentence(ours_fn, res) if png is not None else "not yet run"
        blocks.append(("figure", {"stem": stem, "title": title, "png": png,
                                  "paper": paper_says, "ours": ours}))
    for name, (title, intro) in EXTRA_SECTIONS.items():
        blocks += [("h2", title), ("p", intro)]
        t = res.table(name)
        blocks.append(("table", t) if t is not None else ("p", "*not yet run*"))
        for stem, png in res.figures.items():
            if stem == name or stem.startswith(name + "_"):
                blocks.append(("figure", {"stem": stem, "title": stem, "png": png,
                                          "paper": "-", "ours": f"see {name}.csv"}))
    other = [n for n, t in res.tables.items() if t is not None and n not in KNOWN_TABLES]
    if other:
        blocks += [("h2", "Other tables"), ("p", ", ".join(f"`{n}.csv`" for n in other))]
    return blocks


def _md_table(frame):
    return frame.to_markdown(index=False, floatfmt=".4g")


def render_markdown(blocks, figure_prefix="../figures/"):
    out = []
    for kind, payload in blocks:
        if kind == "h1":
            out.append(f"# {payload}")
        elif kind == "h2":
            out.append(f"## {payload}")
        elif kind == "p":
            out.append(payload)
        elif kind == "ul":
            out.append("\n".join(f"- {item}" for item in payload))
        elif kind == "table":
            out.append(_md_table(payload))
        elif kind == "figure":
            f = payload
            lines = [f"### {f['title']}", f"- paper: {f['paper']}", f"- ours: {f['ours']}"]
            if f["png"] is not None:
                lines.append(f"\n![{f['stem']}]({figure_prefix}{Path(f['png']).name})")
            out.append("\n".join(lines))
    return "\n\n".join(out) + "\n"


_CSS = ("body{font-family:sans-serif;max-width:80em;margin:auto;padding:1em}"
        "table{border-collapse:collapse;font-size:85%}td,th{border:1px solid #ccc;"
        "padding:2px 6px}img{max-width:48em}.agrees{background:#e6f4e6}"
        ".disagrees{background:#fbe3e3}.ambiguous{background:#fff4d6}.missing{color:#888}")


def _inline(text):
    """Markdown-ish inline text to HTML: escape, then **bold**, *italic*, `code`."""
    t = html.escape(text)
    t = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", t)
    t = re.sub(r"\*(.+?)\*", r"<i>\1</i>", t)
    return re.sub(r"`(.+?)`", r"<code>\1</code>", t)


def _html_table(frame):
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in frame.columns)
    body = []
    for _, r in frame.iterrows():
        cls = {AGREES: "agrees", DISAGREES: "disagrees", AMBIGUOUS: "ambiguous",
               MISSING: "missing"}.get(r.get("verdict"), "")
        cells = "".join(f"<td>{html.escape(_cell(v))}</td>" for v in r)
        body.append(f'<tr class="{cls}">{cells}</tr>')
    return f"<table><tr>{head}</tr>{''.join(body)}</table>"


def _cell(v):
    if isinstance(v, (float, np.floating)):
        return "" if not np.isfinite(v) else f"{v:.4g}"
    return str(v)


def render_html(blocks):
    """One self-contained HTML page: figures embedded as base64 data URIs."""
    out = ["<!DOCTYPE html><html><head><meta charset='utf-8'>",
           f"<title>granular1d report</title><style>{_CSS}</style></head><body>"]
    for kind, payload in blocks:
        if kind in ("h1", "h2"):
            out.append(f"<{kind}>{_inline(payload)}</{kind}>")
        elif kind == "p":
            out.append(f"<p>{_inline(payload)}</p>")
        elif kind == "ul":
            out.append("<ul>" + "".join(f"<li>{_inline(i)}</li>" for i in payload) + "</ul>")
        elif kind == "table":
            out.append(_html_table(payload))
        elif kind == "figure":
            f = payload
            out.append(f"<h3>{_inline(f['title'])}</h3><p><b>paper:</b> {_inline(f['paper'])}"
                       f"<br><b>ours:</b> {_inline(f['ours'])}</p>")
            if f["png"] is not None:
                out.append(f"<img alt='{html.escape(f['stem'])}' "
                           f"src='{figure_data_uri(f['png'])}'>")
    out.append("</body></html>")
    return "\n".join(out)


def build(folder, paper, meta):
    """(markdown, html) of the report on one results folder."""
    blocks = document(load_results(folder), paper, meta)
    return render_markdown(blocks), render_html(blocks)
