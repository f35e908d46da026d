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
"""

import math
import time
import zlib

import numpy as np

from . import cost, runner
from . import params as param_checks
from .errors import CollapseError, ConfigError, InstabilityError

STATUSES = ("stable", "ConfigError", "InstabilityError", "CollapseError", "garbage")
RIGID_BALANCE_TOL = 1e-9  # relative energy balance of the event rule (round-off ~1e-13)
SOFT_RISE_TOL = 1e-3  # relative energy rise tolerated under dissipation (O(h^2) noise)
OBSERVABLES = {"rigid": ["temperature", "final_state"],
               "soft": ["temperature", "energy", "final_state"]}


def _engine_check(engine, params, observables):
    if engine == "soft":
        from .soft import resolve_params

        return resolve_params(params, observables)
    return param_checks.check_rigid(params, observables)


def measures(engine, q, result):
    """Measures of a completed run (see module docstring); NaN where not defined."""
    s, a, c = result["series"], result["attrs"], result["counts"]
    N = q["N"]
    out = {"energy_drift": math.nan, "energy_change": math.nan, "energy_balance": math.nan,
           "T_final": math.nan, "order_kept": False, "event_rate": math.nan,
           "sim_time": math.nan, "finite": True}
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
        if q["gamma"] == 0 and q["thermostat"] == "reflecting" and t.size > 2:
            out["energy_drift"] = float(np.polyfit(t, E, 1)[0])
        out["order_kept"] = bool(np.all(np.diff(x) > 0) and x[0] >= 0 and x[-1] <= L)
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


def run_stability_case(name, case, seed=0):
    """Run one case (module docstring) and return its row as a dict."""
    engine = case["engine"]
    params = dict(case["params"])
    observables = list(case.get("observables", OBSERVABLES[engine]))
    use_preflight = case.get("preflight", True)
    row = {"case": name, "engine": engine, "note": case.get("note", ""),
           "preflight": use_preflight, "expected": case.get("expect", "stable"),
           "stage": "run", "status": "", "message": ""}
    empty = {k: math.nan for k in ("energy_drift", "energy_change", "energy_balance",
                                   "T_final", "event_rate", "sim_time")}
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
    key = zlib.crc32(name.encode())  # each case its own stream, whatever the order
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(key,)))
    try:
        result = runner.engine_function(engine)(params, observables, rng)
    except (InstabilityError, CollapseError, ConfigError) as err:
        row.update(status=type(err).__name__, message=str(err), order_kept=math.nan,
                   cpu_s=time.process_time() - start, **empty)
        return _finish(row)
    m = measures(engine, q, result)
    status, why = classify(engine, q, m)
    m.pop("finite")
    row.update(status=status, message=why, cpu_s=time.process_time() - start, **m)
    return _finish(row)


def _finish(row):
    row["as_expected"] = row["status"] == row["expected"]
    return row


def cases_from_config(block):
    """{name: case} of the config's `stability` block, each case's params on top of its
    engine's defaults (`soft_defaults`, `rigid_defaults`)."""
    out = {}
    for name, case in block["cases"].items():
        defaults = block.get(f"{case['engine']}_defaults", {})
        out[name] = {**case, "params": {**defaults, **case["params"]}}
    return out


def run_stability(cases, seed=0):
    """Rows of every case {name: case} in order."""
    return [run_stability_case(name, case, seed) for name, case in cases.items()]
