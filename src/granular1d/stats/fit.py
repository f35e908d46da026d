"""Fits with uncertainties: cooling power laws, exponential profiles, the rigid Haff law.

- Power law T ~ t^-alpha: ``local_slope`` measures -d ln T / d ln t on a log grid;
  ``power_law_window`` picks the fit window by a fixed rule (flat local slope, after the
  transient, before the noise floor); ``fit_power_law`` fits ln T vs ln t with
  ``scipy.stats.linregress``; ``fit_power_law_replicas`` uses one window for all replicas
  and takes the error from their spread (plus a block bootstrap when replicas are few).
- ``fit_exponential_profile``: T(X) = T0 exp(-X / l) (Fig. 6).
- ``fit_cooling_law``: T(t) = T0 / (1 + C t)^2 (rigid cooling, Eq. (17) check);
  ``fit_cooling_law_free``: T0 / (1 + t / tau)^alpha with alpha and tau free.
Every result dict carries the window it was fitted on.
"""

import math

import numpy as np
from scipy import optimize, stats

from .analysis import block_average, mean_curve, replica_mean

__all__ = [
    "fit_cooling_law",
    "fit_cooling_law_free",
    "late_exponent",
    "slope_spread",
    "fit_exponential_profile",
    "fit_power_law",
    "fit_power_law_replicas",
    "local_slope",
    "power_law_window",
]


def _positive_pairs(t, T):
    """Float arrays sorted by t, keeping only finite points with t > 0 and T > 0."""
    t = np.asarray(t, dtype=float).ravel()
    T = np.asarray(T, dtype=float).ravel()
    if t.shape != T.shape:
        raise ValueError(f"t and T differ in length ({t.size} vs {T.size})")
    ok = np.isfinite(t) & np.isfinite(T) & (t > 0) & (T > 0)
    t, T = t[ok], T[ok]
    order = np.argsort(t, kind="stable")
    return t[order], T[order]


def _slope_stderr(x, y):
    """(slope, stderr) of ``scipy.stats.linregress(x, y)`` for n >= 3 finite points, by its
    own arithmetic (same np.cov call, same formulas, so the same floats). Why: the loops
    below fit thousands of 3-20 point windows, and linregress's argument checking costs
    ~1 ms a call, ten times the fit."""
    ssxm, ssxym, _, ssym = np.cov(x, y, bias=1).flat
    if ssxm == 0.0 or ssym == 0.0:
        r = np.nan if ssxym == 0 else 0.0
    else:
        r = min(max(ssxym / np.sqrt(ssxm * ssym), -1.0), 1.0)
    return ssxym / ssxm, np.sqrt((1 - r**2) * ssym / ssxm / (x.size - 2))


def _log_bins(t, T, points_per_decade):
    """Geometric-mean (ln t, ln T) per log-spaced bin of width 1/points_per_decade decades."""
    lt, lT = np.log(t), np.log(T)
    lo, hi = np.log10(t[0]), np.log10(t[-1])
    nbins = max(1, math.ceil((hi - lo) * points_per_decade))
    edges = np.linspace(lo, hi, nbins + 1) * math.log(10.0)
    idx = np.clip(np.searchsorted(edges, lt, side="right") - 1, 0, nbins - 1)
    cnt = np.bincount(idx, minlength=nbins)
    keep = cnt > 0
    bt = np.bincount(idx, weights=lt, minlength=nbins)[keep] / cnt[keep]
    bT = np.bincount(idx, weights=lT, minlength=nbins)[keep] / cnt[keep]
    return bt, bT


def local_slope(t, T, points_per_decade=10, window_decades=0.5, return_err=False):
    """Local exponent s(t) = -d ln T / d ln t, smoothed on a logarithmic grid.

    Rule: the points (t > 0, T > 0) are averaged in log space into bins of width
    1 / ``points_per_decade`` decades (bin centre = mean ln t, bin value = mean ln T, so
    every decade weighs the same whatever the sampling, and multiplicative noise averages
    out); at each bin, s is minus the ``linregress`` slope of the bin values within
    +-``window_decades`` / 2 decades (at least 3 bins). A plain finite difference would
    amplify the noise by 1 / d ln t; the local regression keeps s readable down to the
    noise floor. Bins too near the ends to hold 3 points in the window are dropped.

    Returns (t_centres, slope), both 1-D arrays, plus the regression standard error of each
    slope when ``return_err`` (a noise scale; neighbouring slopes share bins, so correlated).
    """
    t, T = _positive_pairs(t, T)
    if t.size < 3:
        raise ValueError("need at least 3 points with t > 0 and T > 0")
    bt, bT = _log_bins(t, T, points_per_decade)
    half = 0.5 * window_decades * math.log(10.0)
    tc, s, se = [], [], []
    for i in range(bt.size):
        sel = np.abs(bt - bt[i]) <= half + 1e-12
        if sel.sum() < 3:
            continue
        # Only symmetric neighbourhoods, so s is not biased towards one side near the ends.
        if bt[i] - half < bt[0] - 1e-9 or bt[i] + half > bt[-1] + 1e-9:
            continue
        slope, stderr = _slope_stderr(bt[sel], bT[sel])
        tc.append(math.exp(bt[i]))
        s.append(-slope)
        se.append(stderr if np.isfinite(stderr) else 0.0)
    if return_err:
        return np.array(tc), np.array(s), np.array(se)
    return np.array(tc), np.array(s)


def power_law_window(
    t,
    T,
    rel_tol=0.05,
    min_decades=0.5,
    min_slope=0.05,
    n_sigma=0.0,
    points_per_decade=10,
    window_decades=1.0,
):
    """Automatic fit window (t_min, t_max) for T ~ t^-alpha.

    Rule, on the local slopes s_k +- se_k of ``local_slope`` (grid points k):
    1. candidates have s_k > ``min_slope``: T is decaying. The noise floor, where T stops
       falling and s drops to ~0 and scatters, is excluded;
    2. a run of consecutive candidates k = i..j is flat when the slopes, each allowed
       ``n_sigma`` of its own noise, fit in a band of relative width ``rel_tol``:
           max_k (s_k - n_sigma se_k) - min_k (s_k + n_sigma se_k) <= rel_tol * median(s).
       A single power law then describes the run; the transient (s still changing) and the
       bend into the noise floor break it. Default n_sigma = 0 (why: docs/validation.md);
       raise it for very noisy curves that otherwise give ValueError;
    3. each run grows from its first point until the test fails; the run spanning the most
       decades wins (ties: the smaller spread of s) and must span >= ``min_decades``.
    The local slopes here are smoothed over ``window_decades`` = 1 decade (twice the
    ``local_slope`` default): the test is about flatness over >= half a decade, and the
    wider smoothing halves the slope noise. The window is [first, last] grid centre of the
    winning run. The fitted alpha can differ
    from any single local slope by up to ~rel_tol / 2 * alpha when the slope drifts inside
    the tolerance (reported as ``slope_spread`` by ``fit_power_law``). Raises ValueError if
    no run qualifies (no power law at this tolerance: widen ``rel_tol`` or run longer).
    """
    tc, s, se = local_slope(t, T, points_per_decade, window_decades, return_err=True)
    if tc.size < 2:
        raise ValueError("too few points for a local slope; need a longer time span")
    lt = np.log10(tc)
    lo_b, hi_b = s - n_sigma * se, s + n_sigma * se
    best = None  # (span, -spread, i, j)
    n = s.size
    for i in range(n):
        if not s[i] > min_slope:
            continue
        for j in range(i + 1, n):
            if not s[j] > min_slope:
                break
            med = float(np.median(s[i : j + 1]))
            if np.max(lo_b[i : j + 1]) - np.min(hi_b[i : j + 1]) > rel_tol * abs(med):
                break
            key = (round(lt[j] - lt[i], 9), -float(np.ptp(s[i : j + 1])), i, j)
            if best is None or key[:2] > best[:2]:
                best = key
    if best is None or best[0] < min_decades - 1e-9:
        span = 0.0 if best is None else best[0]
        raise ValueError(
            f"no power-law window: longest flat run of the local slope (within {rel_tol:.0%}) "
            f"spans {span:.2f} decades < {min_decades}"
        )
    _, _, i, j = best
    return float(tc[i]), float(tc[j])


def slope_spread(t, T, t_min, t_max, points_per_decade=10, window_decades=1.0):
    """max - min of the local slope (smoothed as in ``power_law_window``: one decade) at the
    grid points inside [t_min, t_max]: how far the curve is from one power law there; NaN
    when no grid point lies inside."""
    try:
        tc, s = local_slope(t, T, points_per_decade, window_decades)
    except ValueError:
        return float("nan")
    inside = (tc >= t_min * (1 - 1e-9)) & (tc <= t_max * (1 + 1e-9))
    return float(np.ptp(s[inside])) if inside.any() else float("nan")


def _slope_spread(t, T, t_min, t_max, window_kw):
    return slope_spread(t, T, t_min, t_max, window_kw.get("points_per_decade", 10),
                        window_kw.get("window_decades", 1.0))


def _window_sensitivity(t, T, t_min, t_max):
    """|alpha(window) - alpha(inner half of the window in ln t)| on one curve (see callers)."""
    t, T = _positive_pairs(t, T)
    a, b = math.log(t_min), math.log(t_max)
    inner = (t >= math.exp(a + 0.25 * (b - a))) & (t <= math.exp(b - 0.25 * (b - a)))
    full = (t >= t_min) & (t <= t_max)
    if inner.sum() < 3 or np.ptp(np.log(t[inner])) == 0:
        return float("nan")
    s_full = stats.linregress(np.log(t[full]), np.log(T[full])).slope
    s_in = stats.linregress(np.log(t[inner]), np.log(T[inner])).slope
    return float(abs(s_full - s_in))


def fit_power_law(t, T, window=None, diagnostics=True, **window_kw):
    """Fit T = prefactor * t^-alpha by ``scipy.stats.linregress`` of ln T on ln t.

    Only points with t_min <= t <= t_max are used; ``window`` = (t_min, t_max) or None for
    the automatic ``power_law_window`` (``window_kw`` passed on). alpha_err is linregress's
    standard error, which assumes independent residuals: for one correlated time series it
    is a lower bound -- use replicas (``fit_power_law_replicas``) for the quoted error.

    ``slope_spread`` = max - min of the local slope (smoothing as in ``power_law_window``)
    at grid points inside the window: how far the curve is from one power law there. alpha
    is an average of the local slope over the window, so a drift inside the tolerance is a
    systematic, window-dependent part not contained in alpha_err.

    ``alpha_sys`` = |alpha - alpha fitted on the inner half (in ln t) of the window|: the
    window sensitivity, a systematic estimate to quote beside alpha_err (it also contains
    the noise of the inner fit, so on a clean power law it is of order alpha_err).

    Returns dict(alpha, alpha_err, alpha_sys, prefactor, prefactor_err, t_min, t_max,
    n_points, rvalue, slope_spread, window_source); without alpha_sys and slope_spread
    when ``diagnostics`` is False (for callers that use only alpha: the two take most of
    the time of a fit).
    """
    t, T = _positive_pairs(t, T)
    source = "given"
    if window is None:
        window = power_law_window(t, T, **window_kw)
        source = "auto"
    t_min, t_max = float(window[0]), float(window[1])
    if not t_min < t_max:
        raise ValueError(f"window [{t_min:g}, {t_max:g}]: start must be before end")
    sel = (t >= t_min) & (t <= t_max)
    if sel.sum() < 3:
        raise ValueError(f"fewer than 3 points in the window [{t_min:g}, {t_max:g}]")
    res = stats.linregress(np.log(t[sel]), np.log(T[sel]))
    pref = math.exp(res.intercept)
    fit = {
        "alpha": float(-res.slope),
        "alpha_err": float(res.stderr),
        "prefactor": pref,
        "prefactor_err": float(pref * res.intercept_stderr),
        "t_min": t_min,
        "t_max": t_max,
        "n_points": int(sel.sum()),
        "rvalue": float(res.rvalue),
        "window_source": source,
    }
    if diagnostics:
        fit["alpha_sys"] = _window_sensitivity(t, T, t_min, t_max)
        fit["slope_spread"] = _slope_spread(t, T, t_min, t_max, window_kw)
    return fit


def check_window(key, window, run_end=None):
    """Refuse a fit window that cannot give a fit, before any work: [start, end] with
    0 <= start < end (<= run_end when given: the run's length in the window's units)."""
    from ..errors import ConfigError

    try:
        lo, hi = (float(w) for w in window)
    except (TypeError, ValueError):
        raise ConfigError(f"{key} = {window!r}: must be [start, end]") from None
    if not (0 <= lo < hi and math.isfinite(hi)):
        raise ConfigError(f"{key} = {list(window)}: needs 0 <= start < end (ordered window)")
    if run_end is not None and hi > run_end * (1 + 1e-12):
        raise ConfigError(f"{key} = {list(window)}: ends after the run ({run_end:g}); "
                          f"allowed end <= {run_end:g}")


def _block_bootstrap_alpha(t, T, window, n_boot, rng):
    """Moving-block bootstrap of alpha over the (ln t, ln T) points inside the window.

    Block length = ceil(2 tau_int) of the fit residuals (tau_int from ``block_average``),
    capped at a quarter of the points, so that correlated stretches of one noisy curve are
    resampled together. Returns the bootstrap standard deviation of alpha.
    """
    t, T = _positive_pairs(t, T)
    sel = (t >= window[0]) & (t <= window[1])
    x, y = np.log(t[sel]), np.log(T[sel])
    m = x.size
    res = stats.linregress(x, y)
    resid = y - (res.intercept + res.slope * x)
    tau = block_average(resid)["tau_int_est"] if m >= 8 else 0.5
    L = int(min(max(1, math.ceil(2.0 * tau)), max(1, m // 4)))
    nblk = math.ceil(m / L)
    alphas = np.empty(n_boot)
    for b in range(n_boot):
        starts = rng.integers(0, m - L + 1, size=nblk)
        idx = (starts[:, None] + np.arange(L)[None, :]).ravel()[:m]
        xb = x[idx]
        if np.ptp(xb) == 0:
            alphas[b] = np.nan
            continue
        alphas[b] = -stats.linregress(xb, y[idx]).slope
    return float(np.nanstd(alphas, ddof=1))


def fit_power_law_replicas(curves, window=None, min_replicas=4, n_boot=400, seed=0, **window_kw):
    """alpha from independent replicas [(t, T), ...] over ONE common window.

    Rule: the window (given, or ``power_law_window`` of the replica-mean curve T_mean(t)
    -- the mean has the least noise, and a common window makes the replica alphas
    comparable) is applied to every replica; alpha_i from ``fit_power_law``; the result is
    the mean of alpha_i with its standard error across replicas (``err_method =
    "replica_sem"``). With fewer than ``min_replicas`` replicas the sem is itself too
    uncertain (or undefined for one), so a moving-block bootstrap over time points is also
    done per replica (``_block_bootstrap_alpha``), combined as sqrt(sum var_i) / n, and the
    LARGER of the two errors is quoted, ``err_method`` naming it ("replica_sem" or
    "block_bootstrap"). ``alpha_sys`` is the window sensitivity (see ``fit_power_law``) of
    the replica-mean curve: a systematic of the window rule, not in alpha_err, which
    shrinks with more replicas while alpha_sys does not.

    ``slope_spread`` (see ``fit_power_law``) is that of the replica-mean curve.

    Returns dict(alpha, alpha_err, err_method, alpha_sys, alpha_sem, alpha_boot_err, alphas,
    n_replicas, t_min, t_max, n_points (per replica), window_source, prefactor, slope_spread).
    """
    curves = list(curves)
    if not curves:
        raise ValueError("no replicas")
    source = "given"
    tm, Tm = mean_curve(curves)
    if window is None:
        window = power_law_window(tm, Tm, **window_kw)
        source = "auto (replica mean)"
    fits = [fit_power_law(t, T, window=window, diagnostics=False) for t, T in curves]
    alphas = np.array([f["alpha"] for f in fits])
    mean, sem, n = replica_mean(alphas)
    boot = float("nan")
    err, method = sem, "replica_sem"
    if n < min_replicas:
        rng = np.random.default_rng(seed)
        sds = [_block_bootstrap_alpha(t, T, window, n_boot, rng) for t, T in curves]
        boot = float(math.sqrt(np.sum(np.square(sds))) / n)
        if not (np.isfinite(sem) and sem >= boot):
            err, method = boot, "block_bootstrap"
    return {
        "alpha": mean,
        "alpha_err": float(err),
        "err_method": method,
        "alpha_sys": _window_sensitivity(tm, Tm, float(window[0]), float(window[1])),
        "alpha_sem": float(sem),
        "alpha_boot_err": boot,
        "alphas": alphas.tolist(),
        "n_replicas": n,
        "t_min": float(window[0]),
        "t_max": float(window[1]),
        "n_points": [f["n_points"] for f in fits],
        "window_source": source,
        "prefactor": float(np.mean([f["prefactor"] for f in fits])),
        "slope_spread": _slope_spread(tm, Tm, float(window[0]), float(window[1]), window_kw),
    }


def _select_range(x, y, yerr, xr, positive_x=False):
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if x.shape != y.shape:
        raise ValueError(f"x and y differ in length ({x.size} vs {y.size})")
    ok = np.isfinite(x) & np.isfinite(y) & (y > 0)
    if positive_x:
        ok &= x >= 0
    if yerr is not None:
        yerr = np.broadcast_to(np.asarray(yerr, dtype=float), y.shape)
        ok &= np.isfinite(yerr) & (yerr > 0)
    if xr is not None:
        ok &= (x >= xr[0]) & (x <= xr[1])
    lo = float(x[ok].min()) if ok.any() else float("nan")
    hi = float(x[ok].max()) if ok.any() else float("nan")
    return x[ok], y[ok], (None if yerr is None else yerr[ok]), lo, hi


def _log_curve_fit(model_log, x, y, yerr, p0):
    """curve_fit of ln y = model_log(x, *p); sigma of ln y = yerr / y (delta method)."""
    sigma = None if yerr is None else yerr / y
    popt, pcov = optimize.curve_fit(
        model_log, x, np.log(y), p0=p0, sigma=sigma, absolute_sigma=yerr is not None,
        maxfev=20000,
    )
    resid = np.log(y) - model_log(x, *popt)
    w = 1.0 if sigma is None else 1.0 / sigma**2
    dof = max(1, x.size - len(popt))
    chi2_red = float(np.sum(w * resid**2) / dof)
    return popt, pcov, chi2_red


def _log_fit_result(name, popt, pcov, chi2, axis, lo, hi, n):
    """Result dict of a two-parameter fit (ln T0, `name`) done by _log_curve_fit."""
    T0 = math.exp(popt[0])
    return {
        name: float(popt[1]),
        f"{name}_err": float(math.sqrt(pcov[1, 1])),
        "T0": T0,
        "T0_err": float(T0 * math.sqrt(pcov[0, 0])),
        f"{axis}_min": lo,
        f"{axis}_max": hi,
        "n_points": int(n),
        "chi2_red": chi2,
    }


def fit_exponential_profile(X, T, T_err=None, x_range=None):
    """Fit T(X) = T0 exp(-X / l) with ``scipy.optimize.curve_fit``.

    Rule: fitted as ln T = ln T0 - X / l (the profile falls by decades and its errors are
    roughly relative, so the log fit weighs every position alike), with sigma(ln T) =
    T_err / T when errors are given (then absolute_sigma=True: parameter errors from the
    stated errors; without them the covariance is scaled by the residuals). Points outside
    ``x_range`` = (x_min, x_max) or with T <= 0 are dropped. Start values from linregress.
    Errors: l_err = sqrt(cov_ll), T0_err = T0 * sqrt(cov of ln T0).

    Returns dict(l, l_err, T0, T0_err, x_min, x_max, n_points, chi2_red).
    """
    x, y, ye, lo, hi = _select_range(X, T, T_err, x_range)
    if x.size < 3:
        raise ValueError("need at least 3 points with T > 0 in the range")
    lr = stats.linregress(x, np.log(y))
    if not lr.slope < 0:
        raise ValueError("profile does not decay in the range; no exponential length")
    p0 = (lr.intercept, -1.0 / lr.slope)

    def model(xx, lnT0, ell):
        return lnT0 - xx / ell

    popt, pcov, chi2 = _log_curve_fit(model, x, y, ye, p0)
    return _log_fit_result("l", popt, pcov, chi2, "x", lo, hi, x.size)


def fit_cooling_law(t, T, T_err=None, t_range=None):
    """Fit the rigid Haff law T(t) = T0 / (1 + C t)^2 with ``scipy.optimize.curve_fit``.

    Rule: fitted as ln T = ln T0 - 2 ln(1 + C t) (cooling spans decades and the kinetic
    temperature of N particles fluctuates by a relative amount ~ N^-1/2, so relative
    residuals are the right metric), sigma(ln T) = T_err / T if given. Start values from
    the exact linearisation T^-1/2 = T0^-1/2 (1 + C t) by linregress. Points outside
    ``t_range`` or with t < 0 or T <= 0 are dropped. Compare C with Eq. (17)'s 2 e rho U0.

    Returns dict(C, C_err, T0, T0_err, t_min, t_max, n_points, chi2_red).
    """
    x, y, ye, lo, hi = _select_range(t, T, T_err, t_range, positive_x=True)
    if x.size < 3:
        raise ValueError("need at least 3 points with t >= 0 and T > 0 in the range")
    lr = stats.linregress(x, y**-0.5)
    a = lr.intercept if lr.intercept > 0 else y[np.argmin(x)] ** -0.5
    C0 = max(lr.slope / a, 1e-12 / max(hi, 1e-300))
    p0 = (math.log(a**-2), C0)

    def model(tt, lnT0, C):
        return lnT0 - 2.0 * np.log1p(C * tt)

    popt, pcov, chi2 = _log_curve_fit(model, x, y, ye, p0)
    return _log_fit_result("C", popt, pcov, chi2, "t", lo, hi, x.size)


def late_exponent(t, T, C, start):
    """Asymptotic exponent of T = T0 / (1 + C t)^alpha: the slope of ln T against
    ln(1 + C t) over C t >= start (a straight line in ln t is biased low at finite C t)."""
    late = np.asarray(C * t >= start)
    return -stats.linregress(np.log1p(C * t[late]), np.log(T[late])).slope


def fit_cooling_law_free(t, T, t_range=None, tau0=None):
    """Fit T(t) = T0 / (1 + t / tau)^alpha with T0, tau and alpha free
    (``scipy.optimize.curve_fit`` on ln T, every sample weighted alike).

    Why: with tau fixed by an early fit, the slope of ln T against ln(1 + t / tau) over a
    finite late window is biased by any error of tau; with tau free the law's own form
    absorbs the crossover, so alpha is the exponent of the whole window. Fitted as
    ln T = ln T0 - alpha ln(1 + t exp(-ln tau)) (ln tau keeps tau > 0). Start values:
    alpha = 2, tau = `tau0` (default: a tenth of the window's end) and T0 from the first
    point. Errors are curve_fit's with the covariance scaled by the residuals: they assume
    independent residuals, so for one correlated curve they are a lower bound (use
    replicas for the quoted error). Points outside ``t_range`` or with t < 0 or T <= 0 are
    dropped.

    Returns dict(alpha, alpha_err, tau, tau_err, T0, T0_err, t_min, t_max, n_points,
    chi2_red).
    """
    x, y, _, lo, hi = _select_range(t, T, None, t_range, positive_x=True)
    if x.size < 4:
        raise ValueError("need at least 4 points with t >= 0 and T > 0 in the range")
    tau0 = hi / 10.0 if tau0 is None else float(tau0)
    if not tau0 > 0:
        raise ValueError(f"tau0 = {tau0!r}: must be > 0")
    lnT0 = math.log(y[np.argmin(x)]) + 2.0 * math.log1p(x.min() / tau0)

    def model(tt, lnT0, alpha, ln_tau):
        return lnT0 - alpha * np.log1p(tt * np.exp(-ln_tau))

    popt, pcov, chi2 = _log_curve_fit(model, x, y, None, (lnT0, 2.0, math.log(tau0)))
    T0, tau = math.exp(popt[0]), math.exp(popt[2])
    return {
        "alpha": float(popt[1]),
        "alpha_err": float(math.sqrt(pcov[1, 1])),
        "tau": tau,
        "tau_err": float(tau * math.sqrt(pcov[2, 2])),
        "T0": T0,
        "T0_err": float(T0 * math.sqrt(pcov[0, 0])),
        "t_min": lo,
        "t_max": hi,
        "n_points": int(x.size),
        "chi2_red": chi2,
    }
