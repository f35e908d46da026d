"""Verdicts: the taxonomy, what the paper's "+-" is worth, and the rules that judge a claim.

Taxonomy (``VERDICTS``):
  agrees                 ours and the paper's agree within the stated errors (|z| <= 2);
  differs, explained     they differ, and a number shows why: the paper's formula, the scan,
                         a time-dependent quantity or a definition (``EVIDENCE``);
  differs, unexplained   they differ and nothing here explains it;
  provisional            our run is not steady or not converged: the row says what run
                         would settle it (a match on such a run is provisional too);
  not comparable         ours does not measure what the paper's number is;
  not run                the table the claim names is not there yet.

The paper's error of the mean (``paper_error``), by what its "+-" is:
  mean    the printed error;
  digits  the rounding half-unit of the last printed digit (0.25 -> 0.005);
  spread  an rms of the instantaneous value, sigma: the error of a mean over a run of
          length t_run is sigma sqrt(2 tau / t_run); with our own correlation time tau and,
          the paper not stating its run length, one run as long as one of ours, that is
          sigma x (our one-run error of the mean / our rms), at most sigma (a run shorter
          than a correlation time);
  law     exact (0).
Our error: a replica standard error of n replicas is widened by the t-quantile
t_{n-1}(0.841) (``t_widen``) so that |z| <= 2 keeps its ~95 % meaning for few replicas;
a blocking error without a plateau is a lower bound and the row says so.

A rule is a function (claim, data, **args) -> Verdict registered in ``RULES`` with the
columns it reads of each input (``reads``), so paper.yaml is checked against the tables at
parse time (granular1d.report.claims). `data` holds one DataFrame per input, already restricted
to the claim's rows and to those columns.
"""

import inspect
import math
from dataclasses import dataclass, replace

import numpy as np
from scipy import special

AGREES, EXPLAINED, UNEXPLAINED = "agrees", "differs, explained", "differs, unexplained"
PROVISIONAL, NOT_COMPARABLE, NOT_RUN = "provisional", "not comparable", "not run"
VERDICTS = (AGREES, EXPLAINED, UNEXPLAINED, PROVISIONAL, NOT_COMPARABLE, NOT_RUN)
EVIDENCE = ("the paper's formula", "the scan", "a time-dependent quantity", "a definition")
N_SIGMA = 2.0


@dataclass
class Verdict:
    verdict: str
    reason: str
    ours: str = "-"
    value: float = math.nan  # our number and its error, where there is one (cost, tests)
    err: float = math.nan
    evidence: str = ""  # for differs, explained: one of EVIDENCE
    target_err: float = math.nan  # the paper's error of the mean: the precision to reach

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"unknown verdict {self.verdict!r}")
        if (self.verdict == EXPLAINED) != bool(self.evidence):
            raise ValueError("a 'differs, explained' verdict names its evidence, no other")
        if self.evidence and self.evidence not in EVIDENCE:
            raise ValueError(f"unknown evidence {self.evidence!r}")


def not_run(reason):
    return Verdict(NOT_RUN, reason)


# --------------------------------------------------------------------------- numbers

def pm(x, err=None, digits=2):
    """'x ± err' rounded to `digits` significant digits of err (or 4 of x without err)."""
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "-"
    if err is None or not np.isfinite(err) or err <= 0:
        return f"{x:.4g}"
    dec = max(0, digits - 1 - int(math.floor(math.log10(err))))
    return f"{x:.{dec}f} ± {err:.{dec}f}"


def half_unit(printed):
    """The rounding half-unit of a number as printed: '0.25' -> 0.005, '16' -> 0.5."""
    text = str(printed).strip().lower()
    mantissa, _, exponent = text.partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (-decimals + (int(exponent) if exponent else 0))


def t_widen(n):
    """Factor by which a standard error of n replicas widens to the same coverage as a
    normal 1-sigma interval: t_{n-1}(0.8413) (1 for n = None, a blocking error)."""
    if n is None or not np.isfinite(n):
        return 1.0
    n = int(n)
    if n < 2:
        return math.nan
    return float(special.stdtrit(n - 1, special.ndtr(1.0)))


def paper_error(claim, one_run_err=None, our_rms=None):
    """The paper's error of the mean and how it was obtained (module docstring)."""
    if claim.pm == "mean":
        return claim.err, "its printed error of the mean"
    if claim.pm == "digits":
        u = half_unit(claim.entry.get("printed", repr(claim.value)))
        return u, f"its rounding half-unit {u:g}"
    if claim.pm == "law":
        return 0.0, "exact"
    if claim.pm == "spread":
        if one_run_err is None or not our_rms > 0:
            return math.nan, "an rms with no correlation time of ours to convert it"
        # one run of fewer than ~1 correlation time: its mean is as uncertain as one value
        ratio = min(1.0, one_run_err / our_rms)
        e = claim.err * ratio
        return e, (f"{e:.2g} from its rms {claim.err:g} and our correlation time, for one run "
                   "as long as one of ours (its run length is not stated)")
    raise ValueError(f"{claim.key}: a '{claim.pm}' +- has no error of the mean")


def compare(ours, ours_err, paper, paper_err, n=None):
    """(|z| <= N_SIGMA, z, our widened error): z = (ours - paper) / hypot(t_widen(n) x
    ours_err, paper_err)."""
    e = ours_err * t_widen(n)
    den = math.hypot(e, paper_err)
    z = (ours - paper) / den if den > 0 else math.nan
    return bool(abs(z) <= N_SIGMA), z, e


def _flag(value):
    return str(value).strip().lower() in ("true", "1", "1.0", "yes")


# --------------------------------------------------------------------------- registry

RULES = {}


def rule(reads):
    """Register a rule; `reads` is {input: [columns]} or a function of the claim's args
    giving it (columns named by arguments)."""
    def register(fn):
        sig = inspect.signature(fn)
        kw = [p for p in sig.parameters.values() if p.kind is p.KEYWORD_ONLY]
        fn.params = [p.name for p in kw]
        fn.required = [p.name for p in kw if p.default is p.empty]
        fn.reads = reads if callable(reads) else (lambda args, r=reads: r)
        RULES[fn.__name__] = fn
        return fn
    return register


def _one(frame):
    return frame.iloc[0]


# --------------------------------------------------------------------------- rules

def _number_reads(args):
    cols = [args["value"], args["err"]]
    cols += [args[k] for k in ("n", "steady", "plateau", "t_end") if args.get(k)]
    return {"ours": cols}


@rule(_number_reads)
def number(claim, data, *, value, err, n=None, steady=None, plateau=None, t_end=None):
    """A number against the paper's, each with its error of the mean; a doubtful reading
    of the scan that we match explains a difference; a not steady run makes it provisional."""
    r = _one(data["ours"])
    x, dx = float(r[value]), float(r[err])
    nrep = float(r[n]) if n else None
    pe, how = paper_error(claim)
    ok, z, e = compare(x, dx, claim.value, pe, nrep)
    ours = pm(x, e)
    errs = f"our error{' (t-widened, n = %d)' % nrep if nrep else ''}; the paper's: {how}"
    if plateau and not _flag(r[plateau]):
        errs += "; our blocking error has no plateau: a lower bound"
    if steady and not _flag(r[steady]):
        length = f" (run to t = {float(r[t_end]):.3g})" if t_end else ""
        return Verdict(PROVISIONAL, f"{'matches' if ok else 'differs'} at z = {z:.1f}, but our "
                       f"run is not steady{length}: a run that passes the steady-state test "
                       f"would settle it ({errs})", ours, x, e, target_err=pe)
    if ok:
        return Verdict(AGREES, f"|z| = {abs(z):.1f} <= {N_SIGMA:g} ({errs})", ours, x, e,
                       target_err=pe)
    return _alternative(claim, x, e, pe, z, errs, ours)


def _alternative(claim, x, e, pe, z, errs, ours):
    if not np.isfinite(z):
        return Verdict(PROVISIONAL, f"no error of ours to judge by (one replica?): a run with "
                       f"independent replicas would settle it ({errs})", ours, x, e,
                       target_err=pe)
    for alt in claim.alternatives:
        z_alt = (x - alt) / math.hypot(e, pe)
        if abs(z_alt) <= N_SIGMA:
            return Verdict(EXPLAINED, f"|z| = {abs(z):.1f} against the printed {claim.value:g}, "
                           f"{abs(z_alt):.1f} against the reading {alt:g}: {claim.doubtful} "
                           f"({errs})", ours, x, e, "the scan", pe)
    return Verdict(UNEXPLAINED, f"|z| = {abs(z):.1f} > {N_SIGMA:g} ({errs})", ours, x, e,
                   target_err=pe)


T1 = ["ours", "ours_err", "n_replicas", "rms", "block_err"]


@rule({"ours": T1})
def rms_spread_mean(claim, data):
    """Table I rigid: the printed "+-" is an rms; the paper's error of its mean from it and
    our correlation time (module docstring), against our replica mean."""
    r = _one(data["ours"])
    x, dx, n = float(r["ours"]), float(r["ours_err"]), float(r["n_replicas"])
    one_run = float(r["block_err"]) * math.sqrt(n)
    pe, how = paper_error(claim, one_run, float(r["rms"]))
    ok, z, e = compare(x, dx, claim.value, pe, n)
    errs = (f"our rms {r['rms']:.3f} against the printed {claim.err:g}; the paper's error of "
            f"the mean {how}; ours t-widened, n = {n:.0f}")
    ours = pm(x, e)
    if ok:
        return Verdict(AGREES, f"|z| = {abs(z):.1f} <= {N_SIGMA:g} ({errs})", ours, x, e,
                       target_err=pe)
    return _alternative(claim, x, e, pe, z, errs, ours)


@rule({"ours": T1 + ["T_max", "t_at_T_max", "rms_whole_run"]})
def bounded_by_wall(claim, data, *, bound):
    """Table I rigid, constant wall: ``rms_spread_mean``, with the bound the wall keeps.
    It returns every particle at speed sqrt(T_wall) and elastic collisions only exchange
    velocities, so from T0 = T_wall the gas's T ends at T_wall = `bound`; T_max (the
    largest sampled T of any replica over its whole run, t = 0 included) says whether it
    ever rose above. No mean of this wall can exceed T_max: a reading of the scan above it
    (beyond the paper's error of its mean) is dropped, one at or below it that agrees
    explains the difference (the scan). Our rms over the whole run (the approach from
    T0 included, rms_whole_run) is shown beside the printed one."""
    r = _one(data["ours"])
    top, when = float(r["T_max"]), float(r["t_at_T_max"])
    pe = paper_error(claim, float(r["block_err"]) * math.sqrt(float(r["n_replicas"])),
                     float(r["rms"]))[0]
    held = top <= bound * (1 + 1e-9)
    allowed = tuple(a for a in claim.alternatives if a <= top + N_SIGMA * pe)
    v = rms_spread_mean(replace(claim, alternatives=allowed), data)
    dropped = [f"{a:g}" for a in claim.alternatives if a not in allowed]
    text = (f"T <= {bound:g} at all times: the largest sampled T of every replica's whole run "
            f"is {top:.4f} (t = {when:.3g})" if held else
            f"T rose above {bound:g}: T_max = {top:.4f} at t = {when:.3g}")
    if claim.value > top + N_SIGMA * pe:
        text += f"; the printed {claim.value:g} lies above it, no mean of this wall"
    if dropped:
        text += f" (nor the reading{'s' if len(dropped) > 1 else ''} {', '.join(dropped)})"
    text += (f"; our rms over the whole run, the approach from t = 0 included, is "
             f"{float(r['rms_whole_run']):.3f}")
    return Verdict(v.verdict, f"{v.reason}; {text}", v.ours, v.value, v.err, v.evidence,
                   v.target_err)


@rule({"ours": T1, "decay": ["b", "b_err", "t_target", "observed", "t_max"]})
def no_steady_state(claim, data):
    """A mean of a quantity that keeps drifting (the elastic Gaussian wall: 1/T = a + b ln t):
    equal to the paper's at some time, so a difference is a time-dependent quantity."""
    v = rms_spread_mean(claim, {"ours": data["ours"]})
    d = _one(data["decay"])
    drifts = float(d["b"]) > N_SIGMA * float(d["b_err"])
    when = "observed" if _flag(d["observed"]) else "extrapolated"
    drift = (f"no steady state: 1/T = a + b ln t, b = {pm(d['b'], d['b_err'])}; T = "
             f"{claim.value:g} at t = {float(d['t_target']):.3g} ({when}; our run to t = "
             f"{float(d['t_max']):.3g})")
    if v.verdict == AGREES:
        return Verdict(AGREES, f"{v.reason}; {drift}", v.ours, v.value, v.err,
                       target_err=v.target_err)
    if drifts:
        return Verdict(EXPLAINED, f"{drift}: the paper's number is the temperature of one "
                       f"moment ({v.reason})", v.ours, v.value, v.err,
                       "a time-dependent quantity", v.target_err)
    return v


@rule({"ours": ["ours", "ours_err", "n_replicas"]})
def below(claim, data, *, limit):
    """Ours below `limit` by more than N_SIGMA widened errors."""
    r = _one(data["ours"])
    e = float(r["ours_err"]) * t_widen(float(r["n_replicas"]))
    x = float(r["ours"])
    ok = x + N_SIGMA * e < limit
    return Verdict(AGREES if ok else UNEXPLAINED,
                   f"T = {pm(x, e)}: {'' if ok else 'not '}below {limit:g} by {N_SIGMA:g} errors",
                   pm(x, e), x, e)


@rule({"ours": ["unit_speed_fraction", "ours", "rms"]})
def every_speed_equal(claim, data, *, min_fraction):
    """The constant wall: the fraction of final speeds equal to sqrt(T_wall) to round-off."""
    r = _one(data["ours"])
    frac = float(r["unit_speed_fraction"])
    ok = frac >= min_fraction
    return Verdict(AGREES if ok else UNEXPLAINED,
                   f"fraction of final speeds equal to sqrt(T_wall): {frac:.3f} "
                   f"({'>=' if ok else '<'} {min_fraction:g}); T = {r['ours']:.4f}, rms "
                   f"{r['rms']:.3f}", f"{frac:.3f}", frac)


@rule({"ours": ["thermostat", "ours", "ours_err", "n_replicas"]})
def each_holds(claim, data, *, target):
    """Every selected row equal to `target` within N_SIGMA widened errors."""
    parts, ok_all = [], True
    for _, r in data["ours"].iterrows():
        ok, z, e = compare(float(r["ours"]), float(r["ours_err"]), target, 0.0,
                           float(r["n_replicas"]))
        ok_all &= ok
        parts.append(f"{r['thermostat']}: {pm(r['ours'], e)} (z = {z:.1f})")
    return Verdict(AGREES if ok_all else UNEXPLAINED,
                   f"against T = {target:g}: " + ", ".join(parts), "; ".join(parts))


@rule({"ours": ["mean_T", "mean_T_err", "n_replicas"],
       "same_system": ["ours", "ours_err", "n_replicas"]})
def mean_of_replicas_or_same_system(claim, data):
    """A number measured twice in the pipeline on the same system (Fig. 2's mean T is
    Table I's soft Gaussian entry): the larger widened error of the two is ours, since a
    few replicas' spread can understate the error (docs/report.md)."""
    r, s = _one(data["ours"]), _one(data["same_system"])
    x = float(r["mean_T"])
    e_own = float(r["mean_T_err"]) * t_widen(float(r["n_replicas"]))
    e_same = float(s["ours_err"]) * t_widen(float(s["n_replicas"]))
    e = max(e_own, e_same)
    pe, how = paper_error(claim)
    ok, z, _ = compare(x, e, claim.value, pe)
    errs = (f"our error the larger of this run's {e_own:.2g} and that of the same system in "
            f"Table I, {s['ours']:.3f} ± {e_same:.2g}; the paper's: {how}")
    v = AGREES if ok else UNEXPLAINED
    return Verdict(v, f"|z| = {abs(z):.1f} {'<=' if ok else '>'} {N_SIGMA:g} ({errs})",
                   pm(x, e), x, e, target_err=pe)


@rule({"ours": ["mean_T", "mean_T_err", "first_T", "first_T_err", "n_replicas"]})
def first_below_mean(claim, data):
    """The particle at the wall below the system mean by more than N_SIGMA errors."""
    r = _one(data["ours"])
    k = t_widen(float(r["n_replicas"]))
    gap = (r["mean_T"] - r["first_T"]) / (k * math.hypot(r["first_T_err"], r["mean_T_err"]))
    ok = gap > N_SIGMA
    return Verdict(AGREES if ok else UNEXPLAINED,
                   f"T_1 = {pm(r['first_T'], k * r['first_T_err'])}, {gap:.1f} errors below the "
                   f"mean {pm(r['mean_T'], k * r['mean_T_err'])}",
                   pm(r["first_T"], k * r["first_T_err"]), float(r["first_T"]))


@rule({"master": ["curve_max", "curve_max_err", "gt_at_max", "gt_covered_max",
                   "max_window_alpha", "reached", "gt_cross", "gt_cross_err", "direction"],
       "fit": ["alpha", "alpha_err", "fit_gt_min", "fit_gt_max", "n_replicas"]})
def master_curve_reaches(claim, data):
    """A value read from a fit window the paper does not state: agrees when our local slope
    -d ln T / d ln t takes the paper's value, on the master curve (the local slope against
    gamma t of all gamma of one density together, table2_crossings.csv, curve = all; every
    crossing with its replica error). Never reached: no least-squares window of ln T on ln t
    can exceed the curve's peak (a positively weighted mean of the local slope), so it
    differs, unless the peak lies in the curve's last half-decade of gamma t (the smoothing
    span: it may still be rising), which is provisional."""
    m, f = data["master"].sort_values("gt_cross"), _one(data["fit"])
    e = float(f["alpha_err"]) * t_widen(float(f["n_replicas"]))
    fixed = (f"config window gamma t [{f['fit_gt_min']:.3g}, {f['fit_gt_max']:.3g}]: alpha = "
             f"{pm(f['alpha'], e)}")
    top = m.iloc[0]
    peak = (f"master curve max {pm(top['curve_max'], top['curve_max_err'])} at gamma t = "
            f"{top['gt_at_max']:.3g}")
    crossings = m[m["reached"].map(_flag)]
    if len(crossings):
        where = "; ".join(f"{r['direction']} through it at gamma t = "
                          f"{pm(r['gt_cross'], r['gt_cross_err'])}"
                          for _, r in crossings.iterrows())
        return Verdict(AGREES, f"the local slope of all gamma together takes {claim.value:g}: "
                       f"{where}; {fixed}", where.split(";")[0], float(f["alpha"]), e)
    if top["gt_at_max"] >= top["gt_covered_max"] / math.sqrt(10.0):
        return Verdict(PROVISIONAL, f"not reached, the master curve may still rise at its end "
                       f"({peak}, covered to gamma t = {top['gt_covered_max']:.3g}): a longer "
                       f"run would settle it; {fixed}", f"never reached: {peak}",
                       float(f["alpha"]), e)
    return Verdict(UNEXPLAINED, f"never reached: {peak}, falling after (covered to gamma t = "
                   f"{top['gt_covered_max']:.3g}); no fit window can exceed the peak (largest "
                   f"window alpha {top['max_window_alpha']:.3f}); {fixed}",
                   f"never reached: {peak}", float(f["alpha"]), e)


@rule({"fit": ["alpha", "alpha_err", "slope_spread", "fit_gt_min", "fit_gt_max",
               "n_replicas"],
       "slope": ["rho", "gamma", "slope_max", "gt_at_max", "gt_end"]})
def power_law(claim, data, *, max_spread):
    """ln T linear in ln t: the local slope varies by at most `max_spread` over the fit
    window; otherwise the exponent is a time-dependent quantity (the rows say how much)."""
    f = _one(data["fit"])
    s = data["slope"]
    spread = float(f["slope_spread"])
    if not np.isfinite(spread):
        return Verdict(NOT_COMPARABLE, "no local slope over the fit window gamma t "
                       f"[{f['fit_gt_min']:.3g}, {f['fit_gt_max']:.3g}] (the run is too short "
                       "for it)", f"alpha = {pm(f['alpha'], f['alpha_err'])}")
    window = f"gamma t [{f['fit_gt_min']:.3g}, {f['fit_gt_max']:.3g}]"
    peaks = "; ".join(f"rho {r.rho:g}, gamma {r.gamma:g}: max {r.slope_max:.2f} at gamma t = "
                      f"{r.gt_at_max:.3g} of {r.gt_end:.3g}" for r in s.itertuples())
    ours = f"alpha = {pm(f['alpha'], f['alpha_err'])}, local slope spread {spread:.3f}"
    if spread <= max_spread:
        return Verdict(AGREES, f"local slope within {spread:.3f} (<= {max_spread:g}) over "
                       f"{window}; elsewhere: {peaks}", ours, float(f["alpha"]))
    return Verdict(EXPLAINED, f"the local slope varies by {spread:.3f} (> {max_spread:g}) "
                   f"over {window}: no single exponent ({peaks})", ours, float(f["alpha"]),
                   evidence="a time-dependent quantity")


@rule({"windows": ["rho", "gamma", "gt_min", "gt_max", "covered", "alpha", "alpha_ci68"]})
def gamma_dependence(claim, data, *, max_diff):
    """The paper's alpha depends on gamma at fixed density. Ours over common windows in
    gamma t: if the gammas' alphas agree there (|difference| within N_SIGMA combined 68 %
    half-widths or `max_diff`, far below the paper's differences), the cooling curve
    collapses on gamma t and the paper's dependence is that of its fit windows (a
    definition); otherwise the dependence is real."""
    w = data["windows"]
    w = w[w["covered"].map(_flag)]
    parts, collapse, worst = [], True, 0.0
    for (rho, lo, hi), g in w.groupby(["rho", "gt_min", "gt_max"]):
        if g["gamma"].nunique() < 2:
            continue
        a, e = g["alpha"].to_numpy(float), g["alpha_ci68"].to_numpy(float)
        i, j = int(np.argmax(a)), int(np.argmin(a))
        z = (a[i] - a[j]) / math.hypot(e[i], e[j])
        worst = max(worst, a[i] - a[j])
        collapse &= bool(z <= N_SIGMA or a[i] - a[j] <= max_diff)
        parts.append(f"rho {rho:g}, gamma t [{lo:g}, {hi:g}]: alpha "
                     + " / ".join(f"{x:.2f}" for x in a) + f" (z = {z:.1f})")
    if not parts:
        return Verdict(NOT_COMPARABLE, "no window in gamma t is covered by two gammas' runs")
    text = "; ".join(parts)
    if collapse:
        return Verdict(EXPLAINED, f"on common windows in gamma t the gammas' alphas differ by "
                       f"at most {worst:.3f} (within errors or {max_diff:g}): the paper's "
                       f"dependence on gamma is that of fit windows at different gamma t; {text}",
                       f"collapse on gamma t (max difference {worst:.3f})",
                       evidence="a definition")
    return Verdict(AGREES, f"alpha depends on gamma at equal gamma t (a difference up to "
                   f"{worst:.3f}): {text}", f"max difference {worst:.3f}")


@rule({"slope": ["rho", "gamma", "slope_max", "gt_at_max", "gt_end"]})
def approaches(claim, data, *, target, tol):
    """The largest local slope of the selected runs within `tol` of `target` (the adopted
    reading of "approaches")."""
    s = data["slope"]
    best = s.loc[s["slope_max"].idxmax()]
    ok = abs(best["slope_max"] - target) <= tol
    text = "; ".join(f"rho {r.rho:g}, gamma {r.gamma:g}: max {r.slope_max:.3f} at gamma t = "
                     f"{r.gt_at_max:.3g}" for r in s.itertuples())
    return Verdict(AGREES if ok else UNEXPLAINED,
                   f"largest local slope {best['slope_max']:.3f} {'within' if ok else 'beyond'} "
                   f"{tol:g} of {target:g} ({text})", f"max slope {best['slope_max']:.3f}",
                   float(best["slope_max"]))


@rule({"ours": ["N", "e", "ratio_to_eq17", "ratio_err", "C", "C_err", "C_haff", "n_replicas"]})
def rate_prefactor(claim, data, *, haff_tol):
    """Eq. (17)'s rate 2 e rho U0 against ours: agrees within errors; a difference that the
    Haff rate 4 rho e (1 - e) sqrt(T0 / pi) (sqrt(2)(1 - e) times the printed one) removes
    to within `haff_tol` (relative) is the printed formula's."""
    r = _one(data["ours"])
    k = t_widen(float(r["n_replicas"]))
    ok, z, e = compare(float(r["ratio_to_eq17"]), float(r["ratio_err"]), 1.0, 0.0,
                       float(r["n_replicas"]))
    haff = float(r["C"]) / float(r["C_haff"])
    haff_err = k * float(r["C_err"]) / float(r["C_haff"])
    factor = math.sqrt(2) * (1 - float(r["e"]))
    ours = f"C / C_17 = {pm(r['ratio_to_eq17'], e)}"
    text = f"{ours}, C / C_Haff = {pm(haff, haff_err)}"
    if ok:
        return Verdict(AGREES, f"{text} (|z| = {abs(z):.1f})", ours, float(r["ratio_to_eq17"]), e)
    if abs(haff - 1) <= haff_tol + N_SIGMA * haff_err:
        return Verdict(EXPLAINED, f"the printed rate misses sqrt(2)(1 - e) = {factor:.4f} "
                       f"(the Haff rate of a 1D gas): {text}, within {haff_tol:.0%} of the Haff "
                       "rate", ours, float(r["ratio_to_eq17"]), e, "the paper's formula")
    return Verdict(UNEXPLAINED, f"{text}: neither rate holds", ours,
                   float(r["ratio_to_eq17"]), e)


def _law_exponent_reads(args):
    drift = ["rate_first", "rate_first_err", "rate_last", "rate_last_err",
             "rate_to_speeds_end", "rate_to_speeds_end_err", "alpha_last_decade",
             "alpha_last_decade_err", "gap_spread_end", "free_window_Ct_min"]
    return {"ours": [args["value"], args["err"], args["sys"], "n_replicas"]
            + (drift if args.get("homogeneous_tol") is not None else [])}


@rule(_law_exponent_reads)
def law_exponent(claim, data, *, value, err, sys, homogeneous_tol=None):
    """An exact exponent (alpha = 2) against ours: our error is the widened replica error
    combined with the window systematic `sys` (the change of the fitted exponent when the
    window starts ten times later), the same rule for every N.

    A difference is explained (a time-dependent quantity) when the law holds with a
    prefactor that drifts, Haff's law being dT/dt = -A T^(3/2) with A fixed by the shape of
    the speed distribution: (1) the rate coefficient (d T^(-1/2) / dt over Haff's
    Maxwellian rate) falls from the window's first decade to the run's last by more than
    N_SIGMA errors; (2) at the end it equals the Haff rate of the gas's own final speeds
    within `homogeneous_tol` (homogeneous cooling: no clustering); (3) the exponent rises:
    over the last decade it lies above ours by more than N_SIGMA statistical errors (the
    systematic is this drift) and not above the law's. A falling A gives any window an
    exponent below the law's (A ~ t^-d: alpha = 2 (1 - d)), which no fixed-alpha form can
    absorb."""
    r = _one(data["ours"])
    x = float(r[value])
    e_stat = float(r[err]) * t_widen(float(r["n_replicas"]))
    e = math.hypot(e_stat, float(r[sys]))
    ok, z, _ = compare(x, e, claim.value, 0.0)
    why = (f"|z| = {abs(z):.1f} with our replica error {e_stat:.2g} and the window systematic "
           f"{float(r[sys]):.2g}")
    if ok or homogeneous_tol is None:
        return Verdict(AGREES if ok else UNEXPLAINED, why, pm(x, e), x, e)
    k = t_widen(float(r["n_replicas"]))
    falls = (r["rate_first"] - r["rate_last"]
             > N_SIGMA * k * math.hypot(r["rate_first_err"], r["rate_last_err"]))
    own = abs(r["rate_to_speeds_end"] - 1.0) <= homogeneous_tol
    e_last = k * float(r["alpha_last_decade_err"])
    a_last = float(r["alpha_last_decade"])
    z_last = (a_last - claim.value) / e_last
    rises = (a_last - x > N_SIGMA * math.hypot(e_last, e_stat)
             and a_last <= claim.value + N_SIGMA * e_last)
    own_rate = pm(r["rate_to_speeds_end"], k * r["rate_to_speeds_end_err"])
    drift = (f"the rate coefficient of T^-1/2 is {pm(r['rate_first'], k * r['rate_first_err'])}"
             f" of Haff's Maxwellian rate over C_Haff t in [{r['free_window_Ct_min']:g}, "
             f"{10 * r['free_window_Ct_min']:g}] and {pm(r['rate_last'], k * r['rate_last_err'])}"
             f" over the last decade, there {own_rate}"
             f" times the Haff rate of the final speeds (gap spread {r['gap_spread_end']:.2f}, "
             f"uniform 1); over the last decade alpha = "
             f"{pm(r['alpha_last_decade'], e_last)} (|z| = {abs(z_last):.1f})")
    if falls and own and rises:
        return Verdict(EXPLAINED, f"{why}: the law's prefactor drifts as the speed "
                       f"distribution leaves the Maxwellian start, so no fixed alpha fits the "
                       f"window and the exponent rises toward the law's; {drift}", pm(x, e), x, e,
                       "a time-dependent quantity")
    return Verdict(UNEXPLAINED, f"{why}; {drift}", pm(x, e), x, e)


@rule({"ours": ["system", "case", "bimodality_coefficient", "dip_depth", "dip_z",
                "dip_depth_rest", "dip_z_rest", "replica_dip_min", "replica_dip_min_z",
                "replica_dip_max", "replica_dip_max_z", "bulk_u_rms", "t_first", "t_final",
                "dip_depth_first", "dip_z_first"]})
def unimodal(claim, data, *, max_dip, min_z):
    """No bimodal distribution: bimodal means a histogram dip between a mode on either side
    of the mean deeper than `max_dip` of the lower mode and significant by more than `min_z`
    Poisson errors (modes.two_mode_dip), judged on the replicas' final velocities pooled
    each in its own frame (its bulk velocity removed: dip_depth_rest, dip_z_rest). Why:
    a gas moving as a whole between the walls shifts its distribution, and replicas with
    different bulk velocities pooled in the lab frame mix shifted copies of one shape into
    a dip no single gas has. Beside it the row gives the lab-frame dip, the smallest and
    largest dip of one replica alone, the rms bulk velocity and the dip at the earliest
    stored time, so it says whether a dip is the pooling's or every gas's own. Sarle's
    coefficient (> 5/9) also trips on a flat top (uniform: 0.555): shown, not judged."""
    rows = data["ours"]

    def two_modes(depth, z):
        return (rows[depth] > max_dip) & (rows[z] > min_z)

    def one(r):
        text = (f"{r.case}: dip {r.dip_depth_rest:.2f} (z = {r.dip_z_rest:.1f}) in each "
                f"replica's own frame, {r.dip_depth:.2f} (z = {r.dip_z:.1f}) pooled in the lab "
                f"frame, {r.replica_dip_min:.2f} (z = {r.replica_dip_min_z:.1f}) to "
                f"{r.replica_dip_max:.2f} (z = {r.replica_dip_max_z:.1f}) in one replica "
                f"alone; bulk velocity rms {r.bulk_u_rms:.2f} of the rms speed")
        if r.t_first < r.t_final:
            text += (f"; own-frame dip {r.dip_depth_first:.2f} (z = {r.dip_z_first:.1f}) at "
                     f"t = {r.t_first:.3g}, {r.dip_depth_rest:.2f} at t = {r.t_final:.3g}")
        return text + f"; BC {r.bimodality_coefficient:.2f}"

    bimodal = two_modes("dip_depth_rest", "dip_z_rest")
    ok = not bool(bimodal.any())
    if ok:
        pooling = bool(two_modes("dip_depth", "dip_z").any())
        why = (": the lab-frame dip is the pooling of replicas moving at different bulk "
               "velocities" if pooling else "")
    else:
        alone = bool(two_modes("replica_dip_min", "replica_dip_min_z")[bimodal].all())
        why = (": not the pooling, every replica alone has it" if alone else
               ": not the bulk motion (the dip stays in each replica's own frame)")
    text = (f"{'no' if ok else 'a'} dip deeper than {max_dip:g} at z > {min_z:g} between two "
            f"modes of the gas's own velocities{why} ("
            + "; ".join(one(r) for r in rows.itertuples()) + ")")
    return Verdict(AGREES if ok else UNEXPLAINED, text,
                   f"max dip {rows['dip_depth_rest'].max():.2f}",
                   float(rows["dip_depth_rest"].max()))


def _unless_x_drifts(r, ok, text):
    """Fig. 4's verdict on one row: provisional while <x> still drifts."""
    if not _flag(r["steady"]):
        return Verdict(PROVISIONAL, f"{text}; <x> still drifts: a longer run would settle it",
                       r["verdict"])
    return Verdict(AGREES if ok else UNEXPLAINED, text, r["verdict"])


@rule({"ours": ["verdict", "frac_right", "frac_right_err", "com_mean", "com_err", "steady"]})
def clump(claim, data, *, clump):
    """Fig. 4: clump or none, by the fig4 table's own rule (the majority of the particles
    in the right-most tenth); a match on a drifting run is provisional."""
    r = _one(data["ours"])
    want = "clump" if clump else "no clump"
    ok = r["verdict"] == want
    text = (f"{r['verdict']}: the right-most tenth holds {pm(r['frac_right'], r['frac_right_err'])}"
            f" of the particles (clump: >= 0.5), <x> = {pm(r['com_mean'], r['com_err'])}")
    return _unless_x_drifts(r, ok, text)


@rule({"ours": ["verdict", "frac_right", "frac_right_err", "osc_ratio_to_c", "osc_ratio_err",
                "larger_oscillation", "steady"]})
def larger_oscillation_no_clump(claim, data):
    """Fig. 4 variant: no clump, and <x> oscillating more than in panel (c)."""
    r = _one(data["ours"])
    larger = str(r["larger_oscillation"]).strip().lower() == "yes"
    ok = r["verdict"] == "no clump" and larger
    text = (f"{r['verdict']} (right-most tenth {pm(r['frac_right'], r['frac_right_err'])}); rms "
            f"of <x> {pm(r['osc_ratio_to_c'], r['osc_ratio_err'])} times panel (c)'s")
    return _unless_x_drifts(r, ok, text)


@rule({"ours": ["period_in_collision_times", "period", "period_err"]})
def period(claim, data):
    """A period printed without an error (digits) against ours with the replicas' error."""
    r = _one(data["ours"])
    x = float(r["period_in_collision_times"])
    e = x * float(r["period_err"]) / float(r["period"])
    pe, how = paper_error(claim)
    ok, z, _ = compare(x, e, claim.value, pe)
    return Verdict(AGREES if ok else UNEXPLAINED,
                   f"|z| = {abs(z):.1f} (the paper's error: {how})", pm(x, e), x, e,
                   target_err=pe)


@rule({"ours": ["collapse_tol", "t_cut", "N_half", "N_half_lo", "N_half_hi",
                 "bracket_lo", "bracket_hi", "mcnamara_young_N"]})
def onset_crossing(claim, data):
    """A threshold in N against the N where half of the replicas have collapsed before t
    (onset_nmin.csv: a logistic fit in ln N, and the model-free bracket of the sweep's
    points), at the sweep's t_end and largest detector tolerance. Agrees inside the bracket;
    a paper number equal to McNamara & Young's formula ln(2/e)/(2e) and outside it differs,
    explained by the paper's formula (a formula value, not a measured threshold)."""
    t = data["ours"]
    t = t[t["collapse_tol"] == t["collapse_tol"].max()]
    t = t.sort_values("t_cut")
    early, last = t.iloc[0], t.iloc[-1]  # the last cut is the sweep's t_end
    ours = (f"{last.N_half:.0f} [{last.N_half_lo:.0f}, {last.N_half_hi:.0f}] "
            f"(bracket {last.bracket_lo:.0f}-{last.bracket_hi:.0f})")
    trend = (f"half the replicas collapse before t = {last.t_cut:.3g} at N = {ours}; "
             f"before t = {early.t_cut:.3g} at N = {early.N_half:.0f}: the crossing falls as "
             "more time is allowed")
    if not np.isfinite(last.N_half):
        return Verdict(NOT_COMPARABLE, f"the sweep's points do not resolve the crossing ({ours})",
                       ours)
    if last.bracket_lo < claim.value <= last.bracket_hi:
        return Verdict(AGREES, trend, ours, float(last.N_half))
    if abs(claim.value - last.mcnamara_young_N) <= 0.5:
        return Verdict(EXPLAINED, f"{claim.value:g} is McNamara & Young's formula ln(2/e)/(2e) = "
                       f"{last.mcnamara_young_N:.1f}, not a measured threshold; {trend}", ours,
                       float(last.N_half), evidence="the paper's formula")
    return Verdict(UNEXPLAINED, trend, ours, float(last.N_half))


F5 = ["panel", "thermostat", "gamma", "T_mean", "T_err", "T_err_plateau", "steady", "t_end",
      "T_first_bin", "T_last_bin", "rho_max", "right_tenth_fraction"]


def _steady_or_settle(rows):
    bad = rows[~rows["steady"].map(_flag)]
    if bad.empty:
        return ""
    return ("; not steady: panel(s) " + ", ".join(f"({p}) to t = {t:.3g}" for p, t in
                                                  zip(bad["panel"], bad["t_end"]))
            + ": runs that pass the steady-state test would settle it")


def _provisional_if_drifting(rows, ok, text, ours):
    settle = _steady_or_settle(rows)
    if settle:
        return Verdict(PROVISIONAL, f"{'holds' if ok else 'fails'}: {text}{settle}", ours)
    return Verdict(AGREES if ok else UNEXPLAINED, text, ours)


@rule({"ours": F5})
def flat_and_equal(claim, data, *, max_tilt):
    """Fig. 5 (a) = (d): both panels' T profiles flat (|T first bin - T last bin| <=
    `max_tilt` x T) and their mean T equal within N_SIGMA errors."""
    rows = data["ours"]
    if len(rows) != 2:
        return not_run(f"{len(rows)} panel(s) of the two in fig5.csv")
    a, b = rows.iloc[0], rows.iloc[1]
    z = (a["T_mean"] - b["T_mean"]) / math.hypot(a["T_err"], b["T_err"])
    tilts = [abs(r["T_first_bin"] - r["T_last_bin"]) / r["T_mean"] for _, r in rows.iterrows()]
    ok = abs(z) <= N_SIGMA and max(tilts) <= max_tilt
    text = (f"T = {pm(a['T_mean'], a['T_err'])} ({a['panel']}) and {pm(b['T_mean'], b['T_err'])}"
            f" ({b['panel']}), z = {z:.1f}; tilt of T across the box "
            + ", ".join(f"{t:.1%}" for t in tilts) + f" (flat: <= {max_tilt:.0%})")
    return _provisional_if_drifting(rows, ok, text, f"z = {z:.1f}, tilt {max(tilts):.1%}")


@rule({"ours": F5 + ["T_late", "T_late_err", "t_late", "late_exponent", "late_exponent_err",
                     "still_cooling"]})
def cold_and_uniform(claim, data, *, max_T, max_rho):
    """Fig. 5 (c): the gas cools to T ~ 0 (T of the late state, the run's last fifth, below
    `max_T` T_wall) with a uniform density (rho(X)/rho nowhere above `max_rho`). A run that
    is not steady because T still falls is what the claim says, not a reason to wait; one
    that is not steady otherwise is provisional."""
    r = _one(data["ours"])
    ok = r["T_late"] <= max_T and r["rho_max"] <= max_rho
    text = (f"T = {pm(r['T_late'], r['T_late_err'])} over t >= {r['t_late']:.3g} (T ~ 0: <= "
            f"{max_T:g}), largest rho(X)/rho {r['rho_max']:.2f} (uniform: <= {max_rho:g})")
    if not _flag(r["steady"]) and _flag(r["still_cooling"]):
        exponent = pm(r["late_exponent"], r["late_exponent_err"])
        text += f"; no steady state: T still falls as t^-({exponent}) over the run's second half"
        return Verdict(AGREES if ok else UNEXPLAINED, text, f"T = {r['T_late']:.3g}")
    return _provisional_if_drifting(data["ours"], ok, text, f"T = {r['T_late']:.3g}")


@rule({"ours": F5})
def clump_at_right(claim, data, *, min_rho):
    """Fig. 5 (f): a clump at the right wall: rho(X)/rho above `min_rho` in the right-most
    part of the box."""
    r = _one(data["ours"])
    ok = r["rho_max"] >= min_rho and r["right_tenth_fraction"] > 0.1
    text = (f"largest rho(X)/rho {r['rho_max']:.2f} (clump: >= {min_rho:g}), right-most "
            f"tenth holds {r['right_tenth_fraction']:.2f} of the particles (uniform 0.1)")
    return _provisional_if_drifting(data["ours"], ok, text, f"rho_max {r['rho_max']:.2f}")


@rule({"ours": ["thermostat", "slope", "slope_err", "chi2_red", "l", "l_err"]})
def exponential_profile(claim, data, *, max_chi2):
    """ln T falls linearly over the left half for every thermostat: slope below 0 by more
    than N_SIGMA errors and a reduced chi^2 of the line below `max_chi2`."""
    t = data["ours"]
    ok = bool(((t.slope < -N_SIGMA * t.slope_err) & (t.chi2_red < max_chi2)).all())
    text = "; ".join(f"{r.thermostat}: decay length {pm(r.l, r.l_err)} (X/L), chi2_red "
                     f"{r.chi2_red:.2f}" for r in t.itertuples())
    return Verdict(AGREES if ok else UNEXPLAINED, text, "holds" if ok else "does not hold")


@rule({"ratio": ["gamma", "ratio_per_event", "ratio_per_event_err", "ratio_hit_per_contact",
                 "ratio_hit_per_contact_err", "ratio_per_time", "ratio_per_time_err",
                 "per_event_meets_claim", "steady_both"],
       "nh": ["gamma", "n_events", "n_contacts"]})
def energy_per_step(claim, data):
    """The energy a particle gains per step at the boundary, stochastic wall / wall particle
    + NH (per wall hit / per step in contact), at least the claim's `min_ratio` (the adopted
    reading of "several orders of magnitude") at every gamma, as the table's
    per_event_meets_claim says. Per step the NH figure depends on h: per contact =
    per step x steps per contact, so the per-step ratio scales as 1/h; the row also gives
    the h-free ratios per contact and per unit time."""
    t, nh = data["ratio"], data["nh"].set_index("gamma")
    min_ratio = claim.entry["min_ratio"]
    ok = bool(t["per_event_meets_claim"].map(_flag).all())
    parts = []
    for r in t.itertuples():
        steps = nh.loc[r.gamma, "n_events"] / nh.loc[r.gamma, "n_contacts"]
        parts.append(f"gamma {r.gamma:g}: per step {pm(r.ratio_per_event, r.ratio_per_event_err)}"
                     f" ({steps:.0f} steps per contact), per contact "
                     f"{pm(r.ratio_hit_per_contact, r.ratio_hit_per_contact_err)}, per unit "
                     f"time {pm(r.ratio_per_time, r.ratio_per_time_err)}")
    text = (f"{'>=' if ok else 'not >='} {min_ratio:g} per step at every gamma; "
            + "; ".join(parts) + "; the per-step ratio scales as 1/h")
    if not t["steady_both"].map(_flag).all():
        return Verdict(PROVISIONAL, text + "; not every window steady (fig5)",
                       "per step " + ", ".join(f"{x:.0f}" for x in t.ratio_per_event))
    return Verdict(AGREES if ok else UNEXPLAINED, text,
                   "per step " + ", ".join(f"{x:.0f}" for x in t.ratio_per_event))
