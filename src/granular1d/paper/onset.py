"""Collapse onset of the freely cooling rigid gas against N (rule onset): the fraction of
replicas that collapse before a time, and the N where that fraction crosses 1/2.

The paper quotes N_min for e = 0.005 (config/paper.yaml) from McNamara & Young
(Phys. Fluids A 4, 496 (1992)): their estimate of the smallest N that can trigger inelastic
collapse at restitution r, N ~ ln(4 / (1 - r)) / (1 - r); with r = 1 - 2e this is
ln(2/e) / (2e) (`mcnamara_young_N`). A cooling run that has not collapsed by t may still
collapse later, so the fraction grows with t at fixed N: every estimate here is
"before t_cut", stated.

half_crossing: the binomial maximum-likelihood fit of a logistic curve in ln N,
    P(collapse before t_cut | N) = 1 / (1 + exp(-(a + b ln N))),
N_half = exp(-a / b), with a 68 % interval from the delta method on -a / b (observed
Fisher information, in ln N); plus the model-free bracket: the largest N whose exact
(Clopper-Pearson) 68 % interval lies below 1/2 and the smallest N whose interval lies above
it. With no N on one side of 1/2, or a perfect separation (no N with a fraction strictly
between 0 and 1), the fit is undefined: N_half is NaN and only the bracket is given.

`onset_table`: a row per point of the space (`point_row`), `nmin_table` a row per detector
tolerance and cut time, `onset_summary` the sweep in a few numbers (the provenance's).
"""

import math

import numpy as np
import pandas as pd
from scipy import optimize, stats

from .cooling import haff_rate

CONFIDENCE = 0.6827


def mcnamara_young_N(e):
    """McNamara & Young's minimum N for collapse at friction parameter e (r = 1 - 2e)."""
    return math.log(2.0 / e) / (2.0 * e)


def fraction_ci(k, n, confidence=CONFIDENCE):
    """Exact (Clopper-Pearson) interval of a binomial fraction k / n."""
    ci = stats.binomtest(int(k), int(n)).proportion_ci(confidence_level=confidence,
                                                       method="exact")
    return ci.low, ci.high


def _logistic_fit(lnN, k, n):
    """(a, b, covariance) of the binomial logistic MLE, or None if it does not exist."""
    def nll(theta):
        z = theta[0] + theta[1] * lnN
        return float(np.sum(n * np.logaddexp(0.0, z) - k * z))

    def grad(theta):
        p = 1.0 / (1.0 + np.exp(-(theta[0] + theta[1] * lnN)))
        r = n * p - k
        return np.array([r.sum(), (r * lnN).sum()])

    x0 = np.array([-lnN.mean(), 1.0])
    res = optimize.minimize(nll, x0, jac=grad, method="BFGS")
    a, b = res.x
    p = 1.0 / (1.0 + np.exp(-(a + b * lnN)))
    w = n * p * (1 - p)
    info = np.array([[w.sum(), (w * lnN).sum()], [(w * lnN).sum(), (w * lnN ** 2).sum()]])
    if not res.success or b <= 0 or np.linalg.cond(info) > 1e12:
        return None
    return a, b, np.linalg.inv(info)


def half_crossing(N, k, n):
    """The N where the collapsed fraction crosses 1/2 (module docstring): dict with N_half,
    N_half_lo, N_half_hi (68 %, NaN where the fit is undefined), bracket_lo, bracket_hi
    (NaN where no N lies on that side) and the logistic slope b (per unit ln N)."""
    N, k, n = (np.asarray(v, dtype=float) for v in (N, k, n))
    order = np.argsort(N)
    N, k, n = N[order], k[order], n[order]
    ci = np.array([fraction_ci(ki, ni) for ki, ni in zip(k, n)])
    below, above = N[ci[:, 1] < 0.5], N[ci[:, 0] > 0.5]
    out = {"N_half": math.nan, "N_half_lo": math.nan, "N_half_hi": math.nan, "slope": math.nan,
           "bracket_lo": float(below.max()) if below.size else math.nan,
           "bracket_hi": float(above.min()) if above.size else math.nan}
    frac = k / n
    inside = (frac > 0) & (frac < 1)
    if not (inside.any() and (frac < 0.5).any() and (frac > 0.5).any()):
        return out
    fit = _logistic_fit(np.log(N), k, n)
    if fit is None:
        return out
    a, b, cov = fit
    ln_half = -a / b
    g = np.array([-1.0 / b, a / b ** 2])  # gradient of -a/b
    sd = math.sqrt(float(g @ cov @ g))
    z = stats.norm.ppf(0.5 + CONFIDENCE / 2)
    out.update(N_half=math.exp(ln_half), N_half_lo=math.exp(ln_half - z * sd),
               N_half_hi=math.exp(ln_half + z * sd), slope=float(b))
    return out


def collapsed_before(replicas, t_cut):
    """Replicas of one point that collapsed at a time <= t_cut."""
    return sum(1 for r in replicas if r["collapsed"] and r["t"] <= t_cut)


def cut_times(t_end):
    """The decades 1e3 .. below t_end, then t_end: the times the fractions are given at."""
    cuts = [10.0 ** k for k in range(3, 20) if 10.0 ** k < t_end]
    return cuts + [float(t_end)]


def nmin_table(points, paper_N_min):
    """Rows (collapse_tol, t_cut, e, N values, N_half..., paper, McNamara-Young formula) from
    points [(params, replicas)], one row per tolerance and cut time."""
    rows = []
    tols = sorted({p["collapse_tol"] for p, _ in points}, reverse=True)
    t_end = min(p["t_end"] for p, _ in points)
    for tol in tols:
        at = sorted(((p, reps) for p, reps in points if p["collapse_tol"] == tol),
                    key=lambda pr: pr[0]["N"])
        e = at[0][0]["e"]
        for t_cut in cut_times(t_end):
            N = [p["N"] for p, _ in at]
            k = [collapsed_before(reps, t_cut) for _, reps in at]
            n = [len(reps) for _, reps in at]
            rows.append({"collapse_tol": tol, "t_cut": t_cut, "is_t_end": t_cut == t_end,
                         "e": e, "N_values": " ".join(str(int(v)) for v in N),
                         "n_collapsed": " ".join(map(str, k)),
                         "n_replicas": " ".join(map(str, n)),
                         **half_crossing(N, k, n),
                         "paper_N_min": paper_N_min,
                         "mcnamara_young_N": mcnamara_young_N(e)})
    return rows


def point_row(params, replicas, paper_N_min):
    """onset.csv's row of one point of the space: the fraction of its replicas that
    collapsed before t_end with its Clopper-Pearson 68 % interval, their collapse times
    (median, range; the median also in units of the Haff time 1 / C, C = `cooling.haff_rate`
    at rho = N / L), whether N lies above the paper's N_min, and the wall
    seconds of all its replicas."""
    p, reps = params, replicas
    n = len(reps)
    k = sum(r["collapsed"] for r in reps)
    lo, hi = fraction_ci(k, n)
    t = np.array([r["t"] for r in reps if r["collapsed"]])
    C = haff_rate(p["N"] / p["L"], p["e"], p["T0"])
    return {
        "N": p["N"], "e": p["e"], "collapse_tol": p["collapse_tol"], "n_replicas": n,
        "n_collapsed": k, "fraction": k / n, "fraction_lo": lo, "fraction_hi": hi,
        "t_collapse_median": np.median(t) if k else np.nan,
        "t_collapse_min": t.min() if k else np.nan, "t_collapse_max": t.max() if k else np.nan,
        "Ct_collapse_median": C * np.median(t) if k else np.nan, "t_end": p["t_end"],
        "above_paper_N_min": p["N"] > paper_N_min,
        "wall_s": sum(r["wall_s"] for r in reps),
    }


def onset_table(points, paper_N_min):
    """onset.csv from points [(params, replicas)]: a row per point (``point_row``), the
    largest tolerance first, then by N."""
    rows = [point_row(p, reps, paper_N_min) for p, reps in points]
    return pd.DataFrame(rows).sort_values(["collapse_tol", "N"], ascending=[False, True])


def onset_summary(table, nmin, paper_N_min):
    """The sweep in a few numbers, at the largest tolerance: the largest N where no replica
    collapsed, the smallest where at least half did (None where no N), and the N_min
    estimate of the nmin table (its row at t_end)."""
    default = table[table.collapse_tol == table.collapse_tol.max()]
    never = default.N[default.n_collapsed == 0]
    half = default.N[default.fraction >= 0.5]
    onset = {"largest_N_without_collapse": int(never.max()) if len(never) else None,
             "smallest_N_half_collapsed": int(half.min()) if len(half) else None,
             "paper_N_min": paper_N_min, "t_end": float(table.t_end.iloc[0])}
    estimate = nmin[nmin.is_t_end & (nmin.collapse_tol == nmin.collapse_tol.max())].iloc[0]
    onset.update(N_half=estimate.N_half, N_half_lo=estimate.N_half_lo,
                 N_half_hi=estimate.N_half_hi, bracket_lo=estimate.bracket_lo,
                 bracket_hi=estimate.bracket_hi, mcnamara_young_N=estimate.mcnamara_young_N)
    return onset
