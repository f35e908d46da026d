"""What a run will cost, known before it starts: work (events or steps) and memory.

Used to log the work ahead and to refuse, before any work, a run this machine cannot
hold in memory or would not finish in days (the CLI's guard; `--force` passes the
second).
"""

import math
import os

from ..errors import ConfigError

BYTES_PER_PARTICLE = 128  # rigid: x, v, local times, tournament tree (<= 4N slots); soft alike
BYTES_PER_SAMPLE = 8 * 6  # t, T, com, energies ...
MAX_WORK = 1e12  # collisions or particle-steps: hours to days on one core (1e7-1e8 per s)


def haff_rate(rho, e, T0):
    """C of the homogeneous-cooling law T = T0 / (1 + C t)^2 (1D point particles):
    dT/dt = -8 rho e (1 - e) T^(3/2) / sqrt(pi), so C = 4 rho e (1 - e) sqrt(T0 / pi)."""
    return 4.0 * rho * e * (1.0 - e) * math.sqrt(T0 / math.pi)


def work_estimate(engine, params):
    """(amount, unit, particle_units) of a run's work from its completed parameters.

    soft: steps (adaptive h: at most t_end / h, the step only grows as the gas cools);
    particle_units = steps x N. rigid: collisions of an ideal gas at the larger of T0 and
    T_wall, N^2 sqrt(T / pi) t_end / L (mean relative speed 2 sqrt(T / pi); an upper
    bound when a thermostatted gas cools); particle_units = collisions. Between reflecting
    walls an inelastic gas cools by Haff's law, sqrt(T) = sqrt(T0) / (1 + C t) with C the
    Haff rate (`haff_rate`), so t_end counts as ln(1 + C t_end) / C.
    """
    if engine == "soft":
        if params.get("h_mode") == "adaptive":
            steps = params["t_end"] / params["h"]
            return steps, "steps at most (adaptive h)", steps * params["N"]
        return params["n_steps"], "steps", params["n_steps"] * params["N"]
    T = max(params["T0"], params["T_wall"])
    t = params["t_end"]
    if params.get("thermostat") == "reflecting" and params["e"] > 0:
        haff = haff_rate(params["N"] / params["L"], params["e"], params["T0"])
        if haff > 0:
            T, t = params["T0"], math.log1p(haff * t) / haff
    collisions = params["N"] ** 2 * math.sqrt(T / math.pi) * t / params["L"]
    return collisions, "collisions (about)", collisions


def samples(engine, params):
    """Number of samples a run records (upper bound)."""
    if engine == "soft":
        if params.get("h_mode") == "adaptive":
            return params["t_end"] / params["sample_dt"] + 1
        return params["n_steps"] / params["sample_every"] + 1
    if params.get("sample_grid") == "log":
        return math.log10(params["t_end"] / params["sample_dt"]) * params["samples_per_decade"] + 2
    return params["t_end"] / params["sample_dt"] + 1


def memory_bytes(engine, params):
    """Memory the engine's arrays take (estimate)."""
    return BYTES_PER_PARTICLE * params["N"] + BYTES_PER_SAMPLE * samples(engine, params)


def physical_memory():
    """Bytes of RAM of this machine (inf where unknown)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return math.inf


def check_cost(engine, params, force=False):
    """ConfigError naming N (or the run length) if the run cannot fit in memory, or, unless
    `force`, would take more than MAX_WORK collisions or particle-steps."""
    need, have = memory_bytes(engine, params), physical_memory()
    if need > 0.5 * have:
        n_samples = samples(engine, params)
        if BYTES_PER_SAMPLE * n_samples > BYTES_PER_PARTICLE * params["N"]:
            # the samples, not the particles, fill the memory: name the sampling keys
            keys = ("n_steps / sample_every" if engine == "soft"
                    and params.get("h_mode") != "adaptive" else "t_end / sample_dt")
            s_max = int(0.5 * have / BYTES_PER_SAMPLE)
            raise ConfigError(
                f"{keys}: about {n_samples:.3g} samples need {need / 1e9:.3g} GB of memory "
                f"({BYTES_PER_SAMPLE} B per sample), this machine has {have / 1e9:.3g} GB; "
                f"allowed here: fewer than about {s_max:.2g} samples (a shorter run or a "
                "longer sampling interval)")
        n_max = int(0.5 * have / BYTES_PER_PARTICLE)
        raise ConfigError(
            f"N = {params['N']}: the run needs about {need / 1e9:.3g} GB of memory "
            f"({BYTES_PER_PARTICLE} B per particle plus the samples), this machine has "
            f"{have / 1e9:.3g} GB; allowed here: N below about {n_max:.2g} and fewer samples")
    amount, unit, work = work_estimate(engine, params)
    if work > MAX_WORK and not force:
        length = "n_steps" if engine == "soft" and "n_steps" in unit else "t_end"
        raise ConfigError(
            f"N = {params['N']}, {length}: about {amount:.3g} {unit}, {work:.3g} particle "
            f"updates in all (more than {MAX_WORK:.0e}: hours to days on one core); make N "
            "or the run shorter, or pass --force")
    return amount, unit
