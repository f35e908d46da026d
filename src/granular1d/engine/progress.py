"""What a long run tells its log: parameters and start time, progress lines, a summary.

Every line is flushed at once, so `tail -f` on a job's log shows it as it happens.
The engines' compiled loops run to the end in one call; progress lines come from runs
split into segments (`Progress.update` after each), the start and summary from every run.
"""

import json
import math
import sys
import time
from datetime import datetime, timezone

from .cost import work_estimate


def _now():
    return datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")


def say(text, stream=None):
    stream = stream or sys.stderr
    print(text, file=stream, flush=True)


def start(engine, params, observables, stream=None, **ident):
    """Log the run's identity, its completed parameters (runner.check_params) and the work
    ahead; return the start time."""
    who = " ".join(f"{k}={v}" for k, v in ident.items())
    say(f"[{_now()}] start {engine} run {who}", stream)
    say(f"  parameters: {json.dumps(params, sort_keys=True, default=str)}", stream)
    say(f"  observables: {', '.join(observables)}", stream)
    amount, unit, _ = work_estimate(engine, params)
    say(f"  work: {amount:.3g} {unit} of N = {params['N']} particles", stream)
    return time.perf_counter()


def summary(result, started, stream=None):
    """Log how the run ended: wall time since `started` (start's return), the engine loop's
    rate, event counts and headline attributes."""
    wall_s = time.perf_counter() - started
    counts, attrs = result["counts"], result["attrs"]
    key, unit = ("n_steps", "steps") if "n_steps" in counts else ("collisions", "collisions")
    loop_s = attrs.get("loop_wall_s", attrs.get("wall_time_s", wall_s))
    rate = f", {counts.get(key, 0) / loop_s:.3g} {unit}/s in the engine loop" if loop_s else ""
    say(f"[{_now()}] done in {wall_s:.3g} s{rate}", stream)
    say(f"  counts: {json.dumps(counts)}", stream)
    flat = {k: v for k, v in attrs.items() if not isinstance(v, (list, dict))}
    say(f"  attrs: {json.dumps(flat, default=str)}", stream)


class Progress:
    """Flushed progress lines (fraction done, rate, ETA) for a run done in segments, at
    most one every `every_s` seconds or `every_frac` of the work, whichever comes first."""

    def __init__(self, total, unit="steps", stream=None, every_s=10.0, every_frac=0.1,
                 clock=time.perf_counter):
        self.total, self.unit, self.stream = float(total), unit, stream
        self.every_s, self.every_frac, self.clock = every_s, every_frac, clock
        self.t0 = self.t_last = clock()
        self.frac_last = 0.0

    def update(self, done):
        """Report `done` units of work finished, if a line is due; return the line or None."""
        now = self.clock()
        frac = min(done / self.total, 1.0) if self.total > 0 else 1.0
        due = now - self.t_last >= self.every_s or frac - self.frac_last >= self.every_frac
        if not due or frac <= self.frac_last:
            return None
        elapsed = now - self.t0
        rate = done / elapsed if elapsed > 0 else math.inf
        eta = (self.total - done) / rate if rate > 0 else math.inf
        line = (f"[{_now()}] {100 * frac:5.1f} % done, {done:.4g} / {self.total:.4g} "
                f"{self.unit}, {rate:.3g} {self.unit}/s, ETA {eta:.0f} s")
        say(line, self.stream)
        self.t_last, self.frac_last = now, frac
        return line
