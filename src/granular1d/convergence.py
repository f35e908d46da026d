"""How a result's error shrinks with what it costs: run length, replicas, time step.

Statistical error against simulated length, from runs that already exist: the error of
the replica mean of a stationary series is measured on prefixes of every replica's
series (``error_vs_length``: Flyvbjerg-Petersen blocking within each replica, combined
as sqrt(sum err_i^2) / R, and the standard error across replicas beside it). For a number
that is one value per replica (a cooling exponent), the error of an n-replica estimate is
the spread of the estimates over disjoint groups of n replicas (``error_vs_replicas``).
Both should fall as (simulated length)^-1/2 once the length is well above the correlation
time; the blocking error of a short prefix is a lower bound (``plateau`` False).

Time-step error (``drift_rate``): the secular drift of a conserved energy, as the
least-squares slope of E(t) with an error from the slopes of ``n_blocks`` consecutive
blocks (each much longer than the energy's fluctuation time).
"""

import math

import numpy as np

from .analysis import block_average, replica_mean


def prefix_lengths(n, smallest=32):
    """Prefix lengths smallest, 2 smallest, 4 smallest, ... < n, and n itself."""
    if n < smallest:
        return [n]
    out = []
    m = smallest
    while m < n:
        out.append(m)
        m *= 2
    return out + [n]


def error_vs_length(series, smallest=32):
    """Error of the replica mean of stationary series (one per replica, equal lengths) on
    prefixes of n samples: rows {n_samples, n_over_tau, mean, err_block, err_replica,
    plateau, n_replicas}. n_over_tau = n / tau_int, tau_int from blocking the full series
    (mean over replicas): below ~100 blocking underestimates the error (AR(1) test)."""
    series = [np.asarray(s, dtype=float) for s in series]
    n_max = min(s.size for s in series)
    tau = float(np.mean([block_average(s[:n_max])["tau_int_est"] for s in series]))
    rows = []
    for n in prefix_lengths(n_max, smallest):
        stats = [block_average(s[:n]) for s in series]
        mean, sem, R = replica_mean([b["mean"] for b in stats])
        rows.append({
            "n_samples": n,
            "n_over_tau": n / tau,
            "mean": mean,
            "err_block": math.sqrt(sum(b["err"] ** 2 for b in stats)) / R,
            "err_replica": sem,
            "plateau": all(b["plateau"] for b in stats),
            "n_replicas": R,
        })
    return rows


def error_vs_replicas(values):
    """Error of the mean of n replica values, from disjoint groups: for n = 1, 2, 4, ...
    while at least 2 groups remain, the standard deviation (ddof = 1) of the group means.
    Rows {n_replicas, mean, err_groups, n_groups}."""
    v = np.asarray(values, dtype=float)
    rows = []
    n = 1
    while v.size // n >= 2:
        groups = v[: (v.size // n) * n].reshape(-1, n).mean(axis=1)
        rows.append({"n_replicas": n, "mean": float(groups.mean()),
                     "err_groups": float(groups.std(ddof=1)), "n_groups": int(groups.size)})
        n *= 2
    return rows


def drift_rate(t, E, n_blocks=8):
    """Secular drift dE/dt of a series: (slope, error) with the slope from a straight-line
    fit and its error from the spread of the slopes of n_blocks consecutive blocks."""
    t = np.asarray(t, dtype=float)
    E = np.asarray(E, dtype=float)
    slope = float(np.polyfit(t, E, 1)[0])
    m = t.size // n_blocks
    if m < 3:
        return slope, math.nan
    slopes = [np.polyfit(t[k * m:(k + 1) * m], E[k * m:(k + 1) * m], 1)[0]
              for k in range(n_blocks)]
    return slope, float(np.std(slopes, ddof=1) / math.sqrt(n_blocks))
