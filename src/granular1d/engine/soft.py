"""Soft particles: WCA disks on a line, leap-frog with implicit dissipation (docs/model.md).

Model (m = sigma = epsilon = kB = 1)
-----------------------------------
N disks at positions x_0 < x_1 < ... < x_{N-1} in the box [0, L], L = N / rho. Neighbours
interact through the WCA potential U(r) = 4 (r^-12 - r^-6) + 1 for r < rc = 2^(1/6); order is
kept (a pass-through is an error). During a contact the pair feels the dissipative force
F_dis = -gamma D^p (v_i - v_j) on i from j, D = rc - r, p = `dis_exponent` (default 1/2).
The right wall (x = L) reflects; the left boundary is one of `walls.names("soft")`.

Time step (paper's Appendix)
----------------------------
State: x(t), v(t - h/2). One step:
  v(t + h/2) = v(t - h/2) + h a_WCA(t) + h a_dis,
with a_dis built from v(t) = [v(t-h/2) + v(t+h/2)] / 2,
which for g_ij = gamma D_ij^p(t), hg = (h/2) g, is the tridiagonal system
  (1 + hg_{i-1,i} + hg_{i,i+1}) v_i' - hg_{i-1,i} v_{i-1}' - hg_{i,i+1} v_{i+1}'
      = (1 - hg_{i-1,i} - hg_{i,i+1}) v_i + hg_{i-1,i} v_{i-1} + hg_{i,i+1} v_{i+1} + h a_i,
solved by the Thomas algorithm fused with the force loop (one forward and one backward pass,
O(N)); then x(t + h) = x(t) + h v(t + h/2). With a = 0 the velocity map is the Cayley transform
(1 + hG/2)^-1 (1 - hG/2) of the weighted graph Laplacian G: it conserves momentum and never
raises the kinetic energy. Observables at time t use v(t) = [v(t-h/2) + v(t+h/2)] / 2 and x(t).
Start: v(-h/2) = v(0) - (h/2) a(0).

Adaptive step (`h_mode="adaptive"`, cooling runs)
------------------------------------------------
Run length `t_end` and samples every `sample_dt` (time units, both required; `n_steps` is
then an optional step budget, ConfigError if it runs out; `t_eq` replaces `eq_steps`). At
every sample time t_k = k sample_dt the step for the interval [t_k, t_k+1] is re-chosen from
the sampled T(t_k):
    h_target = min(h_max, h sqrt(T0 / T(t_k))),   h_k = dt_k / ceil(dt_k / h_target),
dt_k = t_k+1 - t_k
(`h` is the step at T0; WCA collisions at temperature T last ~ T^-1/2 in the r^-12 core;
h_k <= h_target and the samples land exactly on the grid). Between samples the leap-frog runs
unchanged with h_k. Re-synchronisation at t_k: the sample step computes v(t+h/2) with the old
h, hence v(t) = [v(t-h/2) + v(t+h/2)]/2 and the implicit increment v(t+h/2) - v(t) =
(h/2) [a_WCA(t) - G(t) v(t)]; the new half-step velocity is v(t + h_k/2) = v(t) + (h_k/h)
[v(t+h/2) - v(t)] (velocity-Verlet half kicks with the same force, momentum exact) and
x(t + h_k) = x(t) + h_k v(t + h_k/2). Series gain "h" (the step of each interval); counts
"n_steps" is the number of steps taken. Not with the frequency thermostat (period in steps)
or the wall particle (its own integrator is not re-synchronised). With `h_max` = `h` the run
is the fixed-h run. A returned `State` carries h so a continuation resumes bit-identically.
Fixed h also accepts `t_end`, `sample_dt`, `t_eq` (multiples of h) instead of the step keys.

The measurements behind the default h_max = 0.01 are in docs/validation.md.

Hard walls: reflection located within the step (default, `wall_reflection="located"`)
-----------------------------------------------------------------------------------
Within a step the leap-frog moves each particle on the parabola x(t) + v(t) s + a s^2 / 2 with
a = [v(t+h/2) - v(t-h/2)] / h (so s = h gives exactly x(t) + h v(t+h/2)). If an end particle's
parabola leaves the box, the crossing time tau is solved for (stable quadratic root), the
impact velocity v_c = v(t) + a tau is replaced by the outgoing velocity u (reflecting:
u = -v_c; thermostat walls: `walls.outgoing_speed`), and the particle continues on the
post-collision parabola: x(t+h) = x_w + u (h - tau) + a (h - tau)^2 / 2 and
v(t+h/2) = u + a (h/2 - tau), the half-step value of that smooth trajectory, so the next
leap-frog steps continue it exactly for constant a. The local error per collision is O(h^2),
collisions are O(1) per unit time, so the energy error stays O(h^2).
`wall_reflection="plain"` mirrors x(t+h) and v(t+h/2) at the wall: local error O(h) per
collision (the kick before the reflection is reversed with it), global energy error O(h).
(Measured orders: docs/validation.md.)

Thermostats (left boundary)
---------------------------
- reflecting, gaussian, stochastic, constant: the left wall at x = 0 acts as above, with the
  outgoing speed from `walls.outgoing_speed`.
- frequency: the left wall reflects; after every `period_steps`-th step (steps k, 2k, ...) the
  left-most particle's v(t + h/2) is replaced by a Maxwell-Boltzmann draw at T_wall.
- wall_particle_nh: no hard left wall. A wall particle (mass 1) tethered at x0 = -2^(1/6) by
  (k/2)(x_w - x0)^2, WCA with particle 0 (no dissipation), Nose-Hoover coupled. The tether is
  one WCA cut-off left of the box edge, so at rest it touches nothing with x > 0 and particle 0
  meets it near x = 0, like a wall at the box edge. Leap-frog with the same implicit midpoint
  friction as the dissipation, zeta at integer times:
      p(t+h/2) = [p(t-h/2) (1 - h zeta(t)/2) + h f_w(t)] / (1 + h zeta(t)/2),
      zeta(t+h) = zeta(t) + (h / tau^2) (p(t+h/2)^2 / T_wall - 1),
      x_w(t+h) = x_w(t) + h p(t+h/2),
  time-reversible and second order (p(t) = [p(t-h/2) + p(t+h/2)]/2 in the friction). The wall
  particle starts at x0 with a Maxwell-Boltzmann velocity at T_wall, zeta = 0.

Initial state: lattice x_i = (i + 1/2) L / N (spacing 1/rho, half a spacing from each wall),
Maxwell-Boltzmann velocities at T0, total momentum zero, rescaled so (1/N) sum v^2 = T0
exactly. A lattice closer than sigma = 1 (rho > 1) is an overlapping start.

Code: `init(params, rng) -> State` and `run(state, params, observables, rng) -> (State,
result)` over typed records (`State`, `Model`, `Clock`, `Recorders`, `Work`, `Carry`, `Step`:
NamedTuples numba compiles and caches); `simulate` is the two in one call. The time loop
`_kernel` (its result: `Outcome`) calls one small inlined function per job, each given the
step's values (`Step`): `_advance` (the particles' step: `_contacts`, the contact
bookkeeping; `_kick`, the implicit step of the chains in contact, per chain `_sweep`
(forces + Thomas forward sweep) and `_back_substitute`; `_drift`; or the two passes over
the whole line, `_sweep_all` + `_back_drift`, compiled apart rather than inlined),
`_sample` + `_record` (sums and recordings at sample steps), `_resync` (adaptive step),
`_left_boundary`, `_right_wall`. Each formula is written once: the WCA force and energy
(`_wca_force`, `_wca_energy`, also behind `wca_force` and `wca_potential`; the start's half
kick keeps its own vectorised force, `_forces`), a row of the implicit system
(`_thomas_row`), the back substitution over a chain or the whole line (`_back_substitute`),
the drift x + h v (`_moved`). The forward sweep has two loops, a chain's (`_sweep`: every
pair in contact) and the whole line's (`_sweep_all`: each pair tested), built of the same
row, force and coupling: one loop for both, with the test behind a flag, costs the chains
4 % more instructions per step (docs/numerics.md).

Performance: pay only for contacts. A particle out of contact on both sides has the identity
as its row of the tridiagonal system (g = 0, no force), so v(t + h/2) = v(t - h/2) and it
drifts, x += h v: bit-identical to solving the whole line. Each step finds the chains of
particles in contact (`_contacts`: contact flags, set by the last step's drift or in a
vectorised pass, then a scan that skips 8 pairs without contact per test) and solves only
those; the Thomas
sweep's rows start afresh at a chain's first particle (no division chain across chains).
When nearly all pairs are in contact (> DENSE) one sweep of the whole line (no chain ends
to find) runs instead. The loop is compiled without numba's reference counting (it
allocates nothing, and the small functions then take arrays and records for free) and with
numba's error_model "numpy": no test for zero before every division (a division by zero
gives inf; a gap of 0 then fails the gap check before v is written). What these choices
measured: docs/numerics.md, "Measured costs of the compiled loops"; figures:
benchmarks/bench.py. numba's on-disk cache holds the compiled loop; call `warmup()` once
before starting parallel jobs so they load it instead of racing to write it.

Stability: the run stops with `InstabilityError` (cause and a smaller h) when a gap r falls
below r_crit(h), where h * sqrt(2 U''(r)) = 1.5 (the collision is resolved by < ~4 steps
per oscillation period; leap-frog diverges at 2), when particles pass through each other or
leave the box, or when anything becomes non-finite. Nothing NaN is ever returned.
It also stops when a pair in contact has h gamma D^p > DAMP_MAX = 3: the implicit midpoint
step multiplies the pair's relative velocity by (1 - x)/(1 + x), which for x > 3 is below
-1/2, a spurious reversal (the contact bounces instead of being overdamped): such a run
completes, its energy falling throughout, with a wrong temperature (the stability table's
case: docs/numerics.md, "Checks before any job").
`preflight` (run by the pipeline at parse time and by every runner.run_case) refuses in
advance what is known to fail: rho > 1 (overlapping lattice), h > h_limit(T) for the
hottest expected temperature (a 25 kT collision must stay within the run-time limit),
and h gamma D^p > 3 at that collision's deformation.
"""

import math
import time
from typing import NamedTuple

import numba
import numpy as np

from . import kernelcache  # noqa: F401  (before the first cached kernel)
from . import observe, walls
from ..errors import ConfigError, InstabilityError
from .params import SOFT_OBSERVABLES, resolve_soft as resolve_params
from .sigint import compiled_loop

RC = 2.0 ** (1.0 / 6.0)
OMEGA_H_MAX = 1.5  # stop when h * omega(closest gap) exceeds this
# stop when a pair's h gamma D^p exceeds this: the implicit midpoint step multiplies the
# pair's relative velocity by (1 - x) / (1 + x) < -1/2, a reversal instead of a decay
DAMP_MAX = 3.0
# Above this fraction of pairs in contact a step sweeps the whole line (`_sweep_all`) instead
# of the chains in contact (`_contacts`, `_kick`), near where the two cost the same
# (docs/numerics.md). The fraction is probed every PROBE_EVERY steps (and at samples).
DENSE = 0.94
PROBE_EVERY = 64

OBSERVABLES = SOFT_OBSERVABLES

# flag bits of the kernel
F_T, F_COM, F_EN, F_PKE, F_VH, F_WH, F_BE, F_PROF, F_DIS = (1 << k for k in range(9))
_FLAG_OF = {"temperature": F_T, "com": F_COM, "energy": F_EN, "particle_ke": F_PKE,
            "speed_hist": F_VH, "wall_v_hist": F_WH, "boundary_energy": F_BE,
            "profiles": F_PROF, "dissipation": F_DIS}  # final_state needs nothing of the kernel
# from the registry (distinct bits, so the sum is their union; a sampled observable without
# a flag here fails at import): those that need sample steps, those that write the times t
F_SAMPLED = sum(_FLAG_OF[name]
                for name in observe.names("soft", observe.SERIES, observe.AVERAGED))
F_SERIES = sum(_FLAG_OF[name] for name in observe.names("soft", observe.SERIES))
X_TETHER = -RC  # the wall particle's tether (wall_particle_nh)

# The compiled loops index with unsigned integers (`np.uint64(i)`, `i + U1`, `U0`): numba
# puts a negative-index fix-up on every access with a signed index (3 instructions and a
# register each; what it cost: docs/numerics.md).
U0, U1 = np.uint64(0), np.uint64(1)

# status codes of the kernel
OK, ERR_GAP, ERR_BOX, ERR_NAN, ERR_BUDGET, ERR_DAMP = 0, 1, 2, 3, 4, 5


# --------------------------------------------------------------------------- physics helpers
def wca_potential(r):
    """U(r) of the WCA pair potential (0 from rc on) for a number or an array (`_wca_energy`)."""
    r = np.asarray(r, dtype=float)
    return _wca_of(r.ravel(), False).reshape(r.shape)


def wca_force(r):
    """-U'(r) of the WCA pair potential (0 from rc on) for a number or an array (`_wca_force`)."""
    r = np.asarray(r, dtype=float)
    return _wca_of(r.ravel(), True).reshape(r.shape)


def suggest_h(h, gap=None, T=None):
    """A step that resolves a collision at `gap` (or a rare 12 kT collision at temperature T)."""
    cand = [0.5 * h]
    if gap is not None and gap > 0.05:
        cand.append(1.0 / math.sqrt(2.0 * wca_curvature(gap)))
    if T is not None and np.isfinite(T) and T > 0:
        r = (4.0 / (12.0 * T)) ** (1.0 / 12.0) if 12.0 * T > 1.0 else 1.0
        cand.append(1.0 / math.sqrt(2.0 * wca_curvature(min(r, 1.0))))
    return float(f"{min(cand):.2g}")


# A head-on pair collision in a 1D gas at temperature T has relative kinetic energy E with
# P(> E) = exp(-E / T) (flux-weighted relative velocity). 25 kT: probability 1.4e-11 per
# collision, so a run of 1e9 collisions meets it with probability ~1 % (the margin measured
# at the 20 kT and 25 kT limits: docs/numerics.md, "Checks before any job").
RARE_COLLISION_KT = 25.0


def turning_gap(E):
    """Closest approach of a head-on collision with relative energy E: U(r) = E, i.e.
    (2 r^-6 - 1)^2 = E for r < rc."""
    return ((1.0 + math.sqrt(E)) / 2.0) ** (-1.0 / 6.0)


def h_limit(T):
    """Largest step the run-time check tolerates for a rare (25 kT) collision at T:
    h sqrt(2 U''(r)) = OMEGA_H_MAX at r = turning_gap(RARE_COLLISION_KT T)."""
    r = turning_gap(RARE_COLLISION_KT * T)
    return OMEGA_H_MAX / math.sqrt(2.0 * wca_curvature(r))


def hottest_temperature(q):
    """Highest temperature the run is expected to reach: T0, and T_wall unless both walls
    only reflect (dissipation and the integrator's O(h^2) heating aside)."""
    return max(q["T0"], q["T_wall"] if q["thermostat"] != "reflecting" else 0.0)


def preflight(q):
    """Refuse, before any work, a run that is known to fail: the lattice start overlaps
    (rho > 1), or h is too large for the hottest expected collision (`h_limit`). The
    run-time checks stay as the backstop for what cannot be known in advance."""
    if q["rho"] > 1.0:
        raise ConfigError(
            f"rho = {q['rho']}: the lattice start puts neighbours 1/rho = {1 / q['rho']:.4g} "
            f"apart, closer than sigma = 1 (overlapping cores); allowed range (0, 1]")
    T = hottest_temperature(q)
    D = RC - turning_gap(RARE_COLLISION_KT * T)
    h_top = max(q["h"], q["h_max"]) if q["h_mode"] == "adaptive" else q["h"]
    Dp = D ** q["dis_exponent"]
    x = h_top * q["gamma"] * Dp
    if x > DAMP_MAX:
        h_ok = float(f"{0.9 * DAMP_MAX / (q['gamma'] * Dp):.2g}")
        raise ConfigError(
            f"gamma = {q['gamma']}: h gamma D^p = {x:.3g} > {DAMP_MAX} at the deformation "
            f"D = {D:.3g} of a {RARE_COLLISION_KT:.0f} kT collision (T = {T:.4g}, h = {h_top}): "
            f"the implicit midpoint step would reverse relative velocities instead of damping "
            f"them; allowed gamma <= {DAMP_MAX / (h_top * Dp):.3g} at this h, or h <= {h_ok}")
    limit = h_limit(T)
    if q["h"] > limit:
        unit = 10.0 ** (math.floor(math.log10(limit)) - 1)
        hint = math.floor(limit / unit) * unit  # two digits, rounded down
        raise ConfigError(
            f"h = {q['h']}: too large for the WCA core at T = {T:.4g} (max of T0 and the wall's "
            f"T_wall): a collision of {RARE_COLLISION_KT:.0f} kT comes within "
            f"r = {turning_gap(RARE_COLLISION_KT * T):.4g}, where h*omega exceeds "
            f"{OMEGA_H_MAX}; allowed range (0, {limit:.3g}], try h <= {hint:.2g}")


# --------------------------------------------------------------------------- typed records
class State(NamedTuple):
    """Where a run stands; `run` continues from it bit-identically. Pickles; numba compiles it.

    x: x(t); v_half: v(t - h/2); x_w, p_w, zeta: the wall particle's position, p(t - h/2)
    and Nose-Hoover variable (wall_particle_nh only); t: the time; h: the step the next step
    takes (adaptive runs re-choose it; 0: the parameters' h); steps: steps taken so far.
    """
    x: np.ndarray
    v_half: np.ndarray
    x_w: float = -RC
    p_w: float = 0.0
    zeta: float = 0.0
    t: float = 0.0
    h: float = 0.0
    steps: int = 0


class Model(NamedTuple):
    """The physics of a run: constants of the time loop."""
    L: float
    gamma: float
    p: float  # dis_exponent
    pmode: int  # p = 1/2, 3/2, 1 or other (`_g_of`)
    kind: int  # thermostat code (walls)
    T_wall: float
    nh_tau: float
    tether_k: float
    x_tether: float
    plain: bool  # wall_reflection "plain"
    period: int  # frequency thermostat: steps between draws


class Clock(NamedTuple):
    """Time stepping and sampling (the last six: adaptive step only)."""
    n_steps: int  # steps (adaptive: the budget)
    sample_every: int
    eq_steps: int
    h: float  # the first step
    adaptive: bool
    n_samples: int  # adaptive: sample intervals
    h_max: float
    h_ref: float
    T_ref: float
    sample_dt: float
    t_end: float
    t_eq: float
    dense: float  # fraction of pairs in contact above which a step sweeps the whole line


class Recorders(NamedTuple):
    """What the loop records: flags (F_*), histogram bins and range, one array per recorded
    quantity (length 0 when not recorded), the counters (slots C_*) and sums (slots S_*)."""
    flags: int
    nb: int
    vmax: float
    t: np.ndarray
    T: np.ndarray
    com: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    total: np.ndarray
    particle_energy: np.ndarray
    dissipation: np.ndarray
    h: np.ndarray  # adaptive: the step of each sample interval
    particle_ke: np.ndarray
    speed_hist: np.ndarray
    wall_v_hist: np.ndarray
    profile_n: np.ndarray
    profile_v2: np.ndarray
    counts: np.ndarray
    sums: np.ndarray


class Work(NamedTuple):
    """Scratch arrays of the time loop: Thomas coefficients, v(t - h/2) at sample steps, the
    chains' first and last particles (chain k: edges[2k]..edges[2k + 1]; at most N / 2 + 1
    chains), the pairs' contact flags (uint8, zero padded to whole 8-byte words past pair
    N - 2) and their uint64 view."""
    cq: np.ndarray
    dp: np.ndarray
    v_old: np.ndarray
    edges: np.ndarray
    flags: np.ndarray
    words: np.ndarray

    @classmethod
    def empty(cls, N):
        flags = np.zeros(8 * (N // 8 + 1), dtype=np.uint8)
        return cls(np.empty(N), np.empty(N), np.empty(N), np.empty(2 * N + 2, np.int64),
                   flags, flags.view(np.uint64))


class Carry(NamedTuple):
    """What one particles' step (`_advance`) hands to the next: dense, more than Clock.dense
    of the pairs were in contact at the last probe (sweep the whole line); fresh, the last
    drift set the contact flags."""
    dense: bool
    fresh: bool


class Step(NamedTuple):
    """The step the loop takes: its number i, start time t, size h and the closest gap it
    resolves (r_crit(h)); whether it samples x(t), v(t), counts for the averages (from
    eq_steps / t_eq on) and for the boundary energy; the wall particle's push on particle 0
    at x(t) (0 without one)."""
    i: int
    t: float
    h: float
    rcrit: float
    sample: bool
    in_eq: bool
    boundary: bool
    f_w0: float


class Outcome(NamedTuple):
    """What the time loop returns: status (OK or ERR_*), the step it stopped at (OK: the
    steps taken), the failure's index and value, the wall particle (x_w, p_w, zeta), the step
    size h of the last step and the time of the last sample (adaptive)."""
    status: int
    step: int
    index: int
    value: float
    x_w: float
    p_w: float
    zeta: float
    h: float
    t_sample: float


# counters of the loop (Recorders.counts), by slot; the last three (and the sums) only over
# the steps after eq_steps that the boundary energy counts
COUNTERS = ("wall_hits_left", "wall_hits_right", "thermostat_events",
            "wall_particle_contact_steps", "n_samples", "n_samples_eq", "speed_hist_overflow",
            "wall_v_hist_overflow", "boundary_wall_hits", "boundary_contact_steps",
            "boundary_contacts")
(C_LEFT, C_RIGHT, C_THERMO, C_NH_STEPS, C_SAMPLES, C_SAMPLES_EQ, C_VH_OVER, C_WH_OVER,
 C_BE_LEFT, C_BE_NH_STEPS, C_BE_NH_BEGUN) = range(len(COUNTERS))
SUMS = ("boundary_energy_total", "boundary_energy_abs_total", "boundary_steps",
        "boundary_time")
S_BE, S_BE_ABS, S_BE_STEPS, S_BE_TIME = range(len(SUMS))


# --------------------------------------------------------------------------- compiled parts
@numba.njit(cache=True, inline="always")
def _wca_force(r):
    """WCA pair force -U'(r) (r < rc), positive: repulsive."""
    ir = 1.0 / r
    ir2 = ir * ir
    ir6 = ir2 * ir2 * ir2
    return 24.0 * ir * ir6 * (2.0 * ir6 - 1.0)


@numba.njit(cache=True, inline="always")
def _wca_energy(r):
    """WCA pair energy U(r) (r < rc)."""
    ir2 = 1.0 / (r * r)
    ir6 = ir2 * ir2 * ir2
    return 4.0 * (ir6 * ir6 - ir6) + 1.0


@numba.njit(cache=True)
def _wca_of(r, force):
    """`_wca_force` (force) or `_wca_energy` of each gap in the array r, 0 from rc on."""
    out = np.zeros(r.shape[0])
    for i in range(r.shape[0]):
        if r[i] < RC:
            out[i] = _wca_force(r[i]) if force else _wca_energy(r[i])
    return out


@numba.njit(cache=True, inline="always")
def _moved(x, v, h):
    """The leap-frog's drift: x(t + h) = x(t) + h v(t + h/2)."""
    return x + h * v


@numba.njit(cache=True)
def wca_curvature(r):
    """U''(r) of the WCA core (r < rc)."""
    return 24.0 * (26.0 * r**-14.0 - 7.0 * r**-8.0)


@numba.njit(cache=True)
def gap_for_omega(omega):
    """Gap r < rc at which the pair frequency sqrt(2 U''(r)) equals omega (bisection)."""
    lo = 0.05
    hi = RC
    if math.sqrt(2.0 * wca_curvature(hi)) >= omega:
        return hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if math.sqrt(2.0 * wca_curvature(mid)) > omega:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@numba.njit(cache=True)
def r_crit(h):
    """Smallest gap tolerated at step h: h sqrt(2 U''(r_crit)) = OMEGA_H_MAX."""
    return gap_for_omega(OMEGA_H_MAX / h)


@numba.njit(cache=True)
def thomas(lower, diag, upper, rhs):
    """Solve a tridiagonal system: lower[i] x[i-1] + diag[i] x[i] + upper[i] x[i+1] = rhs[i].

    lower[0] and upper[-1] are ignored. The textbook algorithm (reference for the tests).
    """
    n = diag.shape[0]
    cp = np.empty(n)
    dp = np.empty(n)
    m = diag[0]
    cp[0] = upper[0] / m
    dp[0] = rhs[0] / m
    for i in range(1, n):
        m = diag[i] - lower[i] * cp[i - 1]
        cp[i] = upper[i] / m
        dp[i] = (rhs[i] - lower[i] * dp[i - 1]) / m
    out = np.empty(n)
    out[n - 1] = dp[n - 1]
    for i in range(n - 2, -1, -1):
        out[i] = dp[i] - cp[i] * out[i + 1]
    return out


@numba.njit(cache=True, inline="always")
def _g_of(D, gamma, pmode, p):
    """Dissipation coefficient gamma D^p of a pair at deformation D > 0."""
    if pmode == 0:
        return gamma * math.sqrt(D)
    if pmode == 1:
        return gamma * D * math.sqrt(D)
    if pmode == 2:
        return gamma * D
    return gamma * D**p


@numba.njit(cache=True)
def dissipative_step(x, v, a, h, gamma, p):
    """One implicit velocity update v(t-h/2) -> v(t+h/2) at positions x with accelerations a
    (the system of the module docstring assembled in full and solved by `thomas`: the tests'
    reference for the fused sweep of the time loop)."""
    n = x.shape[0]
    hg = np.zeros(n + 1)  # hg[i] = (h/2) g between i-1 and i; hg[0] = hg[n] = 0
    for i in range(n - 1):
        D = RC - (x[i + 1] - x[i])
        if D > 0.0:
            hg[i + 1] = 0.5 * h * gamma * D**p
    lower = np.empty(n)
    diag = np.empty(n)
    upper = np.empty(n)
    rhs = np.empty(n)
    for i in range(n):
        gl = hg[i]
        gr = hg[i + 1]
        lower[i] = -gl
        upper[i] = -gr
        diag[i] = 1.0 + gl + gr
        r = v[i] * (1.0 - gl - gr) + h * a[i]
        if i > 0:
            r += gl * v[i - 1]
        if i < n - 1:
            r += gr * v[i + 1]
        rhs[i] = r
    return thomas(lower, diag, upper, rhs)


@numba.njit(cache=True, inline="always")
def _thomas_row(v_i, v_prev, v_next, gl, gr, ha, prev, first):
    """Row i of the implicit step ((h/2) g couplings gl to the left, gr to the right, velocity
    kick ha = h a): its Thomas coefficients (cq, dp) from those of row i - 1, prev (a chain's
    first row: gl = 0, prev = (0, 0) give 1 / (1 + gr) and rhs / (1 + gr) exactly). `first`
    (gl = 0) takes that result without prev: the same numbers, and no wait for the division
    of the row before (the whole-line sweep, where rows out of contact are many)."""
    rhs = v_i * (1.0 - gl - gr) + gl * v_prev + gr * v_next + ha
    if first:
        inv = 1.0 / (1.0 + gr)
        return gr * inv, rhs * inv
    cq_prev, dp_prev = prev
    inv = 1.0 / (1.0 + gl + gr - gl * cq_prev)
    return gr * inv, (rhs + gl * dp_prev) * inv


@numba.njit(cache=True, inline="always")
def _contacts(x, wall_contact, flags, words, edges, fresh):
    """The contact bookkeeping of a step: the chains of particles in contact at x(t), maximal
    runs edges[2k]..edges[2k + 1] in which every neighbour pair is closer than rc (particle
    0 starts a chain when it touches the wall particle); every particle outside them is in
    free flight. flags[i] = pair (i, i+1) in contact, in one vectorised pass, or, when
    `fresh` (the last step's `_drift` set them), only for the two end pairs, whose outer
    particles the walls may have moved since. `words` views flags 8 pairs at a time, so
    stretches without contact are skipped 8 pairs per test. Within a word the chain ends
    are found branch-free: a chain's first and last particle are the pairs where the flag
    changes, written at every pair and kept when the count of changes moves on. flags
    beyond pair N - 2 stay 0 (padding). Returns (number of chains, pairs in contact)."""
    N = x.shape[0]
    if fresh:
        flags[0] = 1 if x[1] - x[0] < RC else 0
        flags[N - 2] = 1 if x[N - 1] - x[N - 2] < RC else 0
    else:
        for i in range(N - 1):
            flags[i] = 1 if x[i + 1] - x[i] < RC else 0
    inside = np.uint64(1 if wall_contact else 0)
    n_edges = inside
    pairs = np.uint64(0)
    edges[0] = 0
    for k in range(words.shape[0]):
        if words[k] == 0 and inside == 0:
            continue
        for i in range(8 * k, 8 * k + 8):
            touch = np.uint64(flags[i])
            pairs += touch
            edges[n_edges] = i
            n_edges += touch ^ inside
            inside = touch
    return np.int64(n_edges >> U1), np.int64(pairs)


@numba.njit(cache=True, inline="always")
def _sweep(x, v, w, chain, now, m, closest):
    """Pass 1 over one chain lo..hi = chain (np.uint64, `U1`), every pair in contact: the
    pair forces at x(t), the couplings (h/2) gamma D^p and the Thomas forward sweep, fused,
    into w.cq, w.dp; the force on particle lo from its left is now.f_w0 (the wall particle)
    when lo = 0. closest: (gap, index) of the closest pair so far. Returns (status, index,
    value, closest): ERR_DAMP at the first pair with h gamma D^p > DAMP_MAX, else OK."""
    lo, hi = chain
    cq, dp = w.cq, w.dp
    h = now.h
    f_left = now.f_w0 if lo == U0 else 0.0
    h2 = 0.5 * h
    dissip = m.gamma > 0.0
    gmin, imin = closest
    gl = 0.0
    row = (0.0, 0.0)
    v_prev = v[lo - U1] if lo > U0 else 0.0
    v_i = v[lo]
    for i in range(lo, hi):  # the rows with a right neighbour in the chain
        v_next = v[i + U1]
        r = x[i + U1] - x[i]
        if r < gmin:
            gmin = r
            imin = np.int64(i)
        F = _wca_force(r)
        gr = 0.0
        if dissip:
            gr = h2 * _g_of(RC - r, m.gamma, m.pmode, m.p)
            if gr > 0.5 * DAMP_MAX:
                return ERR_DAMP, np.int64(i), 2.0 * gr, (gmin, imin)
        row = _thomas_row(v_i, v_prev, v_next, gl, gr, h * (f_left - F), row, False)
        cq[i], dp[i] = row
        f_left = F
        gl = gr
        v_prev = v_i
        v_i = v_next
    v_next = v[hi + U1] if hi + U1 < np.uint64(x.shape[0]) else 0.0  # the last row: no contact
    cq[hi], dp[hi] = _thomas_row(v_i, v_prev, v_next, gl, 0.0, h * f_left, row, False)
    return OK, -1, 0.0, (gmin, imin)


@numba.njit(cache=True, inline="always")
def _back_substitute(x, v, w, chain, h, drift):
    """Pass 2 over one chain lo..hi (np.uint64) from its right end: v(t + h/2) = dp + cq v_next
    (the last row's cq is 0: no contact to its right); with `drift`, x(t + h) in the same
    pass."""
    lo, hi = chain
    cq, dp = w.cq, w.dp
    vn = v[hi + U1] if hi + U1 < np.uint64(x.shape[0]) else 0.0
    # a signed trip count: a range over np.uint64 costs each chain 7-25 instructions of length
    # clamp and unrolling set-up (docs/numerics.md)
    for j in range(np.int64(hi - lo) + 1):  # i = hi, ..., lo
        i = hi - np.uint64(j)
        vn = dp[i] + cq[i] * vn
        v[i] = vn
        if drift:
            x[i] = _moved(x[i], vn, h)


@numba.njit(cache=True, inline="always")
def _chain(edges, k):
    """Chain k's first and last particle (np.uint64)."""
    return np.uint64(edges[2 * k]), np.uint64(edges[2 * k + 1])


@numba.njit(cache=True, inline="always")
def _kick(x, v, w, n, now, m):
    """v(t + h/2) of the n chains in w.edges (forward sweeps, then back substitutions from the
    right); the particles in free flight keep their velocity (their row of the system is the
    identity). Returns (status, index, value): ERR_DAMP, or ERR_GAP at the closest pair if it
    is below now.rcrit; v is untouched on an error."""
    closest = (np.inf, np.int64(-1))
    for k in range(n):
        status, index, value, closest = _sweep(x, v, w, _chain(w.edges, k), now, m, closest)
        if status != OK:
            return status, index, value
    gmin, imin = closest
    if not gmin > now.rcrit:
        return ERR_GAP, imin, gmin
    for k in range(n - 1, -1, -1):
        _back_substitute(x, v, w, _chain(w.edges, k), now.h, False)
    return OK, -1, 0.0


# The whole-line passes are compiled apart rather than inlined (as fast), and, allocating
# nothing, like the loop without reference counting.
@numba.njit(cache=True, _nrt=False, error_model="numpy")
def _sweep_all(x, v, w, now, m):
    """Pass 1 of a dense step (most pairs in contact): the forward sweep of `_sweep` over the
    whole line, where a pair out of contact gets no force and no coupling and the row after
    it starts afresh (gl = 0: `_thomas_row`'s `first`, no wait for the row before). Every
    pair is checked (now.f_w0: the wall particle's push on particle 0). Returns (status, index,
    value): ERR_DAMP as `_sweep`, ERR_GAP at the closest pair if it is below now.rcrit."""
    N = x.shape[0]
    h = now.h
    h2 = 0.5 * h
    dissip = m.gamma > 0.0
    gmin = np.inf
    imin = -1
    gl = 0.0
    row = (0.0, 0.0)
    f_left = now.f_w0
    v_prev = 0.0
    v_i = v[0]
    for i in range(N):
        v_next = 0.0
        F = 0.0
        gr = 0.0
        if i < N - 1:
            v_next = v[i + 1]
            r = x[i + 1] - x[i]
            if r < gmin:
                gmin = r
                imin = i
            if r < RC:
                F = _wca_force(r)
                if dissip:
                    gr = h2 * _g_of(RC - r, m.gamma, m.pmode, m.p)
                    if gr > 0.5 * DAMP_MAX:
                        return ERR_DAMP, i, 2.0 * gr
        row = _thomas_row(v_i, v_prev, v_next, gl, gr, h * (f_left - F), row, gl == 0.0)
        w.cq[i], w.dp[i] = row
        f_left = F
        gl = gr
        v_prev = v_i
        v_i = v_next
    if not gmin > now.rcrit:
        return ERR_GAP, imin, gmin
    return OK, -1, 0.0


@numba.njit(cache=True, _nrt=False, error_model="numpy")
def _back_drift(x, v, w, h):
    """Pass 2 of a dense step without a sample: `_back_substitute` over the whole line, with
    the drift x(t + h)."""
    _back_substitute(x, v, w, (U0, np.uint64(x.shape[0] - 1)), h, True)


@numba.njit(cache=True, inline="always")
def _drift(x, v, h, flags):
    """x(t + h) = x(t) + h v(t + h/2), and the next step's contact flags of `_contacts` in the
    same pass over x."""
    N = x.shape[0]
    for i in range(N - 1):  # x(t + h) of i + 1 computed twice: no dependence, vectorised
        xi = _moved(x[i], v[i], h)
        flags[i] = 1 if _moved(x[i + 1], v[i + 1], h) - xi < RC else 0
        x[i] = xi
    x[N - 1] = _moved(x[N - 1], v[N - 1], h)


@numba.njit(cache=True, inline="always")
def _advance(x, v, w, now, m, c, carry):
    """The particles' step: v(t + h/2), and x(t + h) unless at a sample (v(t - h/2) is then
    kept in w.v_old). Only the chains in contact are solved and the rest drifts; when more
    than c.dense (c: the `Clock`) of the pairs were in contact at the last probe (every
    PROBE_EVERY steps and at samples), the whole line is swept at once. now.f_w0: the wall
    particle's push on particle 0, which starts a chain when nonzero (a contact whose force
    rounds to 0 leaves particle 0's row the identity: free flight, as the whole-line sweep
    has it too); w: the `Work` arrays; carry: the last step's `Carry`. Returns (status,
    index, value, carry)."""
    probe = now.sample or now.i % PROBE_EVERY == 0
    if carry.dense and not probe:
        status, index, value = _sweep_all(x, v, w, now, m)
        if status == OK:
            _back_drift(x, v, w, now.h)
        return status, index, value, Carry(True, False)
    if now.sample:
        for i in range(x.shape[0]):
            w.v_old[i] = v[i]
    n, pairs = _contacts(x, now.f_w0 != 0.0, w.flags, w.words, w.edges, carry.fresh)
    dense = pairs > c.dense * (x.shape[0] - 1) if probe else carry.dense
    status, index, value = _kick(x, v, w, n, now, m)
    if status == OK and not now.sample:
        _drift(x, v, now.h, w.flags)
        return status, index, value, Carry(dense, True)
    return status, index, value, Carry(dense, False)


@numba.njit(cache=True, inline="always")
def _hist_add(hist, value, vmax, scale, nb):
    """Count value in the histogram of [-vmax, vmax]; 1 if it falls outside, else 0."""
    b = math.floor((value + vmax) * scale)
    if b >= 0 and b < nb:
        hist[b] += 1
        return 0
    return 1


@numba.njit(cache=True, inline="always")
def _sample(x, v_old, v, now, m, rec, adaptive):
    """A sample step `now` after the kick: at x(t) and v(t) = [v(t-h/2) + v(t+h/2)]/2 (v_old:
    v(t-h/2)) the sums (v^2, x, pair energy, dissipated power) and the per-particle
    recordings; then, in the same pass, the drift (adaptive: v(t) is left in v_old for
    `_resync`). Returns the four sums."""
    N = x.shape[0]
    h, in_eq = now.h, now.in_eq
    fl = rec.flags
    do_en = (fl & F_EN) != 0
    do_dis = (fl & F_DIS) != 0 and m.gamma > 0.0
    do_pke = (fl & F_PKE) != 0
    do_vh = (fl & F_VH) != 0
    do_prof = (fl & F_PROF) != 0
    nb = rec.nb
    vscale = nb / (2.0 * rec.vmax)
    xscale = nb / m.L
    s_v2 = 0.0
    s_x = 0.0
    s_pe = 0.0
    s_dis = 0.0
    x_next_old = 0.0
    vt_next = 0.0
    for i in range(N - 1, -1, -1):
        vn = v[i]
        vt = 0.5 * (v_old[i] + vn)
        xi = x[i]
        v2 = vt * vt
        s_v2 += v2
        s_x += xi
        if i < N - 1:
            r = x_next_old - xi
            if r < RC:
                if do_en:
                    s_pe += _wca_energy(r)
                if do_dis:
                    # the power the implicit friction removes this step: g (v_i - v_j)^2 at v(t)
                    dv = vt_next - vt
                    s_dis += _g_of(RC - r, m.gamma, m.pmode, m.p) * dv * dv
        vt_next = vt
        if in_eq:
            if do_pke:
                rec.particle_ke[i] += 0.5 * v2
            if do_vh:
                rec.counts[C_VH_OVER] += _hist_add(rec.speed_hist, vt, rec.vmax, vscale, nb)
            if do_prof:
                b = min(max(math.floor(xi * xscale), 0), nb - 1)
                rec.profile_n[b] += 1
                rec.profile_v2[b] += v2
        x_next_old = xi
        if adaptive:
            v_old[i] = vt  # the drift follows once the new step is known
        else:
            x[i] = _moved(xi, vn, h)
    return s_v2, s_x, s_pe, s_dis


@numba.njit(cache=True, inline="always")
def _wall_particle_kick(wall, f_w0, h, m):
    """The wall particle's p(t + h/2) (wall = x_w, p_w = p(t - h/2), zeta at t): tether and
    WCA force, implicit Nose-Hoover friction."""
    x_w, p_w, zeta = wall
    h2 = 0.5 * h
    f = -m.tether_k * (x_w - m.x_tether) - f_w0
    return (p_w * (1.0 - h2 * zeta) + h * f) / (1.0 + h2 * zeta)


@numba.njit(cache=True, inline="always")
def _wall_particle_v(wall, f_w0, h, m):
    """The wall particle's p(t) = [p(t - h/2) + p(t + h/2)] / 2."""
    return 0.5 * (wall[1] + _wall_particle_kick(wall, f_w0, h, m))


@numba.njit(cache=True, inline="always")
def _record(rec, k, sums, N, now, wall, x0, m):
    """Write sample k at the time of step `now` from the sums of `_sample` (x0: particle 0 at
    t), and the wall particle's velocity to its histogram."""
    s_v2, s_x, s_pe, s_dis = sums
    fl = rec.flags
    nh = m.kind == walls.WALL_PARTICLE_NH
    if nh and now.in_eq and (fl & F_WH) != 0:
        rec.counts[C_WH_OVER] += _hist_add(rec.wall_v_hist,
                                           _wall_particle_v(wall, now.f_w0, now.h, m),
                                           rec.vmax, rec.nb / (2.0 * rec.vmax), rec.nb)
    rec.t[k] = now.t
    if fl & F_T:
        rec.T[k] = s_v2 / N
    if fl & F_COM:
        rec.com[k] = s_x / N
    if fl & F_DIS:
        rec.dissipation[k] = s_dis
    if fl & F_EN:
        ke = 0.5 * s_v2
        rec.particle_energy[k] = ke + s_pe  # the particles alone, without the wall particle
        if nh:
            pt = _wall_particle_v(wall, now.f_w0, now.h, m)
            ke += 0.5 * pt * pt
            x_w = wall[0]
            s_pe += 0.5 * m.tether_k * (x_w - m.x_tether) * (x_w - m.x_tether)
            r = x0 - x_w
            if r < RC:
                s_pe += _wca_energy(r)
        rec.kinetic[k] = ke
        rec.potential[k] = s_pe
        rec.total[k] = ke + s_pe


@numba.njit(cache=True, inline="always")
def _resync(x, v, vt, now, c, T_now, last):
    """Adaptive step at the sample `now` (v(t) in vt; last: no sample interval follows but
    the run's rest): the step of the next interval,
    h' = min(h_max, h_ref sqrt(T_ref / T)) fitted to it, and the leap-frog re-synchronised,
    v(t + h'/2) = v(t) + (h'/h) [v(t + h/2) - v(t)] (same implicit force), x(t + h') =
    x(t) + h' v(t + h'/2). Returns (h', steps of the interval)."""
    h_t = c.h_max
    if T_now > 0.0:
        h_t = min(c.h_max, c.h_ref * math.sqrt(c.T_ref / T_now))
    seg = c.t_end - now.t if last else c.sample_dt
    n_seg = max(1, int(math.ceil(seg / h_t)))
    h_new = seg / n_seg
    ratio = h_new / now.h
    for i in range(x.shape[0]):
        vn = vt[i] + ratio * (v[i] - vt[i])
        v[i] = vn
        x[i] = _moved(x[i], vn, h_new)
    return h_new, n_seg


@numba.njit(cache=True, inline="always")
def _crossing_time(y, w, b, h):
    """First s in [0, h] with y + w s + b s^2/2 = 0, given y >= 0 and the end point < 0."""
    if y <= 0.0:
        return 0.0
    disc = w * w - 2.0 * b * y
    disc = max(disc, 0.0)
    den = -w + math.sqrt(disc)
    if den <= 0.0:
        return h
    s = 2.0 * y / den
    return min(s, h)


@numba.njit(cache=True, inline="always")
def _left_wall(x, v, x_old, v_old, h, m, rng):
    """Particle 0 crossed the hard left wall during the step (x_old, v_old: its x(t) and
    v(t - h/2)): reflect it with the thermostat's outgoing speed (located or plain, module
    docstring). Returns the kinetic energy handed to it."""
    if m.plain:
        vin = v[0]
        u = walls.outgoing_speed(m.kind, m.T_wall, rng, vin)
        x[0] = -x[0]
        v[0] = u
        return 0.5 * (u * u - vin * vin)
    acc = (v[0] - v_old) / h
    vt = 0.5 * (v_old + v[0])
    tau = _crossing_time(x_old, vt, acc, h)
    vc = vt + acc * tau
    u = walls.outgoing_speed(m.kind, m.T_wall, rng, vc)
    rest = h - tau
    xn = u * rest + 0.5 * acc * rest * rest
    if xn < 0.0:
        xn = -xn
    x[0] = xn
    v[0] = u + acc * (0.5 * h - tau)
    return 0.5 * (u * u - vc * vc)


@numba.njit(cache=True, inline="always")
def _right_wall(x, v, x_old, v_old, h, m):
    """The last particle crossed the reflecting right wall at L during the step: reflect it."""
    n = x.shape[0] - 1
    if m.plain:
        x[n] = 2.0 * m.L - x[n]
        v[n] = -v[n]
        return
    acc = -(v[n] - v_old) / h
    wt = -0.5 * (v_old + v[n])
    tau = _crossing_time(m.L - x_old, wt, acc, h)
    u = -(wt + acc * tau)
    rest = h - tau
    yn = u * rest + 0.5 * acc * rest * rest
    if yn < 0.0:
        yn = -yn
    x[n] = m.L - yn
    v[n] = -(u + acc * (0.5 * h - tau))


@numba.njit(cache=True, inline="always")
def _add_energy(sums, dE):
    sums[S_BE] += dE
    sums[S_BE_ABS] += abs(dE)


@numba.njit(cache=True, inline="always")
def _wall_particle_force(r, touching, counting, cnt):
    """The wall particle's force on particle 0 at gap r (0 out of contact); counts the
    contact steps (and, when `counting`, those and the contacts begun for the boundary
    energy). Returns (force, in contact)."""
    if not r < RC:
        return 0.0, False
    cnt[C_NH_STEPS] += 1
    if counting:
        cnt[C_BE_NH_STEPS] += 1
        if not touching:
            cnt[C_BE_NH_BEGUN] += 1
    return _wca_force(r), True


@numba.njit(cache=True, inline="always")
def _left_boundary(x, v, old0, wall, now, m, rng, cnt, sums):
    """The left boundary after the drift: the wall particle's step (wall = x_w, p_w, zeta;
    returned updated), or the hard wall's reflection (old0: particle 0's x(t), v(t - h/2));
    then the frequency thermostat's draw. cnt: the counters; sums: the boundary energy's,
    which gain what the step hands over (length 0 when the step does not count for them).
    Arrays, not the `Recorders`: handing the record on to this per-step helper cost ~190
    instructions a step (docs/numerics.md)."""
    x0_old, v0_old = old0
    h, f_w0, step = now.h, now.f_w0, now.i
    be = sums.shape[0] > 0
    if m.kind == walls.WALL_PARTICLE_NH:
        p_new = _wall_particle_kick(wall, f_w0, h, m)
        if be:
            _add_energy(sums, f_w0 * 0.5 * (v0_old + v[0]) * h)
        zeta = wall[2] + h * (1.0 / (m.nh_tau * m.nh_tau)) * (p_new * p_new / m.T_wall - 1.0)
        return _moved(wall[0], p_new, h), p_new, zeta
    if x[0] < 0.0:
        cnt[C_LEFT] += 1
        dE = _left_wall(x, v, x0_old, v0_old, h, m, rng)
        if walls.emits(m.kind):  # the wall drew the outgoing speed
            cnt[C_THERMO] += 1
        if be:
            _add_energy(sums, dE)
            cnt[C_BE_LEFT] += 1
    if m.kind == walls.FREQUENCY and (step + 1) % m.period == 0:
        vin = v[0]
        v[0] = math.sqrt(m.T_wall) * rng.standard_normal()
        cnt[C_THERMO] += 1
        if be:
            _add_energy(sums, 0.5 * (v[0] * v[0] - vin * vin))
    return wall


# _nrt=False: the loop allocates nothing, and without numba's reference counting the small
# functions take arrays and records for free. error_model="numpy": no zero test before each
# division (a zero gap gives inf and fails the gap check, T = 0 gives h = h_max). Their
# measured costs: docs/numerics.md.
@numba.njit(cache=True, _nrt=False, error_model="numpy")
def _kernel(st, m, c, rec, rng, w):
    """The time loop from state `st` (its x and v_half are advanced in place; w: the `Work`
    scratch arrays). Returns (status, step, index, value, x_w, p_w, zeta, h, t_sample) (the
    fields of `Outcome`): the first failure (status OK: step = steps taken), the wall
    particle, the step h of the last step and the time of the last sample (adaptive)."""
    x = st.x
    v = st.v_half
    N = x.shape[0]
    nh = m.kind == walls.WALL_PARTICLE_NH
    v_old = w.v_old
    do_sample = (rec.flags & F_SAMPLED) != 0
    do_be = (rec.flags & F_BE) != 0
    cnt = rec.counts
    sums = rec.sums
    no_sums = sums[:0]
    h = c.h
    rcrit = r_crit(h)
    wall = (st.x_w, st.p_w, st.zeta)
    # contact with the wall particle at the previous step (x(t - h) = x(t) - h v(t - h/2)), so
    # a continuation does not count again a contact begun before it
    touching = nh and (x[0] - h * v[0]) - (st.x_w - h * st.p_w) < RC
    carry = Carry(False, False)  # what `_advance` hands from one step to the next
    k = 0  # samples taken
    seg_left = 0  # adaptive: steps left in the sample interval, taken in it, its start
    jseg = 0
    t_seg = 0.0
    for step in range(c.n_steps):
        if c.adaptive:  # a sample (and a new step) at every sample_dt
            sample = seg_left == 0
            if sample and k >= c.n_samples:
                return (OK, step, -1, 0.0) + wall + (h, t_seg)
            t_now = k * c.sample_dt if sample else t_seg + jseg * h
            in_eq = t_now >= c.t_eq
        else:
            sample = do_sample and step % c.sample_every == 0
            t_now = step * h
            in_eq = step >= c.eq_steps
        boundary = in_eq and do_be  # the step counts for the boundary energy
        f_w0 = 0.0
        if nh:
            r = x[0] - wall[0]
            if not r > rcrit:
                return (ERR_GAP, step, -1, r) + wall + (h, t_seg)
            f_w0, touching = _wall_particle_force(r, touching, boundary, cnt)
        now = Step(step, t_now, h, rcrit, sample, in_eq, boundary, f_w0)
        x0_old, xN_old, v0_old, vN_old = x[0], x[N - 1], v[0], v[N - 1]
        status, index, value, carry = _advance(x, v, w, now, m, c, carry)
        if status != OK:
            return (status, step, index, value) + wall + (h, t_seg)
        if sample:
            totals = _sample(x, v_old, v, now, m, rec, c.adaptive)
            if not math.isfinite(totals[0]):
                return (ERR_NAN, step, -1, totals[0]) + wall + (h, t_seg)
            _record(rec, k, totals, N, now, wall, x0_old, m)
            k += 1
            cnt[C_SAMPLES] += 1
            if in_eq:
                cnt[C_SAMPLES_EQ] += 1
            if c.adaptive:
                h_new, seg_left = _resync(x, v, v_old, now, c, totals[0] / N, k >= c.n_samples)
                v0_old = 2.0 * v_old[0] - v[0]
                vN_old = 2.0 * v_old[N - 1] - v[N - 1]
                if h_new != h:
                    h = h_new
                    rcrit = r_crit(h)
                now = Step(step, t_now, h, rcrit, sample, in_eq, boundary, f_w0)
                rec.h[k - 1] = h
                jseg = 0
                t_seg = t_now
        # the sums or none, not now.boundary beside them: 0.2-0.5 fewer instructions per
        # particle-step (benchmarks/instructions.py, docs/numerics.md)
        wall = _left_boundary(x, v, (x0_old, v0_old), wall, now, m, rng, cnt,
                              sums if boundary else no_sums)
        if x[N - 1] > m.L:
            cnt[C_RIGHT] += 1
            _right_wall(x, v, xN_old, vN_old, h, m)
        if not nh and not x[0] >= 0.0:
            return (ERR_BOX, step, 0, x[0]) + wall + (h, t_seg)
        if not x[N - 1] <= m.L:
            return (ERR_BOX, step, N - 1, x[N - 1]) + wall + (h, t_seg)
        if boundary:
            rec.sums[S_BE_STEPS] += 1.0
            rec.sums[S_BE_TIME] += h
        seg_left -= 1
        jseg += 1
    if c.adaptive and (seg_left > 0 or k < c.n_samples):
        return (ERR_BUDGET, c.n_steps, -1, t_seg + jseg * h) + wall + (h, t_seg)
    return (OK, c.n_steps, -1, 0.0) + wall + (h, t_seg)


# --------------------------------------------------------------------------- Python side
def lattice(N, L):
    """Lattice start: x_i = (i + 1/2) L / N."""
    return (np.arange(N) + 0.5) * (L / N)


def maxwell_boltzmann(N, T, rng):
    """N velocities, total momentum zero, (1/N) sum v^2 = T exactly."""
    v = rng.standard_normal(N)
    v -= v.mean()
    if T == 0.0:
        return np.zeros(N)
    return v * math.sqrt(T / np.mean(v * v))


def _forces(x, xw, nh):
    """WCA accelerations at x (and the wall particle's force on particle 0) for the start's
    half kick, vectorised. Its force is written apart from the loop's `_wca_force` on
    purpose: the two differ in the last bit, and the starts with pairs in contact that the
    pipeline records (the stability table's rho = 0.9 lattice) are this formula's."""
    def force(r):
        ir6 = r**-6.0
        return 24.0 * ir6 * (2.0 * ir6 - 1.0) / r

    r = np.diff(x)
    F = np.zeros_like(r)
    m = r < RC
    F[m] = force(r[m])
    a = np.zeros_like(x)
    a[:-1] -= F
    a[1:] += F
    fw0 = 0.0
    if nh:
        rw = x[0] - xw
        if rw < RC:
            fw0 = force(rw)
        a[0] += fw0
    return a, fw0


def _raise(status, step, index, value, h, T_last, t=None):
    if t is None:
        t = step * h
    if status == ERR_BUDGET:
        raise ConfigError(
            f"n_steps = {step}: the step budget ran out at t = {value:.6g} before t_end "
            f"(h = {h:.3g} at the end); raise n_steps or leave it unset with h_mode adaptive"
        )
    if status == ERR_DAMP:
        raise InstabilityError(
            f"particles {index} and {index + 1} at step {step} (t = {t:.6g}): h gamma D^p = "
            f"{value:.3g} > {DAMP_MAX}, the implicit midpoint step reverses their relative "
            f"velocity (factor {(1 - value) / (1 + value):.2f}) instead of damping it; "
            f"try h <= {float(f'{0.9 * DAMP_MAX / value * h:.2g}')}"
        )
    if status == ERR_GAP:
        if index < 0:
            who = "the wall particle and particle 0"
        else:
            who = f"particles {index} and {index + 1}"
        if not np.isfinite(value):
            raise InstabilityError(
                f"non-finite positions at step {step} (t = {t:.6g}): the step h = {h} is too "
                f"large for the state (T ~ {T_last:.3g}); try h <= {suggest_h(h, T=T_last)}"
            )
        if value <= 0.0:
            raise InstabilityError(
                f"{who} passed through each other at step {step} (t = {t:.6g}, gap {value:.3g}):"
                f" the temperature (T ~ {T_last:.3g}) is too high for h = {h}; "
                f"try h <= {suggest_h(h, T=T_last)}"
            )
        oh = h * math.sqrt(2.0 * wca_curvature(value))
        raise InstabilityError(
            f"{who} came within {value:.4g} at step {step} (t = {t:.6g}): h*omega = {oh:.3g} > "
            f"{OMEGA_H_MAX}, the collision is too hard for h = {h} (T ~ {T_last:.3g}); "
            f"try h <= {suggest_h(h, gap=value, T=T_last)}"
        )
    if status == ERR_BOX:
        raise InstabilityError(
            f"particle {index} left the box at step {step} (t = {t:.6g}, x = {value:.4g}): the "
            f"step h = {h} is too large for T ~ {T_last:.3g}; try h <= {suggest_h(h, T=T_last)}"
        )
    raise InstabilityError(
        f"non-finite velocities at step {step} (t = {t:.6g}): the step h = {h} is too large; "
        f"try h <= {suggest_h(h, T=T_last)}"
    )


def init(params, rng, *, x_init=None, v_init=None):
    """The start of a run (module docstring, "Initial state"): lattice (or x_init) positions,
    Maxwell-Boltzmann (or v_init, taken as v(0)) velocities drawn from rng, v(-h/2) =
    v(0) - (h/2) a(0), and the wall particle at its tether with a Maxwell-Boltzmann velocity."""
    q = resolve_params(params)
    N = q["N"]
    L = N / q["rho"]
    nh = walls.code(q["thermostat"], walls.SOFT_THERMOSTATS) == walls.WALL_PARTICLE_NH
    h = q["h"]
    if x_init is None:
        x = lattice(N, L)
    else:
        x = np.array(x_init, dtype=np.float64)
        if x.shape != (N,) or not np.all(np.isfinite(x)):
            raise ConfigError(f"x_init: must be {N} finite positions")
        if np.any(x < 0.0) or np.any(x > L):
            raise ConfigError(f"x_init: positions must lie in the box [0, {L:.6g}]")
    if v_init is None:
        v0 = maxwell_boltzmann(N, q["T0"], rng)
    else:
        v0 = np.array(v_init, dtype=np.float64)
        if v0.shape != (N,) or not np.all(np.isfinite(v0)):
            raise ConfigError(f"v_init: must be {N} finite velocities")
    gaps = np.diff(x)
    if np.any(gaps < 1.0):
        i = int(np.argmin(gaps))
        g = float(gaps[i])
        u = float(wca_potential(max(g, 1e-3)))
        raise InstabilityError(
            f"particles {i} and {i + 1} start overlapping (gap {g:.4g} < sigma = 1, U = {u:.3g}):"
            f" choose a start with spacing >= 1 (lattice: rho <= 1); a smaller step only "
            f"softens the blow-up (try h <= {suggest_h(h, gap=max(g, 0.06))})"
        )
    x_w = X_TETHER
    pw0 = math.sqrt(q["T_wall"]) * rng.standard_normal() if nh else 0.0
    if nh and x[0] - x_w < RC:
        raise InstabilityError(
            f"particle 0 starts overlapping the wall particle (x0 = {x[0]:.4g} < 0)"
        )
    a0, fw0 = _forces(x, x_w, nh)
    v = v0 - 0.5 * h * a0
    p_w = pw0 - 0.5 * h * (-q["tether_k"] * (x_w - X_TETHER) - fw0) if nh else 0.0
    return State(x, v, float(x_w), float(p_w), 0.0, 0.0, h, 0)


def _checked(state, q):
    """The state as the time loop takes it (float arrays, copies); ConfigError if it does not
    fit the parameters."""
    N = q["N"]
    L = N / q["rho"]
    nh = q["thermostat"] == "wall_particle_nh"
    if not isinstance(state, State):
        raise ConfigError(f"state: must be a soft.State (from soft.init or a run), got "
                          f"{type(state).__name__}")
    x = np.array(state.x, dtype=np.float64)
    v = np.array(state.v_half, dtype=np.float64)
    wall = (state.x_w, state.p_w, state.zeta)
    if x.shape != (N,) or v.shape != (N,):
        raise ConfigError(f"state: x and v_half must have length N = {N}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v)) and np.all(np.isfinite(wall))
            and math.isfinite(state.t) and math.isfinite(state.h) and state.h >= 0.0):
        raise ConfigError("state: values must be finite (h >= 0)")
    if np.any(np.diff(x) <= 0.0) or x[0] < (-np.inf if nh else 0.0) or x[-1] > L:
        raise ConfigError(f"state: positions must be ordered inside the box [0, {L:.6g}]")
    return State(x, v, *(float(w) for w in wall), float(state.t), float(state.h),
                 int(state.steps))


def _n_segments(t_end, sample_dt):
    """Sample times k sample_dt < t_end (k = 0, 1, ...), a relative 1e-9 counting as equal."""
    return max(1, math.ceil(t_end / sample_dt * (1.0 - 1e-9)))


def _records(q, flags, N):
    """Model, Clock and empty Recorders of a run."""
    adaptive = q["h_mode"] == "adaptive"
    p = q["dis_exponent"]
    model = Model(N / q["rho"], q["gamma"], p, {0.5: 0, 1.5: 1, 1.0: 2}.get(p, 3),
                  walls.code(q["thermostat"], walls.SOFT_THERMOSTATS), q["T_wall"], q["nh_tau"],
                  q["tether_k"], X_TETHER, q["wall_reflection"] == "plain", q["period_steps"])
    n = (_n_segments(q["t_end"], q["sample_dt"]) if adaptive
         else -(-q["n_steps"] // q["sample_every"]))
    clock = Clock(q["n_steps"], q["sample_every"], q["eq_steps"], q["h"], adaptive,
                  n if adaptive else 0, q["h_max"], q["h"], q["T0"], q["sample_dt"], q["t_end"],
                  q["t_eq"], DENSE)
    nb = q["hist_bins"]

    def arr(flag, size, dtype=np.float64):
        return np.zeros(size if flags & flag else 0, dtype=dtype)

    rec = Recorders(
        flags, nb, q["hist_vmax"],
        t=np.zeros(max(n, 1)),  # the loop writes sample times whenever it samples
        T=arr(F_T, n), com=arr(F_COM, n),
        kinetic=arr(F_EN, n), potential=arr(F_EN, n), total=arr(F_EN, n),
        particle_energy=arr(F_EN, n), dissipation=arr(F_DIS, n),
        h=np.zeros(n if adaptive else 0), particle_ke=arr(F_PKE, N),
        speed_hist=arr(F_VH, nb, np.int64), wall_v_hist=arr(F_WH, nb, np.int64),
        profile_n=arr(F_PROF, nb, np.int64), profile_v2=arr(F_PROF, nb),
        counts=np.zeros(len(COUNTERS), dtype=np.int64), sums=np.zeros(len(SUMS)))
    return model, clock, rec


def _series(rec, q, flags, cnt, t0):
    """The recorded series of a finished loop (run's result["series"], final state aside)."""
    N, nb = q["N"], q["hist_bins"]
    ns, ns_eq = cnt["n_samples"], cnt["n_samples_eq"]
    series = {}
    if flags & F_SERIES:
        series["t"] = rec.t[:ns] + t0
        if q["h_mode"] == "adaptive":
            series["h"] = rec.h
    if flags & F_T:
        series["T"] = rec.T
    if flags & F_COM:
        series["com"] = rec.com
    if flags & F_DIS:
        series["dissipation"] = rec.dissipation
    if flags & F_EN:
        for key in ("kinetic", "potential", "total", "particle_energy"):
            series[key] = getattr(rec, key)
    if flags & F_PKE:
        series["particle_ke"] = rec.particle_ke / max(ns_eq, 1)
    edges = np.linspace(-q["hist_vmax"], q["hist_vmax"], nb + 1)
    if flags & F_VH:
        series["speed_hist"] = rec.speed_hist
        series["speed_hist_edges"] = edges
    if flags & F_WH:
        series["wall_v_hist"] = rec.wall_v_hist
        series["wall_v_hist_edges"] = edges
    if flags & F_PROF:
        prof_n = rec.profile_n
        series["profile_x"] = (np.arange(nb) + 0.5) / nb
        series["profile_counts"] = prof_n
        series["profile_density"] = prof_n * nb / (N * max(ns_eq, 1))
        series["profile_T"] = np.divide(rec.profile_v2, prof_n, out=np.zeros(nb),
                                        where=prof_n > 0)
    return series


def _counts(q, flags, cnt, acc, steps):
    """The counts of a finished loop (run's result["counts"])."""
    counts = {"n_steps": steps, "n_samples": cnt["n_samples"],
              "n_samples_eq": cnt["n_samples_eq"]}
    for key in ("wall_hits_left", "wall_hits_right", "thermostat_events",
                "wall_particle_contact_steps"):
        counts[key] = cnt[key]
    if flags & F_VH:
        counts["speed_hist_overflow"] = cnt["speed_hist_overflow"]
    if flags & F_WH:
        counts["wall_v_hist_overflow"] = cnt["wall_v_hist_overflow"]
    if flags & F_BE:
        # the same steps as the boundary energy (after eq_steps), unlike the counts above
        counts["boundary_steps"] = int(acc["boundary_steps"])
        for key in ("boundary_wall_hits", "boundary_contact_steps", "boundary_contacts"):
            counts[key] = cnt[key]
    return counts


def _attrs(q, rec, model, acc, out, wall_time, h_first):
    """The attributes of a finished loop (run's result["attrs"]) from its `Outcome` (out)
    and `Recorders` (rec): h_first the loop's first step, out.h its last, rec.h the adaptive
    steps recorded at the samples."""
    flags, steps, h_used = rec.flags, int(out.step), rec.h
    h = q["h"]
    adaptive = q["h_mode"] == "adaptive"
    nh = model.kind == walls.WALL_PARTICLE_NH
    attrs = {
        "engine": "soft",
        "L": model.L,
        "x_left": 0.0,
        "x_right": model.L,
        "x_tether": X_TETHER if nh else 0.0,
        "h": h,
        "gamma": q["gamma"],
        "dis_exponent": q["dis_exponent"],
        "thermostat": q["thermostat"],
        "T_wall": q["T_wall"],
        "wall_reflection": q["wall_reflection"],
        "r_crit": float(r_crit(h_first)),
        "wall_time_s": wall_time,
        "ns_per_particle_step": wall_time * 1e9 / (steps * q["N"]),
        "sim_time": q["t_end"] if adaptive else steps * h,  # as rigid's
    }
    if adaptive:
        attrs.update({
            "h_mode": "adaptive",
            "h_max": q["h_max"],
            "h_final": float(out.h),
            "h_min_used": float(h_used.min()),
            "h_max_used": float(h_used.max()),
            "t_end": q["t_end"],
        })
    if nh:
        attrs["zeta_final"] = float(out.zeta)
    if flags & F_BE:
        net, absolute, t_be = (acc[k] for k in ("boundary_energy_total",
                                                "boundary_energy_abs_total", "boundary_time"))
        n_be = max(acc["boundary_steps"], 1.0)
        attrs["boundary_energy_per_step"] = float(net / n_be)
        attrs["boundary_energy_abs_per_step"] = float(absolute / n_be)
        attrs["boundary_energy_total"] = float(net)
        attrs["boundary_energy_abs_total"] = float(absolute)
        attrs["boundary_time"] = float(t_be)
        if adaptive:
            attrs["boundary_energy_per_time"] = float(net / max(t_be, 1e-300))
            attrs["boundary_energy_abs_per_time"] = float(absolute / max(t_be, 1e-300))
    return attrs


def run(state, params, observables, rng):
    """Continue `state` for the run `params` records (module docstring; observables from
    `OBSERVABLES`; rng: numpy Generator, consumed by the compiled loop). Returns (State,
    result): the state after the run and {"series", "counts", "attrs", "params"} as
    `simulate` describes. Sample times count from state.t; eq_steps / t_eq from the start of
    this run. A continuation with the same rng (pickled alongside) is bit-identical to one
    long run of the same steps (keep the run lengths multiples of sample_every)."""
    q = resolve_params(params, observables)
    obs = tuple(dict.fromkeys(observables))
    if not isinstance(rng, np.random.Generator):
        raise ConfigError("rng: must be a numpy.random.Generator")
    st = _checked(state, q)
    N = q["N"]
    h = q["h"]
    adaptive = q["h_mode"] == "adaptive"
    if not (adaptive and st.h > 0.0):
        st = st._replace(h=h)  # a fixed-h run (or a fresh state) takes the parameters' h
    flags = 0
    for name in obs:
        flags |= _FLAG_OF.get(name, 0)  # final_state needs nothing of the loop
    model, clock, rec = _records(q, flags, N)
    clock = clock._replace(h=st.h)
    t_start = time.perf_counter()
    with compiled_loop():  # Ctrl-C ends the process at once (granular1d.engine.sigint)
        out = Outcome(*_kernel(st, model, clock, rec, rng, Work.empty(N)))
    wall_time = time.perf_counter() - t_start
    x, v = st.x, st.v_half
    if out.status != OK:
        T_last = float(np.mean(v * v)) if np.all(np.isfinite(v)) else float("nan")
        fail = (out.status, out.step, out.index, out.value)
        if adaptive:
            _raise(*fail, out.h, T_last, t=out.t_sample)
        _raise(*fail, h, T_last)
    steps = int(out.step)
    cnt = dict(zip(COUNTERS, rec.counts.tolist()))
    acc = dict(zip(SUMS, rec.sums.tolist()))
    series = _series(rec, q, flags, cnt, st.t)
    counts = _counts(q, flags, cnt, acc, steps)
    attrs = _attrs(q, rec, model, acc, out, wall_time, clock.h)
    for key, val in attrs.items():
        if isinstance(val, float) and not math.isfinite(val):
            raise InstabilityError(f"{key} is not finite; try h <= {suggest_h(h)}")
    for key, val in series.items():
        if val.dtype.kind == "f" and not np.all(np.isfinite(val)):
            raise InstabilityError(f"series {key} is not finite; try h <= {suggest_h(h)}")
    if "final_state" in obs:
        series["x_final"] = x.copy()
        series["v_final"] = v.copy()  # the leap-frog's v(t_end - h/2)
    t_end = st.t + (q["t_end"] if adaptive else q["n_steps"] * h)
    new = State(x, v, float(out.x_w), float(out.p_w), float(out.zeta), t_end, float(out.h),
                st.steps + steps)
    return new, {"series": series, "counts": counts, "attrs": attrs, "params": q}


def simulate(params, observables, rng, *, x_init=None, v_init=None, state=None,
             return_state=False):
    """Run one soft-particle simulation: `init` (or `state`) and `run`; see the module
    docstring for the model and scheme.

    params: plain numbers/strings (keys and ranges: `params.SOFT`), observables: names
    from `OBSERVABLES`, rng: numpy Generator (consumed by the compiled loop).
    x_init / v_init (optional arrays of length N) replace the lattice / Maxwell-Boltzmann start
    (tests use them); v_init is taken as v(0). `state` (a `State`, as returned under "state"
    with return_state=True) continues a run exactly where it stopped (see `run`).

    Returns {"series": {...}, "counts": {...}, "attrs": {...}, "params": {...}} (and
    "state": the `State` after the run, with return_state=True). Samples are taken at
    t = k * sample_every * h, k = 0, 1, ... < n_steps / sample_every, from x(t) and
    v(t) = [v(t-h/2) + v(t+h/2)]/2. Series by observable:
      temperature: "t", "T" ((1/N) sum v^2, wall particle excluded)
      com: "t", "com" (<x>, box [0, L])
      energy: "t", "kinetic" (particles + wall particle), "potential" (pairs, tether, wall
              particle WCA), "total", "particle_energy" (particles' kinetic + pair energy:
              what the boundary energy and the dissipation change)
      particle_ke: "particle_ke" (per particle, mean of v^2/2 over samples with step >= eq_steps)
      speed_hist: "speed_hist", "speed_hist_edges" (v in [-hist_vmax, hist_vmax], hist_bins bins,
              all particles, samples after eq_steps; out of range counted in counts)
      wall_v_hist: "wall_v_hist", "wall_v_hist_edges" (the wall particle's velocity)
      boundary_energy: attrs "boundary_energy_per_step" (net kinetic energy handed to the
              particles by the boundary per step after eq_steps: wall collisions
              (u^2 - v_c^2)/2, frequency replacements, or the wall particle's work
              F_w0 v_0(t) h) and "boundary_energy_abs_per_step" (same with |dE|), their
              sums "boundary_energy_total", "boundary_energy_abs_total" over the
              "boundary_time"; counts over the same steps: "boundary_steps",
              "boundary_wall_hits" (left wall), "boundary_contact_steps" and
              "boundary_contacts" (contacts begun) with the wall particle
      dissipation: "t", "dissipation" (power removed by the contact friction,
              sum over pairs in contact of gamma D^p (v_i - v_j)^2 at v(t): the implicit
              step removes exactly h times this from the kinetic energy when a = 0)
      profiles: "profile_x" (bin centres of X/L), "profile_density" (rho(X)/rho),
              "profile_T" (mean v^2 in the bin, 0 where empty), "profile_counts"
    """
    resolve_params(params, observables)  # the parameter errors first
    if not isinstance(rng, np.random.Generator):
        raise ConfigError("rng: must be a numpy.random.Generator")
    if state is None:
        state = init(params, rng, x_init=x_init, v_init=v_init)
    state, out = run(state, params, observables, rng)
    if return_state:
        out["state"] = state
    return out


def warmup():
    """Compile (or load from numba's cache) the time loop once, e.g. before parallel jobs start,
    so they do not race writing the same cache files. Returns the seconds it took."""
    t = time.perf_counter()
    simulate(
        {"N": 4, "rho": 0.5, "gamma": 0.1, "T0": 1.0, "thermostat": "stochastic", "n_steps": 2,
         "sample_every": 1},
        list(OBSERVABLES),
        np.random.default_rng(0),
    )
    dissipative_step(np.array([0.0, 1.0]), np.zeros(2), np.zeros(2), 0.002, 0.1, 0.5)
    return time.perf_counter() - t
