"""Gathering run files for an aggregation step: replicas grouped by case."""

import numpy as np

from .store import read_run


def runs_by_case(paths):
    """{case: [(series, attrs, params), ...]} in the order of `paths`."""
    runs = {}
    for path in paths:
        series, attrs, params = read_run(path)
        runs.setdefault(attrs["case"], []).append((series, attrs, params))
    return runs


def cooling_curves(reps):
    """[(t, T), ...] of a case's replicas, without t = 0 (log-log fits)."""
    out = []
    for series, _, _ in reps:
        keep = series["t"] > 0
        out.append((series["t"][keep], series["T"][keep]))
    return out


def mean_curve(curves):
    """(t, replica-mean T) of curves sampled on one common grid (same parameters)."""
    return curves[0][0], np.mean([T for _, T in curves], axis=0)


def wall_seconds(reps):
    """Total wall time of a case's replicas (engine call, from the run files)."""
    return float(sum(attrs["wall_s"] for _, attrs, _ in reps))
