"""Shapes of velocity distributions (granular1d.stats.modes) on samples with known answers:
the tables velocity_dist.csv and wall_particle.csv are made of these numbers."""
import numpy as np
import pytest
from scipy import stats

from granular1d.stats.modes import bimodality_coefficient, maxwellian_check, velocity_shape


def sarle_limit(excess_kurtosis, n):
    """Sarle's coefficient of a symmetric sample (skew 0) of size n."""
    return 1.0 / (excess_kurtosis + 3 * (n - 1) ** 2 / ((n - 2) * (n - 3)))


def test_bimodality_coefficient_of_two_points_and_of_a_uniform_grid():
    n = 1000
    two_points = np.repeat([-1.0, 1.0], n // 2)  # skew 0, excess kurtosis -2 exactly
    assert bimodality_coefficient(two_points) == pytest.approx(sarle_limit(-2.0, n), rel=1e-12)
    assert bimodality_coefficient(two_points) > 0.99
    grid = np.linspace(-1, 1, 20001)  # a flat top: excess kurtosis -1.2, BC 1 / 1.8 = 0.556
    assert bimodality_coefficient(grid) == pytest.approx(1 / 1.8, abs=1e-3)


def test_velocity_shape_scales_each_replica_by_its_own_temperature(rng):
    """Two replicas of one Gaussian sample at T = 1 and T = 4: the same shape after scaling,
    one mode, Sarle's coefficient near the Gaussian 1/3, T_final_mean = (1 + 4) / 2 x <w^2>."""
    w = rng.standard_normal(20000)
    row, scaled, own = velocity_shape([[(1.0, w)], [(1.0, 2.0 * w)]])
    assert row["n_values"] == scaled.size == 40000
    half = w / np.sqrt(np.mean(w**2))
    np.testing.assert_allclose(scaled, np.concatenate([half, half]) - half.mean(), atol=1e-12)
    assert row["T_final_mean"] == pytest.approx(2.5 * np.mean(w**2), rel=1e-12)
    assert row["excess_kurtosis"] == pytest.approx(stats.kurtosis(half), abs=1e-9)
    assert abs(row["bimodality_coefficient"] - 1 / 3) < 0.01 and not row["bimodal"]
    assert row["dip_depth"] == 0.0 == row["dip_depth_rest"] == row["replica_dip_max"]
    assert (row["t_first"], row["t_final"]) == (1.0, 1.0)
    assert row["bulk_u_rms"] == pytest.approx(abs(w.mean()) / np.sqrt(np.mean(w**2)))
    np.testing.assert_allclose(own, np.concatenate([(w - w.mean()) / w.std()] * 2), atol=1e-12)


def test_velocity_shape_finds_two_modes(rng):
    v = np.concatenate([rng.normal(-1, 0.3, 5000), rng.normal(1, 0.3, 5000)])
    row, _, _ = velocity_shape([[(0.5, v[::-1]), (1.0, v)]])
    assert row["bimodal"] and row["dip_depth"] > 0.9 and row["dip_z"] > 20
    assert row["dip_depth_first"] == row["dip_depth_rest"] and row["t_first"] == 0.5


def test_maxwellian_check_of_the_exact_expected_counts():
    """Counts equal to the Maxwellian's expected ones on fine bins over +-8 sigma: chi^2
    zero, <v^2> = T and <v^4> / <v^2>^2 = 3 up to the binning (bins of 0.02 sigma)."""
    T = 0.7
    edges = np.linspace(-8, 8, 801) * np.sqrt(T)
    counts = 1e6 * np.diff(stats.norm(scale=np.sqrt(T)).cdf(edges))
    out = maxwellian_check(counts, edges, T)
    assert out["chi2_per_bin"] == pytest.approx(0.0, abs=1e-12)
    assert out["v2"] == pytest.approx(T, rel=1e-3)
    assert out["kurtosis"] == pytest.approx(3.0, rel=1e-3)
    assert np.sum(out["density"] * np.diff(edges)) == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(out["density_err"], np.sqrt(counts) / (1e6 * np.diff(edges)),
                               rtol=1e-9)


def test_maxwellian_check_of_a_flat_histogram():
    """A flat histogram on [-1, 1]: <v^2> = 1/3 and kurtosis 1.8 up to the binning, far
    from the Maxwellian at that temperature (chi^2 per bin >> 1)."""
    edges = np.linspace(-1, 1, 201)
    out = maxwellian_check(np.full(200, 1000.0), edges, 1 / 3)
    assert out["v2"] == pytest.approx(1 / 3, rel=1e-3)
    assert out["kurtosis"] == pytest.approx(1.8, rel=1e-3)
    assert out["chi2_per_bin"] > 10
