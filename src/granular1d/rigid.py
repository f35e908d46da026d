"""Event-driven rigid point particles in a box [-L/2, L/2] (docs/model.md).

Particles keep their order, so only neighbour pairs and the two end particles with
the walls can collide: N + 1 event slots (slot 0 the left wall, slot k the pair
(k-1, k), slot N the right wall). Each particle carries a local time `tl[i]` at
which its position `x[i]` is valid, so an event touches only the particles it
involves, and the next event comes from a tournament tree over the slots: O(1) to
read, O(log N) to update the two or three slots an event changes.

Collision of neighbours with friction parameter e (docs/model.md):
    v_i' = e v_i + (1 - e) v_j,  v_j' = (1 - e) v_i + e v_j,
which conserves momentum and dissipates e (1 - e) (v_i - v_j)^2 of kinetic energy.

Inelastic collapse (infinitely many collisions in finite time) is detected two ways:
an inelastic collision whose approach speed is below `collapse_tol` (default 1e-9) of
the pair's speeds (the pair moves as one: the geometric rattling of collapse; in a gas
the chance of this is ~1e-18 per collision), or a collision rate, checked every 1000 N
events, above 1e6 times the gas estimate N^2 sqrt(T) / L. Either stops the run with
CollapseError naming e, N and the time (also its attributes time, cause and counts).
With `collapse: tc` the TC model is applied instead: a collision within `tc` of either
particle's previous collision is elastic; that bounds the sequences of inelastic
collisions, so neither check applies (dense clusters with tiny relative speeds are then
legitimate).

Timed events (samples on a fixed grid, frequency-thermostat draws) are kept outside
the tree; the loop compares the tree's minimum with the next timed event.

Profiles (observable `profiles`): at every sample time from t_eq on, each particle's
position is binned in `hist_bins` bins of X/L over [-1/2, 1/2] with its v^2; the run
returns rho(X)/rho (bin mean 1: counts x bins / (N x samples)) and the local T (mean
v^2 of the particles found in a bin).
"""

import math
import time

import numba
import numpy as np

from . import walls
from .errors import CollapseError
from .params import check_rigid

# Status codes returned by the compiled loop.
OK = 0
COLLAPSE_SLOW_APPROACH = 1
COLLAPSE_RATE = 2

SAMPLED = ("temperature", "com", "particle_ke", "speed_hist", "wall_energy", "profiles")


@numba.njit(cache=True, inline="always")
def collide(ui, uj, e):
    """Velocities after a collision (docs/model.md); e = 0 exchanges them exactly."""
    if e == 0.0:
        return uj, ui
    return e * ui + (1.0 - e) * uj, (1.0 - e) * ui + e * uj


@numba.njit(cache=True, inline="always")
def _pair_time(x, v, tl, i, t):
    """Time at which particles i and i+1, both valid at their local times, meet."""
    j = i + 1
    du = v[i] - v[j]
    if du <= 0.0:
        return np.inf
    gap = (x[j] + v[j] * (t - tl[j])) - (x[i] + v[i] * (t - tl[i]))
    if gap < 0.0:  # round-off after a collision
        gap = 0.0
    return t + gap / du


@numba.njit(cache=True, inline="always")
def _slot_time(x, v, tl, k, t, N, xl, xr):
    """Event time of slot k: 0 left wall, 1..N-1 pair (k-1, k), N right wall."""
    if k == 0:
        if v[0] < 0.0:
            return tl[0] + (xl - x[0]) / v[0]
        return np.inf
    if k == N:
        if v[N - 1] > 0.0:
            return tl[N - 1] + (xr - x[N - 1]) / v[N - 1]
        return np.inf
    return _pair_time(x, v, tl, k - 1, t)


@numba.njit(cache=True, inline="always")
def _tree_update(tt, ti, P, lo, hi, x, v, tl, t, N, xl, xr):
    """Recompute slots lo..hi and their ancestors in the tournament tree."""
    for k in range(lo, hi + 1):
        tt[P + k] = _slot_time(x, v, tl, k, t, N, xl, xr)
    a = (P + lo) >> 1
    b = (P + hi) >> 1
    while a >= 1:
        for n in range(a, b + 1):
            left = 2 * n
            right = left + 1
            if tt[left] <= tt[right]:
                tt[n] = tt[left]
                ti[n] = ti[left]
            else:
                tt[n] = tt[right]
                ti[n] = ti[right]
        a >>= 1
        b >>= 1


@numba.njit(cache=True)
def _tree_build(tt, ti, P, x, v, tl, N, xl, xr):
    for k in range(P):
        ti[P + k] = k
        tt[P + k] = _slot_time(x, v, tl, k, 0.0, N, xl, xr) if k <= N else np.inf
    for n in range(P - 1, 0, -1):
        left = 2 * n
        if tt[left] <= tt[left + 1]:
            tt[n] = tt[left]
            ti[n] = ti[left]
        else:
            tt[n] = tt[left + 1]
            ti[n] = ti[left + 1]


@numba.njit(cache=True)
def _loop(x, v, L, e, tc, use_tc, collapse_tol, wall_kind, T_wall, period, t_end, sample_times,
          t_eq, rng, rec_T, rec_com, rec_ke, rec_hist, rec_wall, T_out, com_out, ke_sum, hist,
          hist_vmax, wall_out, wall_speeds, counts, sums, rec_prof, prof_n, prof_v2):
    """The compiled event loop. Returns (status, time reached).

    counts: [pair collisions, left-wall hits, right-wall hits, frequency-thermostat draws,
             samples averaged, wall speeds stored]; sums: [dissipated energy,
             energy given by the left wall / frequency thermostat].
    """
    N = x.shape[0]
    xl = -0.5 * L
    xr = 0.5 * L
    tl = np.zeros(N)
    tlast = np.full(N, -np.inf)
    P = 1
    while P < N + 1:
        P *= 2
    tt = np.empty(2 * P)
    ti = np.empty(2 * P, dtype=np.int64)
    _tree_build(tt, ti, P, x, v, tl, N, xl, xr)

    k_sample = 0
    n_samples = sample_times.shape[0]
    t_sample = sample_times[0] if n_samples > 0 else np.inf
    freq = wall_kind == walls.FREQUENCY
    t_freq = period if freq else np.inf
    nbins = hist.shape[0]
    nprof = prof_n.shape[0]
    sqrtT = math.sqrt(T_wall)

    window = 1000 * N
    next_check = window
    t_check = 0.0
    n_events = 0
    t = 0.0
    while True:
        t_ev = tt[1]
        t_timed = t_sample if t_sample < t_freq else t_freq
        if t_ev < t_timed and t_ev <= t_end:
            t = t_ev
            k = ti[1]
            n_events += 1
            if k == 0:
                vin = v[0]
                vout = walls.outgoing_speed(wall_kind, T_wall, rng, vin)
                x[0] = xl
                tl[0] = t
                v[0] = vout
                sums[1] += 0.5 * (vout * vout - vin * vin)
                if counts[5] < wall_speeds.shape[0]:
                    wall_speeds[counts[5]] = vout
                    counts[5] += 1
                counts[1] += 1
                _tree_update(tt, ti, P, 0, 1, x, v, tl, t, N, xl, xr)
            elif k == N:
                x[N - 1] = xr
                tl[N - 1] = t
                v[N - 1] = -v[N - 1]
                counts[2] += 1
                _tree_update(tt, ti, P, N - 1, N, x, v, tl, t, N, xl, xr)
            else:
                i = k - 1
                j = k
                xc = x[i] + v[i] * (t - tl[i])
                x[i] = xc
                x[j] = xc
                tl[i] = t
                tl[j] = t
                ui = v[i]
                uj = v[j]
                ee = e
                if use_tc:
                    if t - tlast[i] < tc or t - tlast[j] < tc:
                        ee = 0.0
                    tlast[i] = t
                    tlast[j] = t
                if ee > 0.0:
                    du = ui - uj
                    if not use_tc and du < collapse_tol * (abs(ui) + abs(uj)):
                        return COLLAPSE_SLOW_APPROACH, t
                    sums[0] += ee * (1.0 - ee) * du * du
                v[i], v[j] = collide(ui, uj, ee)
                counts[0] += 1
                _tree_update(tt, ti, P, k - 1, k + 1, x, v, tl, t, N, xl, xr)
            if n_events >= next_check and not use_tc:
                # Backstop against collapse: collision rate far above the gas estimate.
                T_now = 0.0
                for m in range(N):
                    T_now += v[m] * v[m]
                T_now /= N
                rate = window / max(t - t_check, 1e-300)
                if rate > 1e6 * N * N * math.sqrt(T_now) / L:
                    return COLLAPSE_RATE, t
                t_check = t
                next_check += window
        elif t_timed <= t_end:
            if t_freq < t_sample:
                t = t_freq
                x[0] += v[0] * (t - tl[0])
                tl[0] = t
                vin = v[0]
                v[0] = sqrtT * rng.standard_normal()
                sums[1] += 0.5 * (v[0] * v[0] - vin * vin)
                counts[3] += 1
                t_freq += period
                _tree_update(tt, ti, P, 0, 1, x, v, tl, t, N, xl, xr)
            else:
                ts = t_sample
                if rec_T or rec_com:
                    s2 = 0.0
                    sx = 0.0
                    for m in range(N):
                        s2 += v[m] * v[m]
                        sx += x[m] + v[m] * (ts - tl[m])
                    if rec_T:
                        T_out[k_sample] = s2 / N
                    if rec_com:
                        com_out[k_sample] = sx / N
                if rec_wall:
                    wall_out[k_sample] = sums[1]
                if ts >= t_eq and (rec_ke or rec_hist or rec_prof):
                    counts[4] += 1
                    for m in range(N):
                        if rec_ke:
                            ke_sum[m] += 0.5 * v[m] * v[m]
                        if rec_hist:
                            b = int((v[m] + hist_vmax) / (2.0 * hist_vmax) * nbins)
                            if 0 <= b < nbins:
                                hist[b] += 1
                        if rec_prof:
                            # a particle at the right wall (x = L/2) counts in the last bin
                            b = min(int((x[m] + v[m] * (ts - tl[m]) - xl) / L * nprof), nprof - 1)
                            prof_n[b] += 1
                            prof_v2[b] += v[m] * v[m]
                k_sample += 1
                t_sample = sample_times[k_sample] if k_sample < n_samples else np.inf
        else:
            break
    # Bring every particle to t_end.
    for m in range(N):
        x[m] += v[m] * (t_end - tl[m])
    return OK, t_end


def sample_grid(p):
    """Sample times: t = 0, sample_dt, 2 sample_dt, ... <= t_end (linear), or t = 0 and
    samples_per_decade log-spaced times from sample_dt to t_end (log: cooling spans decades)."""
    if p["sample_grid"] == "linear":
        return np.arange(int(math.floor(p["t_end"] / p["sample_dt"] + 1e-9)) + 1) * p["sample_dt"]
    decades = math.log10(p["t_end"] / p["sample_dt"])
    n = max(int(math.ceil(decades * p["samples_per_decade"])), 1) + 1
    return np.concatenate(([0.0], np.geomspace(p["sample_dt"], p["t_end"], n)))


def initial_state(p, rng):
    """Positions and velocities at t = 0 (velocities rescaled to exactly T0).

    init = random: sorted uniform positions (the ideal-gas equilibrium); lattice:
    evenly spaced; lattice_one_moving: evenly spaced, only the left-most particle
    moving, carrying all the kinetic energy N T0.
    """
    N, L, T0 = p["N"], p["L"], p["T0"]
    if p["init"] == "random":
        x = np.sort(rng.uniform(-0.5 * L, 0.5 * L, N))
    else:
        x = -0.5 * L + (np.arange(N) + 0.5) * L / N
    if p["init"] == "lattice_one_moving":
        v = np.zeros(N)
        v[0] = math.sqrt(N * T0)
    else:
        v = rng.standard_normal(N)
        v *= math.sqrt(T0 / np.mean(v * v))
    return x, v


def simulate(params, observables, rng):
    """Run one rigid-particle simulation; return {"series", "counts", "attrs"}.

    params: see params.RIGID and params.RIGID_CHOICES (checked here, before any work).
    observables: names from observe.names("rigid"); only those are recorded.
    """
    p = check_rigid(params, observables)
    obs = set(observables)
    x, v = initial_state(p, rng)
    U0 = float(np.mean(np.abs(v)))  # initial mean speed, enters Eq. (17)
    t_grid = sample_grid(p)
    n_samples = t_grid.size
    sampled = obs & set(SAMPLED)

    def buf(name, n):
        return np.zeros(n if name in obs else 0)

    T_out = buf("temperature", n_samples)
    com_out = buf("com", n_samples)
    wall_out = buf("wall_energy", n_samples)
    ke_sum = buf("particle_ke", p["N"])
    hist = np.zeros(p["hist_bins"] if "speed_hist" in obs else 1, dtype=np.int64)
    wall_speeds = np.zeros(p["wall_record_max"] if "wall_speeds" in obs else 0)
    counts = np.zeros(6, dtype=np.int64)
    sums = np.zeros(2)
    n_prof = p["hist_bins"] if "profiles" in obs else 1
    prof_n = np.zeros(n_prof, dtype=np.int64)
    prof_v2 = np.zeros(n_prof)
    wall_kind = walls.code(p["thermostat"], walls.RIGID_THERMOSTATS)

    start = time.perf_counter()
    status, t_reached = _loop(
        x, v, p["L"], p["e"], p["tc"], p["collapse"] == "tc", p["collapse_tol"], wall_kind,
        p["T_wall"], p["period"], p["t_end"], t_grid if sampled else t_grid[:0], p["t_eq"], rng,
        "temperature" in obs, "com" in obs, "particle_ke" in obs, "speed_hist" in obs,
        "wall_energy" in obs, T_out, com_out, ke_sum,
        hist, p["hist_vmax"], wall_out, wall_speeds, counts, sums,
        "profiles" in obs, prof_n, prof_v2,
    )
    wall_s = time.perf_counter() - start
    if status != OK:
        slow = status == COLLAPSE_SLOW_APPROACH
        why = (f"approach speed below {p['collapse_tol']:g} of the pair's speeds" if slow
               else "collision rate above 1e6 x the gas estimate")
        err = CollapseError(
            f"inelastic collapse at t = {t_reached:.6g} (e = {p['e']}, N = {p['N']}): {why}. "
            "Use a smaller e or N, or set collapse: tc with a tc > 0 (TC model)."
        )
        err.time, err.cause = t_reached, ("slow_approach" if slow else "collision_rate")
        err.counts = dict(zip(("collisions", "wall_hits_left", "wall_hits_right"),
                              map(int, counts[:3])))
        raise err

    series = {}
    if obs & {"temperature", "com", "wall_energy"}:
        series["t"] = t_grid
    if "temperature" in obs:
        series["T"] = T_out
    if "com" in obs:
        series["com"] = com_out
    if "wall_energy" in obs:
        series["wall_energy"] = wall_out
    n_avg = int(counts[4])
    if "particle_ke" in obs:
        series["particle_ke"] = ke_sum / max(n_avg, 1)
    if "speed_hist" in obs:
        series["speed_hist"] = hist
        series["speed_hist_edges"] = np.linspace(-p["hist_vmax"], p["hist_vmax"],
                                                 p["hist_bins"] + 1)
    if "profiles" in obs:
        nb = p["hist_bins"]
        series["profile_x"] = (np.arange(nb) + 0.5) / nb - 0.5  # bin centres of X/L
        series["profile_counts"] = prof_n
        series["profile_density"] = prof_n * nb / (p["N"] * max(n_avg, 1))  # rho(X)/rho
        series["profile_T"] = np.divide(prof_v2, prof_n, out=np.zeros(nb), where=prof_n > 0)
    if "final_state" in obs:
        series["x_final"] = x
        series["v_final"] = v
    if "wall_speeds" in obs:
        series["wall_speeds"] = wall_speeds[: counts[5]]
    # Count names and meanings: observe.COUNTS (shared with the soft engine).
    wall_sets_speed = p["thermostat"] in ("gaussian", "stochastic", "constant")
    return {
        "series": series,
        "counts": {
            "collisions": int(counts[0]),
            "wall_hits_left": int(counts[1]),
            "wall_hits_right": int(counts[2]),
            "thermostat_events": int(counts[3] + (counts[1] if wall_sets_speed else 0)),
            "samples_averaged": int(counts[4]),
            "wall_speeds_stored": int(counts[5]),
        },
        "attrs": {
            "dissipated_energy": float(sums[0]),
            "wall_energy_total": float(sums[1]),
            "T_final": float(np.mean(v * v)),
            "U0": U0,
            "sim_time": p["t_end"],
            "loop_wall_s": wall_s,
        },
        "params": p,
    }
