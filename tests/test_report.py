"""The comparison report (granular1d.report): verdicts follow from their numbers, every
published number is listed, and missing artifacts are reported as missing."""
import math
from pathlib import Path

import pandas as pd
import pytest
import yaml

from granular1d import report
from granular1d.report import AGREES, AMBIGUOUS, DISAGREES, MISSING, claim_verdict, verdict

ROOT = Path(__file__).resolve().parents[1]
PAPER = yaml.safe_load((ROOT / "config/paper.yaml").read_text())


def leaf_keys(node, prefix=""):
    """Every published number of paper.yaml as a dotted key, walked independently of the
    report: an entry is a dict with a value (clump, claim), a list item is a Table II row."""
    if isinstance(node, list):
        return [f"{prefix}.rho{r['rho']}_gamma{r['gamma']}" for r in node]
    if isinstance(node, dict) and not ({"value", "clump", "claim"} & node.keys()):
        return [k for name, sub in node.items()
                for k in leaf_keys(sub, f"{prefix}.{name}" if prefix else name)]
    return [] if isinstance(node, str) else [prefix]  # a string: the paper's words, no number


def test_z_within_two_sigma_agrees_and_beyond_disagrees():
    assert verdict(1.0, 0.01, 1.015, 0.0)["verdict"] == AGREES
    assert verdict(1.0, 0.01, 1.025, 0.0)["verdict"] == DISAGREES
    v = verdict(0.5, 0.003, 0.507, 0.005, "mean")  # z = -0.007 / hypot(0.003, 0.005) = -1.2
    assert v["verdict"] == AGREES and v["z"] == pytest.approx(-0.007 / math.hypot(0.003, 0.005))


def test_a_spread_type_pm_does_not_enter_the_z_score():
    """Rigid Table I: the printed 0.14 is an rms, so 1.000 +- 0.003 against 1.08 +- 0.14
    is no agreement (z = -27 with our error), although the rms would make z = -0.6."""
    as_error = verdict(1.0, 0.003, 1.08, 0.14, "mean")
    as_spread = verdict(1.0, 0.003, 1.08, 0.14, "spread")
    assert as_error["verdict"] == AGREES
    assert as_spread["verdict"] == DISAGREES
    assert as_spread["z"] == pytest.approx(-0.08 / 0.003)


def test_a_match_with_a_doubtful_reading_is_ambiguous_in_scan():
    v = verdict(1.001, 0.003, 1.08, 0.14, "spread", alternatives=[1.00, 1.03])
    assert v["verdict"] == AMBIGUOUS and "1" in v["reason"]
    assert verdict(0.95, 0.003, 1.08, 0.14, "spread", [1.00, 1.03])["verdict"] == DISAGREES


def test_no_value_or_no_error_gives_no_verdict():
    assert verdict(float("nan"), 0.1, 1.0)["verdict"] == MISSING
    assert verdict(1.0, float("nan"), 1.0, None, "none")["verdict"] == MISSING
    with pytest.raises(ValueError, match="no z-score"):
        verdict(1.0, 0.1, 1.0, kind="window")


def test_claim_verdicts():
    assert claim_verdict(True, "x")["verdict"] == AGREES
    assert claim_verdict(False, "x")["verdict"] == DISAGREES
    assert claim_verdict(None, "x")["verdict"] == MISSING


def test_pm_rounds_to_the_error():
    assert report.pm(1.23456, 0.0123) == "1.235 ± 0.012"
    assert report.pm(float("nan")) == "-"


def test_report_on_an_empty_folder_lists_every_key_as_not_yet_run(tmp_path):
    md, html = report.build(tmp_path, PAPER, {"git_commit": "abc", "versions": {}})
    rows = report.report_rows(report.load_results(tmp_path), PAPER)
    assert set(leaf_keys(PAPER)) <= set(rows.key)
    assert (rows.verdict == MISSING).all()
    for key in leaf_keys(PAPER):
        assert f"| {key} " in md, key
    assert "not yet run" in html and "<img" not in html


def write_table1(folder, rows):
    (folder / "tables").mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows).to_csv(folder / "tables" / "table1.csv", index=False)


def test_table1_verdicts_follow_their_numbers(tmp_path):
    rigid = [{"system": "rigid", "thermostat": th, "ours": o, "ours_err": 0.003, "rms": r,
              "unit_speed_fraction": u}
             for th, o, r, u in [("gaussian", 0.25, 0.05, float("nan")),
                                 ("stochastic", 1.001, 0.140, float("nan")),
                                 ("constant", 1.0, 0.0, 1.0),
                                 ("frequency_a", 1.002, 0.138, float("nan")),
                                 ("frequency_b", 1.02, 0.09, float("nan"))]]
    soft = [{"system": "soft", "thermostat": "constant", "ours": 0.55, "ours_err": 0.005,
             "rms": 0.1, "avg_steps_min": 500000}]
    write_table1(tmp_path, rigid + soft)
    rows = report.report_rows(report.load_results(tmp_path), PAPER).set_index("key")
    assert rows.loc["table1.rigid.stochastic", "verdict"] == AMBIGUOUS
    assert rows.loc["table1.rigid.stochastic", "our rms"] == "0.14"
    assert rows.loc["table1.rigid.frequency_b", "verdict"] == AGREES
    assert rows.loc["table1.rigid.gaussian", "verdict"] == DISAGREES
    assert "not yet run" in rows.loc["table1.rigid.gaussian", "why"]  # gaussian_wall.csv
    assert rows.loc["table1.soft.constant", "verdict"] == DISAGREES  # z = 6.4
    assert rows.loc["table1.soft.gaussian", "verdict"] == MISSING  # no row in the table
    assert rows.loc["table1.soft_average_steps", "verdict"] == AGREES
    assert rows.loc["fig1.constant_unit_speed", "verdict"] == AGREES
    assert rows.loc["fig1.gaussian_cools", "verdict"] == AGREES
    assert rows.loc["fig2.mean_ke_T", "verdict"] == MISSING


def test_a_table_without_an_expected_column_is_not_yet_run(tmp_path):
    write_table1(tmp_path, [{"system": "rigid", "thermostat": "gaussian", "value": 1.0}])
    rows = report.report_rows(report.load_results(tmp_path), PAPER)
    t1 = rows[rows.key.str.startswith("table1.")]
    assert (t1.verdict == MISSING).all()
    assert t1.why.str.contains("ours").any()


def test_benchmarks_sum_into_the_cost_of_their_artifact(tmp_path):
    bench = tmp_path / "benchmarks"
    (bench / "simulate" / "fig2" / "gaussian").mkdir(parents=True)
    header = "s\th:m:s\tmax_rss\tcpu_time\n"
    (bench / "fig2.tsv").write_text(header + "1.5\t0:00:01\t10\t1.0\n")
    for seed, s in ((0, 10.0), (1, 12.0)):
        (bench / "simulate" / "fig2" / "gaussian" / f"seed{seed}.tsv").write_text(
            header + f"{s}\t0:00:10\t10\t{s}\n")
    (tmp_path / "tables").mkdir()
    (tmp_path / "tables" / "fig2.provenance.json").write_text(
        '{"runs": [{"scene": "fig2", "case": "gaussian", "replica": 0}]}')
    res = report.load_results(tmp_path)
    assert res.benchmarks.s.sum() == pytest.approx(23.5)
    assert report.cost_seconds(res, "fig2") == pytest.approx(11.5)  # replica 1 not listed
    assert math.isnan(report.cost_seconds(res, "table1"))


def test_a_job_of_every_replica_shares_its_time_among_them(tmp_path):
    bench = tmp_path / "benchmarks"
    (bench / "simulate" / "table1_rigid" / "constant").mkdir(parents=True)
    header = "s\th:m:s\tmax_rss\tcpu_time\n"
    (bench / "simulate" / "table1_rigid" / "constant" / "seeds0-3.tsv").write_text(
        header + "20.0\t0:00:20\t10\t18.0\n")
    (tmp_path / "tables").mkdir()
    (tmp_path / "tables" / "table1.provenance.json").write_text(
        '{"runs": [{"scene": "table1_rigid", "case": "constant", "replica": 2}]}')
    res = report.load_results(tmp_path)
    assert sorted(res.benchmarks.seed) == [0, 1, 2, 3]
    assert res.benchmarks.s.sum() == pytest.approx(20.0)
    assert report.cost_seconds(res, "table1") == pytest.approx(5.0)  # one of four replicas


def test_fig4_claims_follow_the_table_verdicts(tmp_path):
    (tmp_path / "tables").mkdir()
    base = {"frac_right": 0.1, "frac_right_err": 0.01, "com_mean": 0.0, "com_err": 0.01,
            "osc_ratio_to_c": float("nan"), "osc_ratio_err": float("nan"),
            "larger_oscillation": "", "period": float("nan"), "period_err": float("nan"),
            "period_in_collision_times": float("nan")}
    rows = [{**base, "case": "a_reflecting", "verdict": "no clump"},
            {**base, "case": "b_stochastic", "verdict": "no clump"},  # paper: clump
            {**base, "case": "c_stochastic", "verdict": "no clump"},
            {**base, "case": "variant", "verdict": "no clump", "larger_oscillation": "yes",
             "osc_ratio_to_c": 2.0, "osc_ratio_err": 0.2, "period": 10.0, "period_err": 1.0,
             "period_in_collision_times": 15.0}]
    pd.DataFrame(rows).to_csv(tmp_path / "tables" / "fig4.csv", index=False)
    paper = {**PAPER, "fig4": {**report.FIG4_PANELS, "variant_period_collision_times": 16}}
    got = report.report_rows(report.load_results(tmp_path), paper).set_index("key")
    assert got.loc["fig4.a_reflecting", "verdict"] == AGREES
    assert got.loc["fig4.b_stochastic", "verdict"] == DISAGREES
    assert got.loc["fig4.variant", "verdict"] == AGREES
    # 15 +- 1.5 collision times against the printed 16 (no error printed): z = -0.67
    assert got.loc["fig4.variant_period_collision_times", "verdict"] == AGREES
