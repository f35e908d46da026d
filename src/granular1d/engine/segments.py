"""Long runs in checkpointed segments: an interrupted run, rerun, resumes where it stopped
and ends bit-identical to a run never interrupted.

Scheme. A run of n_steps (or t_end) is cut into `n` equal segments, each one call of an
engine that continues from a state, `simulate(params, observables, rng, state=...,
return_state=True)` (soft.simulate; `split` gives the segment's parameters). After
segment k the checkpoint directory (`checkpoint_dir(out)`, beside the run file) receives
`segment_<k>.pkl`, that segment's recordings, and then `progress.pkl`: the engine state
after segment k, the rng's bit_generator state and k + 1. Each file is written under a
temporary name and renamed, so a kill at any moment leaves the last complete checkpoint.
A rerun with the same fingerprint (parameters, observables, n, the rng's starting state,
the engine package's source) loads them and goes on with the same state and random stream;
any other fingerprint, or a checkpoint file that cannot be read back (truncated, say),
discards the directory and starts afresh, saying which file. The caller writes the run
file (atomically) only from the complete result and then removes the directory.

Combined result. Time series (`TIME_SERIES`: the datasets of the observables
`granular1d.engine.observe` samples as time series, and their grid t, h; sampled on one grid
across segments when the segment length is a multiple of the sampling interval) are
concatenated; the final state (`FINAL_STATE`: the datasets of the observables it samples
at the end of the run) is the last segment's; every other series is kept per segment as
"segment_<name>" with shape (n, ...), since averages over a chosen part of the run (a
steady window) are sums over its segments. Counts are summed and also kept per segment as
series "segment_count_<name>"; the attributes that change from segment to segment
(`PER_SEGMENT_ATTRS`: the registry's run attributes) as "segment_<name>" (the last
segment's attributes are the run's, except those in `RUN_ATTRS_OF_SEGMENTS`, combined over
all segments: wall time and simulated time summed, the range of adaptive step sizes, the
first step's r_crit; timings per segment go to the attributes, so the series are the same
on every rerun); "segment_t_start" and "segment_t_end" hold each segment's time span.
"""

import hashlib
import inspect
import json
import pickle
import shutil
import time
from pathlib import Path

import numpy as np

from .codehash import code_hash
from ..errors import ConfigError, RunFileError
# from the registry: series sampled in time (concatenated across segments), the state at
# the run's end (the last segment's), the attributes kept per segment
from .observe import FINAL_STATE, PER_SEGMENT_ATTRS, TIME_SERIES
from .store import atomic_write

# Attributes that time the run, not the physics: per segment in attrs, not in the series.
TIMINGS = ("wall_time_s", "ns_per_particle_step")
# The run attributes that are the whole run's, combined from the segments' values (the rest
# are the last segment's): totals, the step sizes' range, the first step's smallest
# tolerated gap.
RUN_ATTRS_OF_SEGMENTS = {"wall_time_s": sum, "sim_time": sum, "h_min_used": min,
                         "h_max_used": max, "r_crit": lambda values: values[0]}
FORMAT = 1  # checkpoint layout version, part of the fingerprint


def split(params, n):
    """The parameters of one of `n` equal segments of a run with `params`.

    t_end is divided when given (h_mode adaptive: an n_steps budget then applies to each
    segment), else n_steps, which must split into multiples of sample_every so the sample
    grid runs on across segments. Averaging windows (eq_steps, t_eq) are chosen after the
    run from its segments, so they are not allowed with n > 1.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ConfigError(f"segments = {n!r}: must be an integer in [1, inf)")
    if n == 1:
        return dict(params)
    for key in ("eq_steps", "t_eq"):
        if params.get(key, 0):
            raise ConfigError(f"{key}: not allowed with segments = {n} > 1 (the averaging "
                              "window is chosen from the segments afterwards); set it to 0")
    out = dict(params)
    if params.get("t_end"):
        out["t_end"] = params["t_end"] / n
        if params.get("sample_dt") and not _is_multiple(out["t_end"], params["sample_dt"]):
            raise ConfigError(f"segments = {n}: t_end / segments = {out['t_end']:.10g} must be "
                              f"a multiple of sample_dt = {params['sample_dt']}")
        return out
    if "n_steps" not in params:
        raise ConfigError(f"segments = {n}: needs n_steps or t_end to split")
    steps, every = params["n_steps"], params.get("sample_every", 1)
    if steps % n or (steps // n) % every:
        raise ConfigError(f"segments = {n}: n_steps = {steps} must split into segments that "
                          f"are multiples of sample_every = {every}; allowed: n_steps a "
                          f"multiple of segments x sample_every = {n * every}")
    out["n_steps"] = steps // n
    return out


def _is_multiple(value, unit):
    k = round(value / unit)
    return k >= 1 and abs(k * unit - value) <= 1e-9 * value


def checkpoint_dir(out):
    """Where the checkpoints of the run written to `out` live."""
    out = Path(out)
    return out.with_name(out.name + ".segments")


def fingerprint(params, observables, n, rng, simulate=None):
    """Hash of what a checkpoint belongs to: parameters, observables, n, the rng's start
    and the engine's code (codehash: its module and every package module it imports,
    docstrings and comments aside), so edited physics never continues old segments."""
    source = ""
    if simulate is not None:
        source = code_hash([inspect.unwrap(simulate).__module__])
    text = json.dumps({"format": FORMAT, "params": params, "observables": list(observables),
                       "segments": n, "rng": rng.bit_generator.state, "engine": source},
                      sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def _write_atomic(path, obj):
    try:
        with atomic_write(path) as tmp, open(tmp, "wb") as f:
            pickle.dump(obj, f, protocol=pickle.HIGHEST_PROTOCOL)
    except OSError as err:  # disk full: the checkpoints before this one stay valid
        raise RunFileError(f"{path}: cannot write the checkpoint ({err.strerror or err}); "
                           "free space, then rerun: the run resumes") from None


class DamagedCheckpoint(RunFileError):
    """A checkpoint file that cannot be read back (truncated, overwritten, missing)."""


def _unpickle(path):
    """The object in a checkpoint file; DamagedCheckpoint naming the file otherwise."""
    try:
        with path.open("rb") as f:
            return pickle.load(f)
    except (OSError, EOFError, pickle.UnpicklingError, AttributeError, ImportError,
            IndexError, TypeError, ValueError) as err:
        raise DamagedCheckpoint(f"{path}: cannot read ({type(err).__name__}: {err})") from None


def _load(directory, key, log):
    """(done, state, rng_state, results) of a matching checkpoint, or None. A damaged file
    (written atomically, so damaged after the fact) voids the directory: the run starts
    afresh rather than continue from a state it cannot trust."""
    progress = directory / "progress.pkl"
    if not progress.exists():
        return None
    try:
        saved = _unpickle(progress)
        if not isinstance(saved, dict) or saved.get("fingerprint") != key:
            log(f"segments: checkpoint {directory} belongs to another run; starting afresh")
            return None
        results = [_unpickle(directory / f"segment_{k}.pkl") for k in range(saved["done"])]
    except DamagedCheckpoint as err:
        log(f"segments: damaged checkpoint {err}; discarding {directory} and starting afresh")
        return None
    return saved["done"], saved["state"], saved["rng_state"], results


def run(simulate, params, observables, rng, n, directory, log=print):
    """Run `params` (the whole run) as `n` checkpointed segments in `directory`; see the
    module docstring. Returns the combined result {"series", "counts", "attrs", "params"}.
    `rng` is advanced exactly as one uninterrupted run would advance it."""
    seg_params = split(params, n)
    directory = Path(directory)
    key = fingerprint(params, observables, n, rng, simulate)
    loaded = _load(directory, key, log)
    if loaded is None:
        shutil.rmtree(directory, ignore_errors=True)
        done, state, results = 0, None, []
    else:
        done, state, rng_state, results = loaded
        rng.bit_generator.state = rng_state
        log(f"segments: resuming after segment {done}/{n} from {directory}")
    directory.mkdir(parents=True, exist_ok=True)
    start, steps_run = time.perf_counter(), 0
    for k in range(done, n):
        t_start = 0.0 if state is None else float(state.t)
        res = simulate(seg_params, observables, rng, state=state, return_state=True)
        state = res.pop("state")
        res["t_span"] = (t_start, float(state.t))
        _write_atomic(directory / f"segment_{k}.pkl", res)
        _write_atomic(directory / "progress.pkl", {"fingerprint": key, "done": k + 1,
                                                  "state": state,
                                                  "rng_state": rng.bit_generator.state})
        results.append(res)
        steps_run += res["counts"].get("n_steps", 0)
        elapsed = time.perf_counter() - start
        rate = steps_run / elapsed if elapsed > 0 else float("nan")
        eta = elapsed / (k + 1 - done) * (n - k - 1)
        log(f"segment {k + 1}/{n} ({(k + 1) / n:.0%}) t = {state.t:.6g}: "
            f"{rate:.3g} steps/s, ETA {eta:.0f} s")
    return combine(results, params, n)


def snapshot(directory):
    """The combined result of the segments a (running or interrupted) run has finished, to
    look at before it ends: the same as the first k segments of the whole run would give.
    None when no segment is finished."""
    directory = Path(directory)
    progress = directory / "progress.pkl"
    if not progress.exists():
        return None
    done = _unpickle(progress)["done"]
    results = [_unpickle(directory / f"segment_{k}.pkl") for k in range(done)]
    return combine(results, {}, done)


def combine(results, params, n):
    """One result from the segments' results (module docstring, "Combined result")."""
    series = {}
    for name in results[0]["series"]:
        parts = [np.asarray(r["series"][name]) for r in results]
        if name in TIME_SERIES:
            series[name] = np.concatenate(parts)
        elif name in FINAL_STATE:
            series[name] = parts[-1]
        else:
            series[f"segment_{name}"] = np.stack(parts)
    counts = {}
    for name in results[0]["counts"]:
        values = np.array([r["counts"][name] for r in results])
        counts[name] = int(values.sum())
        series[f"segment_count_{name}"] = values
    attrs = dict(results[-1]["attrs"])
    for name, value in results[0]["attrs"].items():
        if name in TIMINGS:
            attrs[f"segment_{name}"] = [r["attrs"][name] for r in results]
        elif name in PER_SEGMENT_ATTRS:
            series[f"segment_{name}"] = np.array([r["attrs"][name] for r in results])
    for name, whole in RUN_ATTRS_OF_SEGMENTS.items():
        if name in attrs:
            attrs[name] = float(whole([r["attrs"][name] for r in results]))
    series["segment_t_start"] = np.array([r["t_span"][0] for r in results])
    series["segment_t_end"] = np.array([r["t_span"][1] for r in results])
    attrs["segments"] = n
    # the engine resolved one segment's parameters: give back the whole run's length
    resolved = dict(results[0]["params"])
    if params.get("t_end"):
        resolved["t_end"] = params["t_end"]
        if resolved.get("h_mode", "fixed") == "fixed" and "n_steps" in resolved:
            resolved["n_steps"] = resolved["n_steps"] * n
    elif "n_steps" in params:
        resolved["n_steps"] = params["n_steps"]
    return {"series": series, "counts": counts, "attrs": attrs, "params": resolved}
