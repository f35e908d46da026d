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
is the fixed-h run. A returned state carries "h" so a continuation resumes bit-identically.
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

Performance: the Thomas forward sweep skips the dependency on the previous pivot when a pair
is out of contact (bit-identical result), which breaks the division chain (figures:
benchmarks/bench.py, docs/validation.md). numba's on-disk cache holds the compiled loop; call
`warmup()` once before starting parallel jobs so they load it instead of racing to write it.

Stability: the run stops with `InstabilityError` (cause and a smaller h) when a gap r falls
below r_crit(h), where h * sqrt(2 U''(r)) = 1.5 (the collision is resolved by < ~4 steps
per oscillation period; leap-frog diverges at 2), when particles pass through each other or
leave the box, or when anything becomes non-finite. Nothing NaN is ever returned.
It also stops when a pair in contact has h gamma D^p > DAMP_MAX = 3: the implicit midpoint
step multiplies the pair's relative velocity by (1 - x)/(1 + x), which for x > 3 is below
-1/2, a spurious reversal (the contact bounces instead of being overdamped). Found by the
stability table: gamma = 1e5, h = 0.002, N = 100, rho = 0.83, reflecting walls completed
with T(t = 40) = 1.17e-3, 5.4 times the h-converged 2.18e-4 (h = 5e-4 and 2e-5 agree to
0.1 %), the energy falling throughout, so nothing flagged it.
`preflight` (run by the pipeline at parse time and by every runner.run_case) refuses in
advance what is known to fail: rho > 1 (overlapping lattice), h > h_limit(T) for the
hottest expected temperature (a 25 kT collision must stay within the run-time limit),
and h gamma D^p > 3 at that collision's deformation.
"""

import math
import time

import numba
import numpy as np

from . import walls
from .errors import ConfigError, InstabilityError
from .params import SOFT_OBSERVABLES, resolve_soft as resolve_params

RC = 2.0 ** (1.0 / 6.0)
OMEGA_H_MAX = 1.5  # stop when h * omega(closest gap) exceeds this
# stop when a pair's h gamma D^p exceeds this: the implicit midpoint step multiplies the
# pair's relative velocity by (1 - x) / (1 + x) < -1/2, a reversal instead of a decay
DAMP_MAX = 3.0

OBSERVABLES = SOFT_OBSERVABLES

# flag bits of the kernel
F_T, F_COM, F_EN, F_PKE, F_VH, F_WH, F_BE, F_PROF, F_DIS = (1 << k for k in range(9))
_FLAG_OF = {"temperature": F_T, "com": F_COM, "energy": F_EN, "particle_ke": F_PKE,
            "speed_hist": F_VH, "wall_v_hist": F_WH, "boundary_energy": F_BE,
            "profiles": F_PROF, "dissipation": F_DIS}  # final_state needs nothing of the kernel

# status codes of the kernel
OK, ERR_GAP, ERR_BOX, ERR_NAN, ERR_BUDGET, ERR_DAMP = 0, 1, 2, 3, 4, 5


# --------------------------------------------------------------------------- physics helpers
def wca_potential(r):
    r = np.asarray(r, dtype=float)
    ir6 = r**-6.0
    return np.where(r < RC, 4.0 * (ir6 * ir6 - ir6) + 1.0, 0.0)


def wca_curvature(r):
    """U''(r) of the WCA core."""
    return 24.0 * (26.0 * r**-14.0 - 7.0 * r**-8.0)


def gap_for_omega(omega):
    """Gap r < rc at which the pair frequency sqrt(2 U''(r)) equals omega (bisection)."""
    lo, hi = 0.05, RC
    if math.sqrt(2.0 * wca_curvature(hi)) >= omega:
        return hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if math.sqrt(2.0 * wca_curvature(mid)) > omega:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def r_crit(h):
    """Smallest gap tolerated at step h: h sqrt(2 U''(r_crit)) = OMEGA_H_MAX."""
    return gap_for_omega(OMEGA_H_MAX / h)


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
# collision, so a run of 1e9 collisions meets it with probability ~1 %. Measured with the
# 20 kT limit h20 (N = 100, rho = 0.83, stochastic wall, T0 = T_wall = T in 1..1000): h20
# ran 1e5 steps at every T, 1.5 h20 tripped the run-time check within 1.1e4 steps; the
# 25 kT limit is 0.88-0.89 h20.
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


# --------------------------------------------------------------------------- compiled parts
@numba.njit(cache=True)
def _r_crit_nb(h):
    """`r_crit` inside the compiled loop (same bisection), for a step chosen there."""
    omega = OMEGA_H_MAX / h
    lo = 0.05
    hi = RC
    if math.sqrt(2.0 * 24.0 * (26.0 * hi**-14.0 - 7.0 * hi**-8.0)) >= omega:
        return hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if math.sqrt(2.0 * 24.0 * (26.0 * mid**-14.0 - 7.0 * mid**-8.0)) > omega:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@numba.njit(cache=True)
def thomas(lower, diag, upper, rhs):
    """Solve a tridiagonal system: lower[i] x[i-1] + diag[i] x[i] + upper[i] x[i+1] = rhs[i].

    lower[0] and upper[-1] are ignored. Same algorithm as in the time loop.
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
    if pmode == 0:
        return gamma * math.sqrt(D)
    if pmode == 1:
        return gamma * D * math.sqrt(D)
    if pmode == 2:
        return gamma * D
    return gamma * D**p


@numba.njit(cache=True)
def dissipative_step(x, v, a, h, gamma, p):
    """One implicit velocity update v(t-h/2) -> v(t+h/2) at positions x with accelerations a."""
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


@numba.njit(cache=True)
def _kernel(x, v, wst, rng, ip, fp, cq, dp, out_t, out_T, out_com, out_ke, out_pe, out_tot,
            out_part, out_dis, pke, vhist, whist, prof_n, prof_v2, cnt, acc, out_h, hst):
    """The whole time loop. Returns (status, step, index, value) of the first failure
    (status OK: value unused, step = steps taken).

    ip: n_steps, sample_every, eq_steps, thermostat, period_steps, hist_bins, flags, plain, pmode,
        adaptive, n_segments
    fp: h, gamma, p, T_wall, L, r_crit, nh_tau, tether_k, x_tether, hist_vmax,
        h_max, h_ref, T_ref, sample_dt, t_end, t_eq   (the last six: adaptive step only)
    wst: wall particle x_w, p(t-h/2), zeta
    cnt: left hits, right hits, thermostat events, nh contact steps, samples, eq samples,
         speed overflow, wall-v overflow; then, counted with the boundary energy (after
         eq_steps): left wall hits, nh contact steps, nh contacts begun
    acc: boundary energy net, boundary energy abs, steps counted, time counted
    out_h: adaptive: the step of each sample interval
    hst: adaptive, on return: h of the last step, time of the last sample
    """
    N = x.shape[0]
    n_steps = ip[0]
    sample_every = ip[1]
    eq_steps = ip[2]
    kind = ip[3]
    period = ip[4]
    nb = ip[5]
    flags = ip[6]
    plain = ip[7] != 0
    pmode = ip[8]
    h = fp[0]
    gamma = fp[1]
    p = fp[2]
    T_wall = fp[3]
    L = fp[4]
    rcrit = fp[5]
    nh_tau = fp[6]
    kt = fp[7]
    x0 = fp[8]
    vmax = fp[9]
    adaptive = ip[9] != 0
    n_seg_total = ip[10]
    h_max = fp[10]
    h_ref = fp[11]
    T_ref = fp[12]
    sdt = fp[13]
    t_end = fp[14]
    t_eq = fp[15]
    seg_left = 0
    jseg = 0
    t_seg = 0.0
    h2 = 0.5 * h
    dissip = gamma > 0.0
    nh = kind == walls.WALL_PARTICLE_NH
    hard_left = not nh
    freq = kind == walls.FREQUENCY
    do_T = (flags & 1) != 0
    do_com = (flags & 2) != 0
    do_en = (flags & 4) != 0
    do_pke = (flags & 8) != 0
    do_vh = (flags & 16) != 0
    do_wh = (flags & 32) != 0
    do_be = (flags & 64) != 0
    do_prof = (flags & 128) != 0
    do_dis = (flags & 256) != 0
    do_sample = (flags & (1 | 2 | 4 | 8 | 16 | 32 | 128 | 256)) != 0
    vscale = nb / (2.0 * vmax)
    xscale = nb / L
    inv_tau2 = 1.0 / (nh_tau * nh_tau)
    xw = wst[0]
    pw = wst[1]
    zeta = wst[2]
    # contact with the wall particle at the previous step (x(t - h) = x(t) - h v(t - h/2)), so a
    # continuation does not count again a contact begun before it
    touching = nh and (x[0] - h * v[0]) - (xw - h * pw) < RC
    isamp = 0
    for step in range(n_steps):
        if adaptive:
            # a sample (and a new step) at every sample_dt; stop after the last interval
            resync = seg_left == 0
            if resync:
                if isamp >= n_seg_total:
                    wst[0] = xw
                    wst[1] = pw
                    wst[2] = zeta
                    hst[0] = h
                    return OK, step, -1, 0.0
                t_now = isamp * sdt
            else:
                t_now = t_seg + jseg * h
            sample = resync
            in_eq = t_now >= t_eq
        else:
            sample = do_sample and (step % sample_every == 0)
            in_eq = step >= eq_steps
        # ---- pass 1: forces at x(t), dissipation coefficients, Thomas forward sweep
        gmin = np.inf
        imin = -1
        fw0 = 0.0
        if nh:
            r = x[0] - xw
            if not r > rcrit:
                return ERR_GAP, step, -1, r
            if r < RC:
                ir = 1.0 / r
                ir2 = ir * ir
                ir6 = ir2 * ir2 * ir2
                fw0 = 24.0 * ir * ir6 * (2.0 * ir6 - 1.0)
                cnt[3] += 1
                if do_be and in_eq:
                    cnt[9] += 1
                    if not touching:
                        cnt[10] += 1
                touching = True
            else:
                touching = False
        f_left = fw0
        gl = 0.0
        cq_prev = 0.0
        dp_prev = 0.0
        v_prev = 0.0
        v_i = v[0]
        for i in range(N):
            if i < N - 1:
                v_next = v[i + 1]
                r = x[i + 1] - x[i]
                if r < gmin:
                    gmin = r
                    imin = i
                if r < RC:
                    ir = 1.0 / r
                    ir2 = ir * ir
                    ir6 = ir2 * ir2 * ir2
                    F = 24.0 * ir * ir6 * (2.0 * ir6 - 1.0)
                    if dissip:
                        gr = h2 * _g_of(RC - r, gamma, pmode, p)
                        if gr > 0.5 * DAMP_MAX:
                            return ERR_DAMP, step, i, 2.0 * gr
                    else:
                        gr = 0.0
                else:
                    F = 0.0
                    gr = 0.0
            else:
                v_next = 0.0
                F = 0.0
                gr = 0.0
            a = f_left - F
            rhs = v_i * (1.0 - gl - gr) + gl * v_prev + gr * v_next + h * a
            if gl == 0.0:
                inv = 1.0 / (1.0 + gr)
                cq_prev = gr * inv
                dp_prev = rhs * inv
            else:
                inv = 1.0 / (1.0 + gl + gr - gl * cq_prev)
                cq_prev = gr * inv
                dp_prev = (rhs + gl * dp_prev) * inv
            cq[i] = cq_prev
            dp[i] = dp_prev
            f_left = F
            gl = gr
            v_prev = v_i
            v_i = v_next
        if not gmin > rcrit:
            return ERR_GAP, step, imin, gmin
        # ---- pass 2: back substitution, drift, sampling
        x0_old = x[0]
        xN_old = x[N - 1]
        v0_old = v[0]
        vN_old = v[N - 1]
        vn = 0.0
        if not sample:
            for i in range(N - 1, -1, -1):
                vn = dp[i] + cq[i] * vn
                v[i] = vn
                x[i] += h * vn
        else:
            s_v2 = 0.0
            s_x = 0.0
            s_pe = 0.0
            s_dis = 0.0
            x_next_old = 0.0
            vt_next = 0.0
            for i in range(N - 1, -1, -1):
                vn = dp[i] + cq[i] * vn
                vt = 0.5 * (v[i] + vn)
                xi = x[i]
                v2 = vt * vt
                s_v2 += v2
                s_x += xi
                if do_en and i < N - 1:
                    r = x_next_old - xi
                    if r < RC:
                        ir2 = 1.0 / (r * r)
                        ir6 = ir2 * ir2 * ir2
                        s_pe += 4.0 * (ir6 * ir6 - ir6) + 1.0
                if do_dis and dissip and i < N - 1:
                    # the power the implicit friction removes this step: g (v_i - v_j)^2 at v(t)
                    r = x_next_old - xi
                    if r < RC:
                        dv = vt_next - vt
                        s_dis += _g_of(RC - r, gamma, pmode, p) * dv * dv
                vt_next = vt
                if in_eq:
                    if do_pke:
                        pke[i] += 0.5 * v2
                    if do_vh:
                        b = math.floor((vt + vmax) * vscale)
                        if b >= 0 and b < nb:
                            vhist[b] += 1
                        else:
                            cnt[6] += 1
                    if do_prof:
                        b = min(max(math.floor(xi * xscale), 0), nb - 1)
                        prof_n[b] += 1
                        prof_v2[b] += v2
                x_next_old = xi
                v[i] = vn
                if adaptive:
                    dp[i] = vt  # the drift follows once the new step is known
                else:
                    x[i] = xi + h * vn
            if not math.isfinite(s_v2):
                return ERR_NAN, step, -1, s_v2
            out_t[isamp] = t_now if adaptive else step * h
            if do_T:
                out_T[isamp] = s_v2 / N
            if do_com:
                out_com[isamp] = s_x / N
            if do_dis:
                out_dis[isamp] = s_dis
            if do_en:
                ke = 0.5 * s_v2
                out_part[isamp] = ke + s_pe  # the particles alone, without the wall particle
                if nh:
                    pn = (pw * (1.0 - h2 * zeta) + h * (-kt * (xw - x0) - fw0)) / (1.0 + h2 * zeta)
                    pt = 0.5 * (pw + pn)
                    ke += 0.5 * pt * pt
                    s_pe += 0.5 * kt * (xw - x0) * (xw - x0)
                    r = x0_old - xw
                    if r < RC:
                        ir2 = 1.0 / (r * r)
                        ir6 = ir2 * ir2 * ir2
                        s_pe += 4.0 * (ir6 * ir6 - ir6) + 1.0
                out_ke[isamp] = ke
                out_pe[isamp] = s_pe
                out_tot[isamp] = ke + s_pe
            isamp += 1
            cnt[4] += 1
            if in_eq:
                cnt[5] += 1
            if adaptive:
                # new step from T(t): h = min(h_max, h_ref sqrt(T_ref / T)), fitted to the
                # interval [t_k, t_k+1]; leap-frog re-synchronised at t = t_k:
                # v(t + h'/2) = v(t) + (h'/h) [v(t + h/2) - v(t)] (same implicit force)
                T_now = s_v2 / N
                h_t = h_max
                if T_now > 0.0:
                    h_t = min(h_max, h_ref * math.sqrt(T_ref / T_now))
                if isamp < n_seg_total:
                    seg = sdt
                else:
                    seg = t_end - t_now
                n_seg = max(1, int(math.ceil(seg / h_t)))
                h_new = seg / n_seg
                ratio = h_new / h
                for i in range(N):
                    vt = dp[i]
                    vn = vt + ratio * (v[i] - vt)
                    v[i] = vn
                    x[i] += h_new * vn
                v0_old = 2.0 * dp[0] - v[0]
                vN_old = 2.0 * dp[N - 1] - v[N - 1]
                if h_new != h:
                    h = h_new
                    h2 = 0.5 * h
                    rcrit = _r_crit_nb(h)
                out_h[isamp - 1] = h
                seg_left = n_seg
                jseg = 0
                t_seg = t_now
                hst[0] = h
                hst[1] = t_now
        # ---- boundaries
        # left end
        if nh:
            fw = -kt * (xw - x0) - fw0
            pn = (pw * (1.0 - h2 * zeta) + h * fw) / (1.0 + h2 * zeta)
            if sample and do_wh and in_eq:
                pt = 0.5 * (pw + pn)
                b = math.floor((pt + vmax) * vscale)
                if b >= 0 and b < nb:
                    whist[b] += 1
                else:
                    cnt[7] += 1
            if do_be and in_eq:
                dE = fw0 * 0.5 * (v0_old + v[0]) * h
                acc[0] += dE
                acc[1] += abs(dE)
            zeta += h * inv_tau2 * (pn * pn / T_wall - 1.0)
            pw = pn
            xw += h * pn
        elif x[0] < 0.0:
            cnt[0] += 1
            if plain:
                vin = v[0]
                u = walls.outgoing_speed(kind, T_wall, rng, vin)
                x[0] = -x[0]
                v[0] = u
                dE = 0.5 * (u * u - vin * vin)
            else:
                acc_e = (v[0] - v0_old) / h
                vt = 0.5 * (v0_old + v[0])
                tau = _crossing_time(x0_old, vt, acc_e, h)
                vc = vt + acc_e * tau
                u = walls.outgoing_speed(kind, T_wall, rng, vc)
                rest = h - tau
                xn = u * rest + 0.5 * acc_e * rest * rest
                if xn < 0.0:
                    xn = -xn
                x[0] = xn
                v[0] = u + acc_e * (h2 - tau)
                dE = 0.5 * (u * u - vc * vc)
            if kind != walls.REFLECTING and kind != walls.FREQUENCY:
                cnt[2] += 1
            if do_be and in_eq:
                acc[0] += dE
                acc[1] += abs(dE)
                cnt[8] += 1
        if freq and (step + 1) % period == 0:
            vin = v[0]
            u = math.sqrt(T_wall) * rng.standard_normal()
            v[0] = u
            cnt[2] += 1
            if do_be and in_eq:
                dE = 0.5 * (u * u - vin * vin)
                acc[0] += dE
                acc[1] += abs(dE)
        # right end (reflecting)
        if x[N - 1] > L:
            cnt[1] += 1
            if plain:
                x[N - 1] = 2.0 * L - x[N - 1]
                v[N - 1] = -v[N - 1]
            else:
                acc_e = -(v[N - 1] - vN_old) / h
                wt = -0.5 * (vN_old + v[N - 1])
                tau = _crossing_time(L - xN_old, wt, acc_e, h)
                wc = wt + acc_e * tau
                u = -wc
                rest = h - tau
                yn = u * rest + 0.5 * acc_e * rest * rest
                if yn < 0.0:
                    yn = -yn
                x[N - 1] = L - yn
                v[N - 1] = -(u + acc_e * (h2 - tau))
        if hard_left and not x[0] >= 0.0:
            return ERR_BOX, step, 0, x[0]
        if not x[N - 1] <= L:
            return ERR_BOX, step, N - 1, x[N - 1]
        if do_be and in_eq:
            acc[2] += 1.0
            acc[3] += h
        if adaptive:
            seg_left -= 1
            jseg += 1
    wst[0] = xw
    wst[1] = pw
    wst[2] = zeta
    if adaptive:
        hst[0] = h
        if seg_left > 0 or isamp < n_seg_total:
            return ERR_BUDGET, n_steps, -1, t_seg + jseg * h
    return OK, n_steps, -1, 0.0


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
    """WCA accelerations at x (and the wall particle's force on particle 0), vectorised."""
    r = np.diff(x)
    F = np.zeros_like(r)
    m = r < RC
    ir6 = r[m] ** -6.0
    F[m] = 24.0 * ir6 * (2.0 * ir6 - 1.0) / r[m]
    a = np.zeros_like(x)
    a[:-1] -= F
    a[1:] += F
    fw0 = 0.0
    if nh:
        rw = x[0] - xw
        if rw < RC:
            ir6 = rw**-6.0
            fw0 = 24.0 * ir6 * (2.0 * ir6 - 1.0) / rw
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


def simulate(params, observables, rng, *, x_init=None, v_init=None, state=None,
             return_state=False):
    """Run one soft-particle simulation; see the module docstring for the model and scheme.

    params: plain numbers/strings (keys and ranges: `params.SOFT`), observables: names
    from `OBSERVABLES`, rng: numpy Generator (consumed by the compiled loop).
    x_init / v_init (optional arrays of length N) replace the lattice / Maxwell-Boltzmann start
    (tests use them); v_init is taken as v(0). `state` (a dict {"x", "v_half", "wall"} as
    returned under "state" with return_state=True) continues a run exactly where it stopped:
    x(t), v(t - h/2), the wall particle's [x_w, p(t - h/2), zeta] and t (sample times and
    eq_steps count from the segment's start; keep segment lengths multiples of sample_every
    for one sample grid); with the same rng
    (pickled alongside) the continuation is bit-identical to one long run of the same steps.

    Returns {"series": {...}, "counts": {...}, "attrs": {...}}. Samples are taken at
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
    q = resolve_params(params, observables)
    obs = tuple(dict.fromkeys(observables))
    if not isinstance(rng, np.random.Generator):
        raise ConfigError("rng: must be a numpy.random.Generator")
    N = q["N"]
    L = N / q["rho"]
    kind = walls.code(q["thermostat"], walls.SOFT_THERMOSTATS)
    nh = kind == walls.WALL_PARTICLE_NH
    x_tether = -RC

    if state is not None:
        x, v, wst = _check_state(state, N, L, nh, x_tether)
        t_offset = float(state.get("t", 0.0))
        h_start = state.get("h")
    else:
        x, v, wst = _initial_state(q, rng, x_init, v_init, N, L, nh, x_tether)
        t_offset = 0.0
        h_start = None
    return _run(q, obs, rng, x, v, wst, N, L, kind, nh, x_tether, return_state, t_offset,
                h_start)


def _check_state(state, N, L, nh, x_tether):
    try:
        x = np.array(state["x"], dtype=np.float64)
        v = np.array(state["v_half"], dtype=np.float64)
        wst = np.array(state.get("wall", (x_tether, 0.0, 0.0)), dtype=np.float64)
    except (KeyError, TypeError, ValueError) as exc:
        raise ConfigError(f"state: needs arrays x, v_half (and wall): {exc}") from None
    if x.shape != (N,) or v.shape != (N,) or wst.shape != (3,):
        raise ConfigError(f"state: x and v_half must have length N = {N}, wall length 3")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v)) and np.all(np.isfinite(wst))):
        raise ConfigError("state: values must be finite")
    if np.any(np.diff(x) <= 0.0) or x[0] < (-np.inf if nh else 0.0) or x[-1] > L:
        raise ConfigError(f"state: positions must be ordered inside the box [0, {L:.6g}]")
    return x, v, wst


def _initial_state(q, rng, x_init, v_init, N, L, nh, x_tether):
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
    xw = x_tether
    pw0 = math.sqrt(q["T_wall"]) * rng.standard_normal() if nh else 0.0
    if nh and x[0] - xw < RC:
        raise InstabilityError(
            f"particle 0 starts overlapping the wall particle (x0 = {x[0]:.4g} < 0)"
        )
    a0, fw0 = _forces(x, xw, nh)
    v = v0 - 0.5 * h * a0
    pw = pw0 - 0.5 * h * (-q["tether_k"] * (xw - x_tether) - fw0) if nh else 0.0
    wst = np.array([xw, pw, 0.0])
    return x, v, wst


def _n_segments(t_end, sample_dt):
    """Sample times k sample_dt < t_end (k = 0, 1, ...), a relative 1e-9 counting as equal."""
    return max(1, math.ceil(t_end / sample_dt * (1.0 - 1e-9)))


def _run(q, obs, rng, x, v, wst, N, L, kind, nh, x_tether, return_state, t_offset,
         h_start=None):
    h = q["h"]
    adaptive = q["h_mode"] == "adaptive"
    h_kernel = h if (h_start is None or not adaptive) else float(h_start)

    flags = 0
    for name in obs:
        flags |= _FLAG_OF.get(name, 0)  # final_state needs nothing of the kernel
    sample_every = q["sample_every"]
    n_steps = q["n_steps"]
    if adaptive:
        nsamp = _n_segments(q["t_end"], q["sample_dt"])
    else:
        nsamp = -(-n_steps // sample_every)
    nb = q["hist_bins"]
    p = q["dis_exponent"]
    pmode = {0.5: 0, 1.5: 1, 1.0: 2}.get(p, 3)

    def arr(flag, n, dtype=np.float64):
        return np.zeros(n if flags & flag else 0, dtype=dtype)

    has_series = flags & (F_T | F_COM | F_EN | F_DIS)
    out_t = np.zeros(nsamp if has_series else 0)
    out_T = arr(F_T, nsamp)
    out_com = arr(F_COM, nsamp)
    out_ke = arr(F_EN, nsamp)
    out_pe = arr(F_EN, nsamp)
    out_tot = arr(F_EN, nsamp)
    out_part = arr(F_EN, nsamp)
    out_dis = arr(F_DIS, nsamp)
    pke = arr(F_PKE, N)
    vhist = arr(F_VH, nb, np.int64)
    whist = arr(F_WH, nb, np.int64)
    prof_n = arr(F_PROF, nb, np.int64)
    prof_v2 = arr(F_PROF, nb)
    cnt = np.zeros(11, dtype=np.int64)
    acc = np.zeros(4)
    out_h = np.zeros(nsamp if adaptive else 0)
    hst = np.array([h_kernel, 0.0])
    ip = np.array(
        [n_steps, sample_every, q["eq_steps"], kind, q["period_steps"], nb, flags,
         q["wall_reflection"] == "plain", pmode, adaptive, nsamp if adaptive else 0],
        dtype=np.int64,
    )
    fp = np.array(
        [h_kernel, q["gamma"], p, q["T_wall"], L, r_crit(h_kernel), q["nh_tau"], q["tether_k"],
         x_tether, q["hist_vmax"], q["h_max"], h, q["T0"], q["sample_dt"], q["t_end"],
         q["t_eq"]],
        dtype=np.float64,
    )
    cq = np.empty(N)
    dp = np.empty(N)
    if not has_series:
        out_t = np.zeros(max(nsamp, 1))  # the kernel writes sample times whenever it samples
    t_start = time.perf_counter()
    status, step, index, value = _kernel(
        x, v, wst, rng, ip, fp, cq, dp, out_t, out_T, out_com, out_ke, out_pe, out_tot,
        out_part, out_dis, pke, vhist, whist, prof_n, prof_v2, cnt, acc, out_h, hst,
    )
    wall_time = time.perf_counter() - t_start
    if status != OK:
        T_last = float(np.mean(v * v)) if np.all(np.isfinite(v)) else float("nan")
        if adaptive:
            _raise(status, step, index, value, float(hst[0]), T_last, t=float(hst[1]))
        _raise(status, step, index, value, h, T_last)
    steps_taken = int(step)

    ns = int(cnt[4])
    ns_eq = int(cnt[5])
    series = {}
    if has_series:
        series["t"] = out_t[:ns] + t_offset
    if adaptive and has_series:
        series["h"] = out_h
    if flags & F_T:
        series["T"] = out_T
    if flags & F_COM:
        series["com"] = out_com
    if flags & F_DIS:
        series["dissipation"] = out_dis
    if flags & F_EN:
        series["kinetic"] = out_ke
        series["potential"] = out_pe
        series["total"] = out_tot
        series["particle_energy"] = out_part
    if flags & F_PKE:
        series["particle_ke"] = pke / max(ns_eq, 1)
    edges = np.linspace(-q["hist_vmax"], q["hist_vmax"], nb + 1)
    if flags & F_VH:
        series["speed_hist"] = vhist
        series["speed_hist_edges"] = edges
    if flags & F_WH:
        series["wall_v_hist"] = whist
        series["wall_v_hist_edges"] = edges
    if flags & F_PROF:
        series["profile_x"] = (np.arange(nb) + 0.5) / nb
        series["profile_counts"] = prof_n
        series["profile_density"] = prof_n * nb / (N * max(ns_eq, 1))
        series["profile_T"] = np.divide(
            prof_v2, prof_n, out=np.zeros(nb), where=prof_n > 0
        )
    counts = {
        "n_steps": steps_taken,
        "n_samples": ns,
        "n_samples_eq": ns_eq,
        "wall_hits_left": int(cnt[0]),
        "wall_hits_right": int(cnt[1]),
        "thermostat_events": int(cnt[2]),
        "wall_particle_contact_steps": int(cnt[3]),
    }
    if flags & F_VH:
        counts["speed_hist_overflow"] = int(cnt[6])
    if flags & F_WH:
        counts["wall_v_hist_overflow"] = int(cnt[7])
    if flags & F_BE:
        # the same steps as the boundary energy (after eq_steps), unlike the counts above
        counts["boundary_steps"] = int(acc[2])
        counts["boundary_wall_hits"] = int(cnt[8])
        counts["boundary_contact_steps"] = int(cnt[9])
        counts["boundary_contacts"] = int(cnt[10])
    attrs = {
        "engine": "soft",
        "L": L,
        "x_left": 0.0,
        "x_right": L,
        "x_tether": x_tether if nh else 0.0,
        "h": h,
        "gamma": q["gamma"],
        "dis_exponent": p,
        "thermostat": q["thermostat"],
        "T_wall": q["T_wall"],
        "wall_reflection": q["wall_reflection"],
        "r_crit": float(fp[5]),
        "wall_time_s": wall_time,
        "ns_per_particle_step": wall_time * 1e9 / (steps_taken * N),
        "sim_time": q["t_end"] if adaptive else steps_taken * h,  # as rigid's
    }
    if adaptive:
        attrs.update({
            "h_mode": "adaptive",
            "h_max": q["h_max"],
            "h_final": float(hst[0]),
            "h_min_used": float(out_h.min()),
            "h_max_used": float(out_h.max()),
            "t_end": q["t_end"],
        })
    if nh:
        attrs["zeta_final"] = float(wst[2])
    if flags & F_BE:
        n_be = max(acc[2], 1.0)
        attrs["boundary_energy_per_step"] = float(acc[0] / n_be)
        attrs["boundary_energy_abs_per_step"] = float(acc[1] / n_be)
        attrs["boundary_energy_total"] = float(acc[0])
        attrs["boundary_energy_abs_total"] = float(acc[1])
        attrs["boundary_time"] = float(acc[3])
        if adaptive:
            t_be = max(acc[3], 1e-300)
            attrs["boundary_energy_per_time"] = float(acc[0] / t_be)
            attrs["boundary_energy_abs_per_time"] = float(acc[1] / t_be)
    for key, val in attrs.items():
        if isinstance(val, float) and not math.isfinite(val):
            raise InstabilityError(f"{key} is not finite; try h <= {suggest_h(h)}")
    for key, val in series.items():
        if val.dtype.kind == "f" and not np.all(np.isfinite(val)):
            raise InstabilityError(f"series {key} is not finite; try h <= {suggest_h(h)}")
    if "final_state" in obs:
        series["x_final"] = x.copy()
        series["v_final"] = v.copy()  # the leap-frog's v(t_end - h/2)
    out = {"series": series, "counts": counts, "attrs": attrs, "params": q}
    if return_state:
        if adaptive:
            out["state"] = {"x": x, "v_half": v, "wall": wst, "t": t_offset + q["t_end"],
                            "h": float(hst[0])}
        else:
            out["state"] = {"x": x, "v_half": v, "wall": wst, "t": t_offset + n_steps * h}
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
