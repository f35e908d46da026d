"""Shape of a sample's distribution: one mode or two (the velocity distributions of
cooling, against McNamara & Young's bimodal rigid gas)."""

import math

import numpy as np


def two_mode_dip(x, bin_width=0.4, span=4.0):
    """How far a sample's histogram dips between a mode left and a mode right of its mean.

    Rule: bins of `bin_width` (in units of the sample's std, over +-`span`); the highest
    bin on each side of the mean is a candidate mode, the lowest bin between them the dip.
    dip_depth = 1 - dip / (the lower mode), dip_z = (lower mode - dip) / sqrt(lower mode +
    dip) (Poisson counts). Two modes give a deep, significant dip; a flat top (a uniform
    sample: Sarle's coefficient 0.555, past 5/9 with noise) or one mode gives none.
    Returns dict(dip_depth, dip_z); depth 0 when no bin lies between the candidates.
    """
    x = np.asarray(x, dtype=float)
    s = (x - x.mean()) / x.std()
    edges = np.arange(-span, span + bin_width / 2, bin_width)
    counts, _ = np.histogram(s, bins=edges)
    centre = 0.5 * (edges[1:] + edges[:-1])
    left = int(np.argmax(np.where(centre < 0, counts, -1)))
    right = int(np.argmax(np.where(centre > 0, counts, -1)))
    if right - left < 2:
        return {"dip_depth": 0.0, "dip_z": 0.0}
    dip = counts[left + 1:right].min()
    mode = min(counts[left], counts[right])
    depth = max(0.0, 1.0 - dip / mode) if mode > 0 else 0.0
    z = (mode - dip) / math.sqrt(mode + dip) if mode + dip > 0 else 0.0
    return {"dip_depth": float(depth), "dip_z": float(max(z, 0.0))}


def lab_frame(v):
    """A snapshot's velocities over their rms, v / sqrt(<v^2>): the bulk motion kept."""
    v = np.asarray(v, dtype=float)
    return v / np.sqrt(np.mean(v * v))


def rest_frame(v):
    """A snapshot's peculiar velocities over their spread, (v - <v>) / std(v): the gas's
    own frame, its bulk motion (a centre of mass sloshing between the walls) removed."""
    v = np.asarray(v, dtype=float)
    w = v - v.mean()
    return w / w.std()


def pooled_dip(snapshots, frame, **kw):
    """two_mode_dip of several snapshots (replicas, times) pooled, each scaled by `frame`
    (lab_frame or rest_frame), the pool's mean removed.

    Why both: snapshots whose gas moves as a whole at different bulk velocities are shifted
    copies of one shape; pooled in the lab frame their mixture can show two modes that no
    single gas has. In each snapshot's rest frame the shift is gone."""
    pool = np.concatenate([frame(v) for v in snapshots])
    return two_mode_dip(pool - pool.mean(), **kw)
