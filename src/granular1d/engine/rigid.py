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

Timed events (samples on a grid, frequency-thermostat draws) are kept outside the
tree; the loop compares the tree's minimum with the next timed event.

Profiles (observable `profiles`): at every sample time from t_eq on, each particle's
position is binned in `hist_bins` bins of X/L over [-1/2, 1/2] with its v^2; the run
returns rho(X)/rho (bin mean 1: counts x bins / (N x samples)) and the local T (mean
v^2 of the particles found in a bin).

State and continuation. `init(params, rng) -> State` and `run(state, params,
observables, rng) -> (State, result)`, as the soft engine. A State is everything the
event loop needs to go on exactly: each particle's position at its local time (not
advanced to `t`: advancing would round every later event time differently from a run
never stopped; `positions(state)` gives them at `t`), the tournament tree, the TC
model's last-collision times, the next frequency draw, the index of the next sample on
the grid, the collapse-rate check's window, and the running energy sums. `run` advances
by params["t_end"] from state.t: every event at a time <= state.t + t_end is done, the
rest stays pending in the tree, so n runs of T/n are one run of T event for event (the
n ends n x (T/n) may differ from T in the last bit). A linear sample grid is global
(k sample_dt, k counted on across runs); a log grid spans one run from t = 0 and cannot
be continued. Counts and recordings are per run; the energy sums are cumulative.
"""

import math
import time
from typing import NamedTuple

import numba
import numpy as np

from . import kernelcache  # noqa: F401  (before the first cached kernel)
from . import observe, walls
from ..errors import CollapseError, ConfigError
from .params import check_rigid
from .sigint import compiled_loop

# Status codes returned by the compiled loop.
OK = 0
COLLAPSE_SLOW_APPROACH = 1
COLLAPSE_RATE = 2

# from the registry: the observables that need the sample grid, those that write its times t
SAMPLED = observe.names("rigid", observe.SERIES, observe.AVERAGED)
SERIES = observe.names("rigid", observe.SERIES)

# Slots of the per-run counters the compiled loop increments (names: COUNTERS).
COLLISIONS, WALL_LEFT, WALL_RIGHT, FREQUENCY_DRAWS, SAMPLES_AVERAGED, WALL_SPEEDS_STORED = range(6)
COUNTERS = ("collisions", "wall_hits_left", "wall_hits_right", "frequency_draws",
            "samples_averaged", "wall_speeds_stored")


class State(NamedTuple):
    """A rigid gas at time t, ready to continue (module docstring, "State")."""
    t: float
    x: np.ndarray  # position of particle i at its local time tl[i]
    v: np.ndarray
    tl: np.ndarray
    t_last: np.ndarray  # time of each particle's last collision (TC model)
    tree_t: np.ndarray  # tournament tree: event times, leaves from index P = size / 2
    tree_k: np.ndarray  # and the slot each node's minimum comes from
    t_freq: float  # next frequency-thermostat draw (inf: other walls)
    k_sample: int  # index of the next time on the (linear) sample grid
    n_events: int  # tree events so far, and the collapse-rate check's window:
    next_check: int  # event count and time of its next and last check
    t_check: float
    dissipated: float  # kinetic energy dissipated in collisions since t = 0
    wall_energy: float  # energy given by the left wall / frequency thermostat since t = 0
    U0: float  # mean speed at t = 0, enters Eq. (17)


class Params(NamedTuple):
    """What the compiled loop reads of the checked parameters."""
    L: float
    e: float
    tc: float
    use_tc: bool
    collapse_tol: float
    wall_kind: int
    T_wall: float
    period: float
    t_eq: float
    t_end: float  # absolute time this run ends at
    hist_vmax: float


class Recorder(NamedTuple):
    """Sample times of this run and the buffers; an empty buffer records nothing."""
    times: np.ndarray
    T: np.ndarray  # per sample
    com: np.ndarray
    wall_energy: np.ndarray
    ke_sum: np.ndarray  # per particle, summed over samples from t_eq on
    hist: np.ndarray  # velocity histogram counts
    prof_n: np.ndarray  # particles per position bin
    prof_v2: np.ndarray  # and their v^2
    wall_speeds: np.ndarray  # speeds emitted by the left wall


# ---------------------------------------------------------------- event times and tree
# The compiled loop indexes with unsigned integers (`np.uint64(k)`, `k + U1`): numba puts a
# negative-index fix-up on every access with a signed index (docs/numerics.md).
U1 = np.uint64(1)


@numba.njit(cache=True, inline="always")
def collide(ui, uj, e):
    """Velocities after a collision (docs/model.md); e = 0 exchanges them exactly."""
    if e == 0.0:
        return uj, ui
    return e * ui + (1.0 - e) * uj, (1.0 - e) * ui + e * uj


@numba.njit(cache=True, inline="always")
def _pair_time(x, v, tl, i, t):
    """Time at which particles i and i+1 (i: np.uint64), both valid at their local times,
    meet; inf if they do not approach.

    Without a branch: whether a neighbour approaches is a coin toss for the branch
    predictor, so the division is always done, of gap / du or of 1 / +0 = inf (the loop
    compiles with error_model="numpy": no zero-division check)."""
    j = i + U1
    du = v[i] - v[j]
    gap = (x[j] + v[j] * (t - tl[j])) - (x[i] + v[i] * (t - tl[i]))
    if gap < 0.0:  # round-off after a collision
        gap = 0.0
    approach = du > 0.0
    return t + (gap if approach else 1.0) / (du if approach else 0.0)


@numba.njit(cache=True, inline="always")
def _slot_time(x, v, tl, k, t, L):
    """Event time of slot k (np.uint64): 0 left wall, 1..N-1 pair (k-1, k), N right wall."""
    N = np.uint64(x.shape[0])
    if k == 0:
        if v[0] < 0.0:
            return tl[0] + (-0.5 * L - x[0]) / v[0]
        return np.inf
    if k == N:
        m = N - U1
        if v[m] > 0.0:
            return tl[m] + (0.5 * L - x[m]) / v[m]
        return np.inf
    return _pair_time(x, v, tl, k - U1, t)


@numba.njit(cache=True, inline="always")
def _leaves(tt, P, n):
    """(time, slot) of node n above two leaves (slots 2n - P, 2n + 1 - P): the earlier,
    the left one on a tie."""
    left = n + n
    t_left, t_right = tt[left], tt[left + U1]
    first = t_left <= t_right
    return (t_left if first else t_right), np.int64(left - P if first else left + U1 - P)


@numba.njit(cache=True, inline="always")
def _up(tt, ti, n, tn, kn):
    """(time, slot) of the parent of node n, which holds (tn, kn), with n's sibling.
    Slot times are never NaN or -0.0, so min() is the tie-preserving select."""
    ts = tt[n ^ U1]
    ks = ti[n ^ U1]
    stay = (tn < ts) | ((tn == ts) & (n & U1 == 0))  # a tie: the left child wins
    return min(tn, ts), (kn if stay else ks)


@numba.njit(cache=True, inline="always")
def _tree_update(s, lo, hi, t, L):
    """Recompute slots lo..hi (np.uint64, hi - lo <= 2) at time t and their ancestors in
    the tournament tree; returns the root's (time, slot), the next tree event. The new
    nodes go up in registers, two a level (a, b = a + 1) until their paths meet, then
    one: the next event's slot comes out of this chain, and each level waits for one min
    with a sibling, not for the store and reload of the level below (docs/numerics.md)."""
    tt, ti = s.tree_t, s.tree_k
    P = np.uint64(tt.shape[0] >> 1)
    for k in range(lo, hi + U1):
        tt[P + k] = _slot_time(s.x, s.v, s.tl, k, t, L)
    a = (P + lo) >> U1
    b = (P + hi) >> U1
    ta, ka = _leaves(tt, P, a)
    tb, kb = _leaves(tt, P, b)
    while a != b and a & U1:  # a + 1 = b in the next subtree: both climb
        tt[a], ti[a], tt[b], ti[b] = ta, ka, tb, kb
        ta, ka = _up(tt, ti, a, ta, ka)
        tb, kb = _up(tt, ti, b, tb, kb)
        a >>= U1
        b >>= U1
    if a != b:  # siblings: their parent
        tt[a], ti[a], tt[b], ti[b] = ta, ka, tb, kb
        first = ta <= tb
        ta, ka = (ta if first else tb), (ka if first else kb)
        a >>= U1
    tt[a], ti[a] = ta, ka
    while a > U1:
        ta, ka = _up(tt, ti, a, ta, ka)
        a >>= U1
        tt[a], ti[a] = ta, ka
    return ta, ka


@numba.njit(cache=True, error_model="numpy")
def _tree_build(tt, ti, x, v, tl, L):
    N = x.shape[0]
    P = tt.shape[0] >> 1
    for k in range(P):
        ti[P + k] = k
        tt[P + k] = _slot_time(x, v, tl, np.uint64(k), 0.0, L) if k <= N else np.inf
    for n in range(P - 1, 0, -1):
        left = 2 * n
        if tt[left] <= tt[left + 1]:
            tt[n] = tt[left]
            ti[n] = ti[left]
        else:
            tt[n] = tt[left + 1]
            ti[n] = ti[left + 1]


# ---------------------------------------------------------------- events
# Each changes the particles it involves; the loop then updates their slots in the tree,
# at one call site (updating inside every event function pays numba's reference counting
# of the inlined array arguments: docs/numerics.md).

@numba.njit(cache=True, inline="always")
def _left_wall(s, p, rec, counts, rng, t):
    """Particle 0 hits the left wall at t; returns the energy the wall gave."""
    vin = s.v[0]
    vout = walls.outgoing_speed(p.wall_kind, p.T_wall, rng, vin)
    s.x[0] = -0.5 * p.L
    s.tl[0] = t
    s.v[0] = vout
    if counts[WALL_SPEEDS_STORED] < rec.wall_speeds.shape[0]:
        rec.wall_speeds[counts[WALL_SPEEDS_STORED]] = vout
        counts[WALL_SPEEDS_STORED] += 1
    counts[WALL_LEFT] += 1
    return 0.5 * (vout * vout - vin * vin)


@numba.njit(cache=True, inline="always")
def _right_wall(s, p, counts, t):
    """The last particle reflects off the right wall at t."""
    m = np.uint64(s.x.shape[0]) - U1
    s.x[m] = 0.5 * p.L
    s.tl[m] = t
    s.v[m] = -s.v[m]
    counts[WALL_RIGHT] += 1


@numba.njit(cache=True, inline="always")
def _friction(s, p, i, t):
    """e of the collision of i and i+1 at t: 0 under the TC rule, else p.e."""
    if not p.use_tc:
        return p.e
    j = i + U1
    ee = p.e
    if t - s.t_last[i] < p.tc or t - s.t_last[j] < p.tc:
        ee = 0.0
    s.t_last[i] = t
    s.t_last[j] = t
    return ee


@numba.njit(cache=True, inline="always")
def _pair(s, p, counts, i, t):
    """Particles i and i+1 collide at t; returns the energy dissipated, or -1.0 when the
    approach is too slow (collapse, not with the TC model); i: np.uint64."""
    j = i + U1
    xc = s.x[i] + s.v[i] * (t - s.tl[i])
    s.x[i] = xc
    s.x[j] = xc
    s.tl[i] = t
    s.tl[j] = t
    ui = s.v[i]
    uj = s.v[j]
    ee = _friction(s, p, i, t)
    lost = 0.0
    if ee > 0.0:
        du = ui - uj
        if not p.use_tc and du < p.collapse_tol * (abs(ui) + abs(uj)):
            return -1.0
        lost = ee * (1.0 - ee) * du * du
    s.v[i], s.v[j] = collide(ui, uj, ee)
    counts[COLLISIONS] += 1
    return lost


@numba.njit(cache=True, inline="always")
def _frequency_draw(s, p, counts, rng, t):
    """Frequency thermostat at t: particle 0 gets a Maxwell-Boltzmann velocity; returns
    the energy given."""
    s.x[0] += s.v[0] * (t - s.tl[0])
    s.tl[0] = t
    vin = s.v[0]
    s.v[0] = math.sqrt(p.T_wall) * rng.standard_normal()
    counts[FREQUENCY_DRAWS] += 1
    return 0.5 * (s.v[0] * s.v[0] - vin * vin)


@numba.njit(cache=True, inline="always")
def _rate_too_high(v, L, events, dt):
    """Collapse backstop: `events` in time dt, far above the gas estimate N^2 sqrt(T) / L."""
    N = v.shape[0]
    T_now = 0.0
    for m in range(N):
        T_now += v[m] * v[m]
    T_now /= N
    return events / max(dt, 1e-300) > 1e6 * N * N * math.sqrt(T_now) / L


@numba.njit(cache=True, inline="always")
def _sample(s, p, rec, counts, j, ts, wall_energy):
    """Record sample j of this run at time ts (positions extrapolated from local times)."""
    x, v, tl = s.x, s.v, s.tl
    N = x.shape[0]
    if rec.T.shape[0] > 0 or rec.com.shape[0] > 0:
        s2 = 0.0
        sx = 0.0
        for m in range(N):
            s2 += v[m] * v[m]
            sx += x[m] + v[m] * (ts - tl[m])
        if rec.T.shape[0] > 0:
            rec.T[j] = s2 / N
        if rec.com.shape[0] > 0:
            rec.com[j] = sx / N
    if rec.wall_energy.shape[0] > 0:
        rec.wall_energy[j] = wall_energy
    ke, hist, prof = rec.ke_sum.shape[0] > 0, rec.hist.shape[0] > 0, rec.prof_n.shape[0] > 0
    if ts >= p.t_eq and (ke or hist or prof):
        counts[SAMPLES_AVERAGED] += 1
        nbins = rec.hist.shape[0]
        nprof = rec.prof_n.shape[0]
        for m in range(N):
            if ke:
                rec.ke_sum[m] += 0.5 * v[m] * v[m]
            if hist:
                b = int((v[m] + p.hist_vmax) / (2.0 * p.hist_vmax) * nbins)
                if 0 <= b < nbins:
                    rec.hist[b] += 1
            if prof:
                # a particle at the right wall (x = L/2) counts in the last bin
                b = min(int((x[m] + v[m] * (ts - tl[m]) + 0.5 * p.L) / p.L * nprof), nprof - 1)
                rec.prof_n[b] += 1
                rec.prof_v2[b] += v[m] * v[m]


# ---------------------------------------------------------------- the time loop

@numba.njit(cache=True, error_model="numpy")
def _loop(s, p, rec, counts, rng):
    """Events in time order up to p.t_end; returns (status, time reached, State)."""
    N = np.uint64(s.x.shape[0])
    t, t_freq = s.t, s.t_freq
    n_events, next_check, t_check = s.n_events, s.next_check, s.t_check
    dissipated, wall_energy = s.dissipated, s.wall_energy
    window = 1000 * s.x.shape[0]
    n_samples = rec.times.shape[0]
    j = 0
    t_sample = rec.times[0] if n_samples > 0 else np.inf
    status = OK
    t_ev, k_ev = s.tree_t[1], s.tree_k[1]  # the next tree event (kept from its update)
    while True:
        t_timed = t_sample if t_sample < t_freq else t_freq
        if t_ev < t_timed and t_ev <= p.t_end:
            t = t_ev
            k = np.uint64(k_ev)
            n_events += 1
            if k == 0:
                wall_energy += _left_wall(s, p, rec, counts, rng, t)
            elif k == N:
                _right_wall(s, p, counts, t)
            else:
                lost = _pair(s, p, counts, k - U1, t)
                if lost < 0.0:
                    status = COLLAPSE_SLOW_APPROACH
                    break
                dissipated += lost
            t_ev, k_ev = _tree_update(s, k - U1 if k > 0 else k, k + U1 if k < N else k, t, p.L)
            if n_events >= next_check and not p.use_tc:
                if _rate_too_high(s.v, p.L, window, t - t_check):
                    status = COLLAPSE_RATE
                    break
                t_check = t
                next_check += window
        elif t_timed <= p.t_end:
            if t_freq < t_sample:
                t = t_freq
                wall_energy += _frequency_draw(s, p, counts, rng, t)
                t_ev, k_ev = _tree_update(s, np.uint64(0), U1, t, p.L)
                t_freq += p.period
            else:
                _sample(s, p, rec, counts, j, t_sample, wall_energy)
                j += 1
                t_sample = rec.times[j] if j < n_samples else np.inf
        else:
            break
    while status == OK and j < n_samples:  # a grid time past t_end by round-off
        _sample(s, p, rec, counts, j, rec.times[j], wall_energy)
        j += 1
    if status == OK:
        t = p.t_end
    out = State(t, s.x, s.v, s.tl, s.t_last, s.tree_t, s.tree_k, t_freq, s.k_sample + j,
                n_events, next_check, t_check, dissipated, wall_energy, s.U0)
    return status, t, out


@numba.njit(cache=True)
def _positions(x, v, tl, t):
    out = np.empty_like(x)
    for m in range(x.shape[0]):
        out[m] = x[m] + v[m] * (t - tl[m])
    return out


def positions(state):
    """Particle positions at state.t."""
    return _positions(state.x, state.v, state.tl, state.t)


# ---------------------------------------------------------------- Python side

def sample_grid(p, k0=0, t_stop=None):
    """Sample times up to t_stop (default t_end).

    linear: k sample_dt for k = k0, k0 + 1, ... with k sample_dt <= t_stop (to 1e-9 of a
    step); log: t = 0 and samples_per_decade log-spaced times from sample_dt to t_end
    (cooling spans decades; one run from t = 0 only).
    """
    t_stop = p["t_end"] if t_stop is None else t_stop
    if p["sample_grid"] == "linear":
        last = int(math.floor(t_stop / p["sample_dt"] + 1e-9))
        return np.arange(k0, last + 1) * p["sample_dt"]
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


def _given(name, value, N, L):
    a = np.array(value, dtype=np.float64)
    if a.shape != (N,) or not np.all(np.isfinite(a)):
        raise ConfigError(f"{name}: must be {N} finite numbers (N = {N})")
    if name == "x_init" and (np.any(np.diff(a) < 0) or a[0] < -0.5 * L or a[-1] > 0.5 * L):
        raise ConfigError(f"{name}: must be sorted and inside [-L/2, L/2] = "
                          f"[{-0.5 * L:g}, {0.5 * L:g}]")
    return a


def init(params, rng, *, x_init=None, v_init=None):
    """The State at t = 0: positions and velocities from `initial_state` (or x_init,
    v_init as given), the event tree built, nothing recorded yet."""
    p = check_rigid(params)
    N, L = p["N"], float(p["L"])
    if x_init is None or v_init is None:
        x, v = initial_state(p, rng)
    if x_init is not None:
        x = _given("x_init", x_init, N, L)
    if v_init is not None:
        v = _given("v_init", v_init, N, L)
    size = 2
    while size < 2 * (N + 1):
        size *= 2
    tree_t, tree_k = np.empty(size), np.empty(size, dtype=np.int64)
    tl = np.zeros(N)
    _tree_build(tree_t, tree_k, x, v, tl, L)
    freq = p["thermostat"] == "frequency"
    return State(t=0.0, x=x, v=v, tl=tl, t_last=np.full(N, -np.inf), tree_t=tree_t,
                 tree_k=tree_k, t_freq=float(p["period"]) if freq else np.inf, k_sample=0,
                 n_events=0, next_check=1000 * N, t_check=0.0, dissipated=0.0,
                 wall_energy=0.0, U0=float(np.mean(np.abs(v))))


def _recorder(p, obs, times, N):
    def buf(name, n, dtype=np.float64):
        return np.zeros(n if name in obs else 0, dtype=dtype)

    n = times.size
    return Recorder(times=times, T=buf("temperature", n), com=buf("com", n),
                    wall_energy=buf("wall_energy", n), ke_sum=buf("particle_ke", N),
                    hist=buf("speed_hist", p["hist_bins"], np.int64),
                    prof_n=buf("profiles", p["hist_bins"], np.int64),
                    prof_v2=buf("profiles", p["hist_bins"]),
                    wall_speeds=buf("wall_speeds", p["wall_record_max"]))


def _loop_params(p, t_stop):
    return Params(L=float(p["L"]), e=float(p["e"]), tc=float(p["tc"]),
                  use_tc=p["collapse"] == "tc", collapse_tol=float(p["collapse_tol"]),
                  wall_kind=walls.code(p["thermostat"], walls.RIGID_THERMOSTATS),
                  T_wall=float(p["T_wall"]), period=float(p["period"]),
                  t_eq=float(p["t_eq"]), t_end=float(t_stop),
                  hist_vmax=float(p["hist_vmax"]))


def _copy(state):
    return state._replace(**{f: getattr(state, f).copy() for f in
                             ("x", "v", "tl", "t_last", "tree_t", "tree_k")})


def run(state, params, observables, rng):
    """Advance `state` by params["t_end"]; return (State, result) with result
    {"series", "counts", "attrs", "params"} of this run. `state` is not modified."""
    p = check_rigid(params, observables)
    obs = set(observables)
    N = p["N"]
    if state.x.shape != (N,):
        raise ConfigError(f"N = {N}: the state holds {state.x.size} particles")
    t_stop = state.t + p["t_end"]
    sampled = bool(obs & set(SAMPLED))
    if state.t > 0:
        check_continuable(p, obs)
    t_grid = sample_grid(p, state.k_sample, t_stop)
    rec = _recorder(p, obs, t_grid if sampled else t_grid[:0], N)
    counts = np.zeros(len(COUNTERS), dtype=np.int64)
    start = time.perf_counter()
    with compiled_loop():  # Ctrl-C ends the process at once (granular1d.engine.sigint)
        status, t_reached, out = _loop(_copy(state), _loop_params(p, t_stop), rec, counts, rng)
    wall_s = time.perf_counter() - start
    c = dict(zip(COUNTERS, map(int, counts)))
    if status != OK:
        raise _collapse(p, status, t_reached, c)
    if not sampled:
        out = out._replace(k_sample=state.k_sample + t_grid.size)
    return out, _result(p, obs, out, rec, t_grid, c, wall_s)


def check_continuable(p, observables):
    """ConfigError unless runs of `p` can continue one another (module docstring)."""
    if p["sample_grid"] == "log" and set(observables) & set(SAMPLED):
        raise ConfigError("sample_grid: log cannot continue from a state (its times span "
                          "one run from t = 0); allowed here: linear")
    if "wall_speeds" in observables:
        raise ConfigError("observables: wall_speeds cannot continue from a state (its "
                          "length differs from run to run); record it in one run")


def _collapse(p, status, t, c):
    slow = status == COLLAPSE_SLOW_APPROACH
    why = (f"approach speed below {p['collapse_tol']:g} of the pair's speeds" if slow
           else "collision rate above 1e6 x the gas estimate")
    err = CollapseError(
        f"inelastic collapse at t = {t:.6g} (e = {p['e']}, N = {p['N']}): {why}. "
        "Use a smaller e or N, or set collapse: tc with a tc > 0 (TC model)."
    )
    err.time, err.cause = t, ("slow_approach" if slow else "collision_rate")
    err.counts = {k: c[k] for k in ("collisions", "wall_hits_left", "wall_hits_right")}
    return err


def _result(p, obs, s, rec, t_grid, c, wall_s):
    """The run's result dict from its final State and recorder."""
    series = {}
    if obs & set(SERIES):
        series["t"] = t_grid
    if "temperature" in obs:
        series["T"] = rec.T
    if "com" in obs:
        series["com"] = rec.com
    if "wall_energy" in obs:
        series["wall_energy"] = rec.wall_energy
    n_avg = c["samples_averaged"]
    if "particle_ke" in obs:
        series["particle_ke"] = rec.ke_sum / max(n_avg, 1)
    if "speed_hist" in obs:
        series["speed_hist"] = rec.hist
        series["speed_hist_edges"] = np.linspace(-p["hist_vmax"], p["hist_vmax"],
                                                 p["hist_bins"] + 1)
    if "profiles" in obs:
        nb = p["hist_bins"]
        series["profile_x"] = (np.arange(nb) + 0.5) / nb - 0.5  # bin centres of X/L
        series["profile_counts"] = rec.prof_n
        series["profile_density"] = rec.prof_n * nb / (p["N"] * max(n_avg, 1))  # rho(X)/rho
        series["profile_T"] = np.divide(rec.prof_v2, rec.prof_n, out=np.zeros(nb),
                                        where=rec.prof_n > 0)
    if "final_state" in obs:
        series["x_final"] = positions(s)
        series["v_final"] = s.v.copy()
    if "wall_speeds" in obs:
        series["wall_speeds"] = rec.wall_speeds[: c["wall_speeds_stored"]]
    # Count names and meanings: observe.COUNTS (shared with the soft engine).
    wall_sets_speed = walls.THERMOSTATS[p["thermostat"]].emits
    return {
        "series": series,
        "counts": {
            "collisions": c["collisions"],
            "wall_hits_left": c["wall_hits_left"],
            "wall_hits_right": c["wall_hits_right"],
            "thermostat_events": c["frequency_draws"] + (c["wall_hits_left"]
                                                         if wall_sets_speed else 0),
            "samples_averaged": n_avg,
            "wall_speeds_stored": c["wall_speeds_stored"],
        },
        "attrs": {
            "dissipated_energy": float(s.dissipated),
            "wall_energy_total": float(s.wall_energy),
            "T_final": float(np.mean(s.v * s.v)),
            "U0": s.U0,
            "sim_time": p["t_end"],
            "wall_time_s": wall_s,
        },
        "params": p,
    }


def simulate(params, observables, rng, *, x_init=None, v_init=None, state=None,
             return_state=False):
    """Run one rigid-particle simulation; return {"series", "counts", "attrs", "params"}.

    params: see params.RIGID and params.RIGID_CHOICES (checked here, before any work).
    observables: names from observe.names("rigid"); only those are recorded.
    x_init, v_init: start from these instead of `initial_state` (not with `state`).
    state: continue from a State (returned under "state" with return_state=True) for
    params["t_end"] more; see the module docstring.
    """
    p = check_rigid(params, observables)
    if state is None:
        state = init(p, rng, x_init=x_init, v_init=v_init)
    elif x_init is not None or v_init is not None:
        raise ConfigError("x_init, v_init: not allowed when continuing from a state")
    state, result = run(state, p, observables, rng)
    if return_state:
        result["state"] = state
    return result
