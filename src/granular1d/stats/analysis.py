"""Statistics of time series and of independent replicas.

Two kinds of error bar are used in this project, and every result says which:
- ``block_average``: the error of the mean of ONE correlated time series, by
  Flyvbjerg-Petersen blocking (J. Chem. Phys. 91, 461 (1989)) with the plateau level
  chosen automatically (Jonsson's lag-1 test, Phys. Rev. E 98, 043304 (2018));
- ``replica_mean``: the standard error across independent replicas (ddof = 1).

``mean_curve`` is the one replica-mean curve T(t) of the project.
``equilibration_index`` detects the start of the stationary part by MSER-5
(White, Simulation 69, 323 (1997); White, Cobb & Spratt, WSC 2000). Pure numpy/scipy.
"""

import math

import numpy as np
from scipy import special

from ..errors import SimulationError

__all__ = [
    "NotEquilibratedError",
    "block_average",
    "blocking_levels",
    "equilibration_index",
    "mean_curve",
    "mser_curve",
    "replica_mean",
    "z_score",
]


class NotEquilibratedError(SimulationError):
    """MSER puts the truncation point beyond half of the series: the run is too short."""


def _as_series(x, min_len=2):
    x = np.asarray(x, dtype=float).ravel()
    if x.size < min_len:
        raise ValueError(f"need at least {min_len} samples, got {x.size}")
    if not np.all(np.isfinite(x)):
        raise ValueError("series contains NaN or inf")
    return x


def blocking_levels(x):
    """Flyvbjerg-Petersen blocking table of the error of the mean of a series ``x``.

    Level 0 is the raw series; each level replaces pairs of consecutive values by their
    mean (an odd trailing value is dropped), until fewer than 2 blocks remain. At level k,
    with n_k blocks of biased variance c0_k,
        err_k     = sqrt(c0_k / (n_k - 1))        (error of the mean if blocks were independent)
        err_err_k = err_k / sqrt(2 (n_k - 1))     (its own standard error, Gaussian blocks)
        rho1_k    = lag-1 autocorrelation of the blocked series (used by the plateau test).
    err_k grows with k while blocks are shorter than the correlation time and then levels
    off; the plateau value is the error of the mean.

    Returns a dict of equal-length numpy arrays:
    ``level, block_size, n_blocks, err, err_err, rho1``.
    """
    y = _as_series(x)
    rows = []
    level = 0
    while y.size >= 2:
        n = y.size
        d = y - y.mean()
        c0 = float(np.dot(d, d) / n)
        err = math.sqrt(c0 / (n - 1))
        err_err = err / math.sqrt(2.0 * (n - 1))
        rho1 = float(np.dot(d[:-1], d[1:]) / n / c0) if c0 > 0 else 0.0
        rows.append((level, 2**level, n, err, err_err, rho1))
        m = n // 2
        y = 0.5 * (y[0 : 2 * m : 2] + y[1 : 2 * m : 2])
        level += 1
    cols = list(zip(*rows))
    return {
        "level": np.array(cols[0], dtype=int),
        "block_size": np.array(cols[1], dtype=int),
        "n_blocks": np.array(cols[2], dtype=int),
        "err": np.array(cols[3]),
        "err_err": np.array(cols[4]),
        "rho1": np.array(cols[5]),
    }


def _chi2_quantile(q, df):
    """scipy.stats.chi2.ppf(q, df) by its own formula (the same floats), without importing
    scipy.stats: ~1 s of every pipeline job that needs nothing else from it."""
    return 2.0 * special.gammaincinv(df / 2, q)


def _plateau_level(table, rule, alpha, min_test_blocks=4):
    """Index of the chosen level (see ``block_average``) and whether the test accepted it."""
    n = table["n_blocks"]
    err, ee = table["err"], table["err_err"]
    usable = np.flatnonzero(n >= min_test_blocks)
    if usable.size == 0:
        return 0, False
    last = int(usable[-1])
    if rule == "mtest":
        # M_j = sum_{k>=j} n_k rho1_k^2 ~ chi2(#levels) if all coarser levels are uncorrelated.
        terms = n[: last + 1] * table["rho1"][: last + 1] ** 2
        m_stat = np.cumsum(terms[::-1])[::-1]
        for j in range(last + 1):
            if m_stat[j] < _chi2_quantile(1.0 - alpha, last + 1 - j):
                return j, True
        return last, False
    if rule == "growth":
        # First level whose successor does not exceed it by more than the joint uncertainty.
        for j in range(last):
            if err[j + 1] - err[j] <= math.hypot(ee[j], ee[j + 1]):
                return j, True
        return last, False
    raise ValueError(f"unknown plateau rule {rule!r}; use 'mtest' or 'growth'")


def block_average(x, rule="mtest", alpha=0.01, min_blocks=16):
    """Mean of a correlated series and its error by Flyvbjerg-Petersen blocking.

    Plateau rule (``rule="mtest"``, default): Jonsson's automated blocking. Blocking to
    level j is enough when the blocked series is uncorrelated at j and at every coarser
    level: the statistic M_j = sum_{k>=j} n_k rho1_k^2 (rho1 = lag-1 autocorrelation) is
    then chi-squared with one degree of freedom per level; the chosen level is the first j
    with M_j below the (1 - alpha) quantile. Levels with fewer than 4 blocks are not tested.
    Why: it uses every level at once instead of eyeballing one noisy err curve, and picks the
    finest acceptable level, where err has the smallest own uncertainty.
    ``rule="growth"``: the first level k with err_{k+1} - err_k <= hypot(err_err_k, err_err_{k+1})
    (err has stopped growing beyond its uncertainty); noisier, kept for comparison.

    ``plateau`` is True when the test accepted a level that still has >= ``min_blocks``
    blocks and the next level's err does not exceed it by more than 2 joint standard errors;
    otherwise the series is too short for its correlation time and ``err`` (taken at the
    last testable level) is a lower bound.

    Returns dict(mean, err, err_err, n_blocks, block_size, level, tau_int_est, plateau, rule),
    with tau_int_est = (err / err_0)^2 / 2 in samples (tau_int = 1/2 + sum_k rho_k, so that
    var(mean) = 2 tau_int var(x) / n).
    """
    xs = _as_series(x)
    table = blocking_levels(xs)
    j, accepted = _plateau_level(table, rule, alpha)
    err = float(table["err"][j])
    ee = float(table["err_err"][j])
    n_b = int(table["n_blocks"][j])
    consistent = True
    if j + 1 < table["err"].size:
        jump = table["err"][j + 1] - err
        consistent = bool(jump <= 2.0 * math.hypot(ee, table["err_err"][j + 1]))
    err0 = float(table["err"][0])
    tau = 0.5 * (err / err0) ** 2 if err0 > 0 else 0.5
    return {
        "mean": float(xs.mean()),
        "err": err,
        "err_err": ee,
        "n_blocks": n_b,
        "block_size": int(table["block_size"][j]),
        "level": int(j),
        "tau_int_est": float(tau),
        "plateau": bool(accepted and n_b >= min_blocks and consistent),
        "rule": rule,
    }


def mser_curve(x, batch=5):
    """MSER statistic for each truncation point d (in batches), MSER-5 batching.

    The series is cut into nb = len(x) // batch consecutive batch means z_1..z_nb (trailing
    remainder dropped). For d = 0 .. nb - 2,
        MSER(d) = sum_{j>d} (z_j - zbar_d)^2 / (nb - d)^2,
    i.e. the squared standard error of the mean of the kept batches (White 1997).
    Returns the array MSER(d).
    """
    xs = _as_series(x, min_len=2 * batch)
    nb = xs.size // batch
    z = xs[: nb * batch].reshape(nb, batch).mean(axis=1)
    # Suffix sums give every truncation in O(nb).
    s1 = np.cumsum(z[::-1])[::-1]
    s2 = np.cumsum((z * z)[::-1])[::-1]
    m = nb - np.arange(nb)
    ss = s2 - s1 * s1 / m  # sum of squared deviations of the kept batches
    return np.maximum(ss[:-1], 0.0) / m[:-1] ** 2


def equilibration_index(x, batch=5):
    """Sample index where the stationary part of ``x`` starts, by MSER-5.

    Rule: d* = argmin MSER(d) (see ``mser_curve``) over d = 0 .. nb - m_min batches, with
    m_min = max(10, nb // 20) batches always kept (with only a handful left the statistic
    is erratic and can dip by chance); return d* x batch. Truncating removes the initial
    bias until the gain is outweighed by the loss of data. Following White (1997), a d*
    beyond half of the series means the transient has not clearly ended:
    ``NotEquilibratedError`` is raised (rather than a marker that could be used as an index
    by mistake). Series shorter than 2 x m_min batches raise ValueError.
    """
    curve = mser_curve(x, batch)
    nb = curve.size + 1
    m_min = max(10, nb // 20)
    if nb < 2 * m_min:
        raise ValueError(f"series too short for MSER-{batch}: {nb} batches < {2 * m_min}")
    d = int(np.argmin(curve[: nb - m_min + 1]))
    if d > nb // 2:
        raise NotEquilibratedError(
            f"MSER-{batch} truncation beyond half of the series ({d * batch} of "
            f"{nb * batch} samples): not equilibrated, run longer"
        )
    return d * batch


def replica_mean(values):
    """Mean over independent replicas and its standard error sem = std(ddof=1) / sqrt(n).

    NaN entries are dropped. With fewer than 2 values sem is NaN (no spread to measure).
    Returns (mean, sem, n).
    """
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    n = int(v.size)
    if n == 0:
        return float("nan"), float("nan"), 0
    mean = float(v.mean())
    sem = float(v.std(ddof=1) / math.sqrt(n)) if n >= 2 else float("nan")
    return mean, sem, n


def z_score(ours, ours_err, paper, paper_err=0.0):
    """z = (ours - paper) / sqrt(ours_err^2 + paper_err^2).

    A missing paper error (None) counts as 0. When the combined error is 0 (or any input is
    NaN) the result is NaN, without a warning. Works elementwise on arrays; returns a float
    for scalar input.
    """
    paper_err = 0.0 if paper_err is None else paper_err
    ours_err = 0.0 if ours_err is None else ours_err
    o, oe, p, pe = (np.asarray(a, dtype=float) for a in (ours, ours_err, paper, paper_err))
    den = np.sqrt(oe**2 + pe**2)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.where(den > 0, (o - p) / np.where(den > 0, den, 1.0), np.nan)
    return float(z) if z.ndim == 0 else z


def mean_curve(curves):
    """Replica-mean curve (t, mean T) of curves [(t, T), ...], on the first replica's grid.

    Replicas on a common grid (same parameters) are averaged point by point; otherwise each
    is interpolated in log-log onto the first grid (points with t > 0 and T > 0 only),
    restricted to the common t range.
    """
    t0 = np.asarray(curves[0][0], dtype=float)
    same = all(np.asarray(t).shape == t0.shape and np.allclose(t, t0, rtol=1e-12, atol=0)
               for t, _ in curves)
    if same:
        return t0, np.mean([np.asarray(T, dtype=float) for _, T in curves], axis=0)
    pairs = []
    for t, T in curves:
        t, T = np.asarray(t, dtype=float), np.asarray(T, dtype=float)
        ok = (t > 0) & (T > 0) & np.isfinite(t) & np.isfinite(T)
        order = np.argsort(t[ok], kind="stable")
        pairs.append((t[ok][order], T[ok][order]))
    lo = max(t[0] for t, _ in pairs)
    hi = min(t[-1] for t, _ in pairs)
    grid = pairs[0][0][(pairs[0][0] >= lo) & (pairs[0][0] <= hi)]
    logs = [np.interp(np.log(grid), np.log(t), np.log(T)) for t, T in pairs]
    return grid, np.mean(np.exp(logs), axis=0)
