"""Shape of a velocity distribution: one mode or two, and how near the Maxwellian (the
velocity distributions of cooling, against McNamara & Young's bimodal rigid gas; the wall
particle's velocities against the Maxwellian at T_wall).

``velocity_shape``: v / sqrt(<v^2>) of every particle at the last time (each replica by its
own <v^2>, ``lab_frame``), pooled over replicas and centred; its excess kurtosis and Sarle's
bimodality coefficient BC = (skew^2 + 1) / (excess kurtosis + 3 (n - 1)^2 / ((n - 2)(n - 3))) (> 5/9
suggests two modes; 1/3 for a Gaussian, 1 for two points). BC passes 5/9 for a flat top too
(a uniform sample: 0.555), so the dip between a mode either side of the mean
(``two_mode_dip``) is the test of two modes: of the lab pool, of the pool in each replica's
own frame (``rest_frame``, ``pooled_dip``) and of each replica alone.
``maxwellian_check``: a velocity histogram as a density with Poisson errors, its <v^2> and
<v^4> / <v^2>^2 (3 for a Maxwellian), and chi^2 per bin against the Maxwellian's expected
counts (each bin's expected count at least 1 in the denominator).
"""

import math

import numpy as np
from scipy import stats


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
def bimodality_coefficient(x):
    """Sarle's bimodality coefficient of a sample (module docstring)."""
    skew, kurt = stats.skew(x), stats.kurtosis(x)
    n = x.size
    return (skew**2 + 1) / (kurt + 3 * (n - 1) ** 2 / ((n - 2) * (n - 3)))


def velocity_shape(stored):
    """(row, lab, own) of one case from each replica's stored velocities [(t, v), ...]
    (``collect.velocity_snapshots``; the last is the final state): lab, the final
    velocities in the lab frame pooled and centred, own, each in its own frame, and the
    row: n_values, excess_kurtosis, bimodality_coefficient, bimodal (BC > 5/9), dip_depth
    and dip_z of the lab pool, T_final_mean (the replica mean of <v^2>), the own-frame
    pool's dip (dip_depth_rest, dip_z_rest), the smallest and largest dip of a replica
    alone, bulk_u_rms (the rms over replicas of <v> / sqrt(<v^2>)), t_first, t_final and
    the own-frame dip at the earliest stored state (dip_depth_first, dip_z_first)."""
    snaps = [vs[-1][1] for vs in stored]
    lab = np.concatenate([lab_frame(v) for v in snaps])
    lab -= lab.mean()
    own = np.concatenate([rest_frame(v) for v in snaps])
    bc = bimodality_coefficient(lab)
    rest = pooled_dip(snaps, rest_frame)
    alone = sorted((two_mode_dip(v) for v in snaps), key=lambda d: d["dip_depth"])
    first = pooled_dip([vs[0][1] for vs in stored], rest_frame)
    row = {"n_values": lab.size, "excess_kurtosis": stats.kurtosis(lab),
           "bimodality_coefficient": bc, "bimodal": bool(bc > 5 / 9), **two_mode_dip(lab),
           "T_final_mean": float(np.mean([np.mean(v ** 2) for v in snaps])),
           "dip_depth_rest": rest["dip_depth"], "dip_z_rest": rest["dip_z"],
           "replica_dip_min": alone[0]["dip_depth"], "replica_dip_min_z": alone[0]["dip_z"],
           "replica_dip_max": alone[-1]["dip_depth"], "replica_dip_max_z": alone[-1]["dip_z"],
           "bulk_u_rms": float(np.sqrt(np.mean([np.mean(v) ** 2 / np.mean(v * v)
                                                for v in snaps]))),
           "t_first": float(stored[0][0][0]), "t_final": float(stored[0][-1][0]),
           "dip_depth_first": first["dip_depth"], "dip_z_first": first["dip_z"]}
    return row, lab, own


def maxwellian_check(counts, edges, T):
    """A velocity histogram (`counts` on `edges`) against the Maxwellian at temperature T
    (module docstring): dict of centres, density, density_err, v2, kurtosis, chi2_per_bin."""
    counts = np.asarray(counts, dtype=float)
    edges = np.asarray(edges)
    centres, width = 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)
    total = counts.sum()
    v2 = np.sum(counts * centres**2) / total
    expected = total * np.diff(stats.norm(scale=np.sqrt(T)).cdf(edges))
    return {"centres": centres, "density": counts / (total * width),
            "density_err": np.sqrt(counts) / (total * width), "v2": v2,
            "kurtosis": np.sum(counts * centres**4) / total / v2**2,
            "chi2_per_bin": float(np.sum((counts - expected) ** 2 / np.maximum(expected, 1.0))
                                  / counts.size)}
