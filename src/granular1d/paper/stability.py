"""Stiff and extreme cases, each run for real and classified (rule `stability`).

A case is plain data: {"engine", "params", "observables" (optional), "preflight" (default
True), "expect"}. `run_stability_case` runs it the way a pipeline job would -- first the
checks made before any work (`runner.check_params` with the soft preflight, and the
memory and work bound `cost.check_cost`; with ``preflight: false`` only the engine's own
parameter check, to exercise the run-time backstop), then the engine -- and returns one
row:

- status: "stable", or the exact error class raised (ConfigError before any work,
  InstabilityError / CollapseError during the run), with its message and the stage;
- measures of a completed run: energy drift per particle and unit time (soft, elastic,
  reflecting walls: the integrator's error), relative energy change, the rigid energy
  balance |E_end - (E_0 + wall input - dissipated)| / energy exchanged (round-off of the
  collision rule), final T, order kept, event rate (rigid pair collisions, soft wall hits,
  per particle and unit time);
- "garbage" when a completed run is wrong without having said so: a non-finite number,
  particles out of order or out of the box, energy gained under dissipation with
  reflecting walls, or a rigid energy balance off by more than 1e-9. `classify` decides.

Accuracy (soft, elastic): "stable" is also a statement of accuracy. `energy_error_rate` is
the integrator's energy error per particle and unit time relative to T_ref = max(T0,
T_wall): with reflecting walls the slope of E/N against t; with a thermostat the residual
of the energy balance, (E_p(end) - E_p(0) - boundary energy) / (N t_end) (needs the
`boundary_energy` observable and a sample at every step, so the booked energy and E_p
cover the same steps). Over the case's `replicas` (independent seeds) its mean and
standard error: the case is "stable" only if |mean| + 2 err <= accuracy_tol (default
ACCURACY_TOL), otherwise "inaccurate" (it runs, but the accuracy is not shown). Rigid runs
are held to the energy balance of the event rule (round-off) instead.

Replicas: a case with `replicas: n` runs n seeds; its status is theirs when they agree and
"mixed" when they do not (e.g. inelastic collapse in some seeds only: the onset), with
the count of each in `outcomes`; the measures are replica means of the completed runs.
"""

import math
import time
import zlib

import numpy as np

from ..engine import cost, runner
from ..engine import params as param_checks
from ..errors import CollapseError, ConfigError, InstabilityError

STATUSES = ("stable", "inaccurate", "ConfigError", "InstabilityError", "CollapseError", "mixed",
            "garbage")
# Energy error per particle and unit time, relative to T_ref, that "stable" allows: 1e-5 keeps
# the integrator's error over a Table I run (t = 1000) below 1 %, under the paper's soft errors
# (1-2 %); h = 0.002 at T ~ 1 gives ~3e-6 (docs/numerics.md, stability table).
ACCURACY_TOL = 1e-5
ACCURACY_SIGMA = 2.0  # |mean| + ACCURACY_SIGMA x its replica error must stay below the bound
RIGID_BALANCE_TOL = 1e-9  # relative energy balance of the event rule (round-off ~1e-13)
SOFT_RISE_TOL = 1e-3  # relative energy rise tolerated under dissipation (O(h^2) noise)
OBSERVABLES = {"rigid": ["temperature", "final_state"],
               "soft": ["temperature", "energy", "boundary_energy", "final_state"]}


def _engine_check(engine, params, observables):
    if engine == "soft":
        from ..engine.soft import resolve_params

        return resolve_params(params, observables)
    return param_checks.check_rigid(params, observables)


def measures(engine, q, result):
    """Measures of a completed run (see module docstring); NaN where not defined."""
    s, a, c = result["series"], result["attrs"], result["counts"]
    N = q["N"]
    out = {"energy_drift": math.nan, "energy_error_rate": math.nan, "energy_change": math.nan,
           "energy_balance": math.nan, "T_final": math.nan, "order_kept": False,
           "event_rate": math.nan, "sim_time": math.nan, "finite": True}
    x = s["x_final"]
    if engine == "rigid":
        L = q["L"]
        t_end = q["t_end"]
        E0, E1 = 0.5 * N * q["T0"], 0.5 * N * a["T_final"]
        diss, wall = a["dissipated_energy"], a["wall_energy_total"]
        scale = max(diss + abs(wall), 1e-300) if diss + abs(wall) > 0 else E0
        out["energy_balance"] = abs(E1 - (E0 + wall - diss)) / scale
        out["order_kept"] = bool(np.all(np.diff(x) >= 0) and x[0] >= -L / 2 * (1 + 1e-12)
                                 and x[-1] <= L / 2 * (1 + 1e-12))
        out["event_rate"] = c["collisions"] / (N * t_end)
        out["T_final"] = a["T_final"]
    else:
        L = a["L"]
        t, E = s["t"], s["total"] / N
        t_end = c["n_steps"] * q["h"] if q["h_mode"] == "fixed" else q["t_end"]
        T_ref = max(q["T0"], q["T_wall"]) if q["thermostat"] != "reflecting" else q["T0"]
        if q["gamma"] == 0 and q["thermostat"] == "reflecting" and t.size > 2:
            out["energy_drift"] = float(np.polyfit(t, E, 1)[0])
            out["energy_error_rate"] = out["energy_drift"] / T_ref
        elif (q["gamma"] == 0 and "boundary_energy_total" in a and "particle_energy" in s
              and q["h_mode"] == "fixed" and q["sample_every"] == 1):
            Ep = s["particle_energy"]
            residual = Ep[-1] - Ep[0] - a["boundary_energy_total"]
            out["energy_error_rate"] = float(residual / (N * t_end * T_ref))
        # the wall particle, tethered left of the box edge, is the left boundary: particle 0
        # may enter x < 0 when it is pushed back
        left = -math.inf if q["thermostat"] == "wall_particle_nh" else 0.0
        out["order_kept"] = bool(np.all(np.diff(x) > 0) and x[0] >= left and x[-1] <= L)
        out["event_rate"] = (c["wall_hits_left"] + c["wall_hits_right"]) / (N * t_end)
        out["energy_change"] = float((E[-1] - E[0]) / abs(E[0])) if E[0] != 0 else math.nan
        out["T_final"] = float(s["T"][-1])
    out["sim_time"] = float(t_end)
    numbers = [v for v in s.values() if np.asarray(v).dtype.kind == "f"]
    numbers += [v for v in a.values() if isinstance(v, float)]
    out["finite"] = bool(all(np.all(np.isfinite(v)) for v in numbers))
    return out


def classify(engine, q, m):
    """("stable", "") or ("garbage", why) for a completed run's measures `m`."""
    why = []
    if not m["finite"]:
        why.append("non-finite numbers in the result")
    if not m["order_kept"]:
        why.append("particles out of order or out of the box")
    if engine == "rigid" and not m["energy_balance"] <= RIGID_BALANCE_TOL:
        why.append(f"energy balance off by {m['energy_balance']:.3g} (> {RIGID_BALANCE_TOL})")
    if (engine == "soft" and q["gamma"] > 0 and q["thermostat"] == "reflecting"
            and not m["energy_change"] <= SOFT_RISE_TOL):
        why.append(f"energy rose by {m['energy_change']:.3g} under dissipation")
    return ("garbage", "; ".join(why)) if why else ("stable", "")


def _run_once(name, case, engine, params, observables, q, replica, seed):
    """(status, message, measures or None, cpu_s) of one seed of a case that passed its
    checks before any work."""
    key = zlib.crc32(name.encode())  # each case its own stream, whatever the order
    spawn = (key,) if replica == 0 else (key, replica)  # replica 0: the single-seed stream
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=spawn))
    start = time.process_time()
    try:
        result = runner.engine_function(engine)(params, observables, rng)
    except (InstabilityError, CollapseError, ConfigError) as err:
        return type(err).__name__, str(err), None, time.process_time() - start
    m = measures(engine, q, result)
    status, why = classify(engine, q, m)
    m.pop("finite")
    return status, why, m, time.process_time() - start


def judge_accuracy(rates, tol=ACCURACY_TOL):
    """(mean, standard error, accurate) of the replicas' energy error rates: accurate when
    |mean| + ACCURACY_SIGMA err <= tol (err = 0 for one replica: then |value| <= tol)."""
    rates = np.asarray(rates, dtype=float)
    mean = float(rates.mean())
    err = float(rates.std(ddof=1) / math.sqrt(rates.size)) if rates.size > 1 else 0.0
    return mean, err, bool(abs(mean) + ACCURACY_SIGMA * err <= tol)


def run_stability_case(name, case, seed=0, accuracy_tol=ACCURACY_TOL):
    """Run one case (module docstring) and return its row as a dict."""
    engine = case["engine"]
    params = dict(case["params"])
    observables = list(case.get("observables", OBSERVABLES[engine]))
    use_preflight = case.get("preflight", True)
    n_rep = int(case.get("replicas", 1))
    row = {"case": name, "engine": engine, "note": case.get("note", ""),
           "preflight": use_preflight, "expected": case.get("expect", "stable"),
           "stage": "run", "status": "", "message": "", "replicas": n_rep, "outcomes": ""}
    empty = {k: math.nan for k in ("energy_drift", "energy_error_rate", "energy_error_err",
                                   "energy_change", "energy_balance", "T_final",
                                   "event_rate", "sim_time")}
    start = time.process_time()
    try:
        if use_preflight:  # as the pipeline and the CLI do before any work
            q = runner.check_params(engine, params, observables)
            cost.check_cost(engine, q)
        else:
            q = _engine_check(engine, params, observables)
    except ConfigError as err:
        row.update(stage="before any work", status="ConfigError", message=str(err),
                   order_kept=math.nan, cpu_s=time.process_time() - start, **empty)
        return _finish(row)
    runs = [_run_once(name, case, engine, params, observables, q, k, seed)
            for k in range(n_rep)]
    statuses = [r[0] for r in runs]
    counts = {st: statuses.count(st) for st in dict.fromkeys(statuses)}
    row["outcomes"] = ", ".join(f"{'completed' if st == 'stable' else st} {n}/{n_rep}"
                                for st, n in counts.items())
    done = [r[2] for r in runs if r[2] is not None]
    row.update(empty, order_kept=math.nan)
    if done:
        means = {k: float(np.mean([m[k] for m in done])) for k in done[0]}
        means["order_kept"] = all(m["order_kept"] for m in done)
        row.update(means)
    status = statuses[0] if len(counts) == 1 else "mixed"
    messages = [r[1] for r in runs if r[1]]
    message = messages[0] if messages else ""
    rates = [m["energy_error_rate"] for m in done]
    elastic_soft = engine == "soft" and q["gamma"] == 0
    if status == "stable" and elastic_soft and not np.all(np.isfinite(rates)):
        status = "inaccurate"
        message = ("accuracy not measured: an elastic soft case needs reflecting walls, or "
                   "the boundary_energy observable with sample_every 1 (fixed h)")
    elif done and np.all(np.isfinite(rates)):
        mean, err, accurate = judge_accuracy(rates, accuracy_tol)
        row.update(energy_error_rate=mean, energy_error_err=err)
        if status == "stable" and not accurate:
            status = "inaccurate"
            message = (f"energy error per particle and unit time {mean:.3g} +- {err:.2g} "
                       f"(relative to T_ref): |mean| + {ACCURACY_SIGMA:g} err above "
                       f"{accuracy_tol:g}")
    row.update(status=status, message=message, cpu_s=time.process_time() - start)
    return _finish(row)


def _finish(row):
    row["as_expected"] = row["status"] == row["expected"]
    return row


def cases_from_config(block):
    """{name: case} of the config's `stability` block, each case's params on top of its
    engine's defaults (`soft_defaults`, `rigid_defaults`); a case's null removes a default
    (an adaptive-step case has no sample_every)."""
    out = {}
    for name, case in block["cases"].items():
        defaults = block.get(f"{case['engine']}_defaults", {})
        params = {k: v for k, v in {**defaults, **case["params"]}.items() if v is not None}
        out[name] = {**case, "params": params}
    return out


def run_stability(cases, seed=0, accuracy_tol=ACCURACY_TOL):
    """Rows of every case {name: case} in order."""
    return [run_stability_case(name, case, seed, accuracy_tol) for name, case in cases.items()]
