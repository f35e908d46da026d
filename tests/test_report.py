"""The comparison report: claims parsed and checked as data, the rules that judge them, and
the rows and pages made from a results folder (granular1d.report.claims, verdicts, report_rows,
report)."""
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from granular1d.report import (claims, render as report, inputs as report_inputs,
                               rows as report_rows, verdicts)
from granular1d.report.verdicts import AGREES, EXPLAINED, NOT_RUN, PROVISIONAL, UNEXPLAINED

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "config/paper.yaml"
TABLES = ROOT / "workflow/tables.yaml"
ARTIFACTS = ROOT / "workflow/artifacts.yaml"
SCHEMA = yaml.safe_load(TABLES.read_text())
CLAIMS = claims.load(PAPER, TABLES, sections=set(yaml.safe_load(ARTIFACTS.read_text())))
BY_KEY = {c.key: c for c in CLAIMS}
META = {"git_commit": "abc", "versions": {}}


# --------------------------------------------------------------------------- claims data

def test_every_claim_names_a_rule_a_kind_and_its_tables():
    assert len(CLAIMS) == len(BY_KEY) >= 40
    for c in CLAIMS:
        assert c.rule in verdicts.RULES and c.pm in claims.PM_KINDS
        assert all(spec["table"] in SCHEMA for spec in c.inputs.values())
    # the claims that had no row before
    for key in ("fig5.a_equals_d", "fig5.c_cools", "fig5.f_clump", "fig3.power_law",
                "table2_windows.alpha_depends_on_gamma", "eq17.soft_alpha_to_2"):
        assert key in BY_KEY
    assert "table1.soft_average_steps" not in BY_KEY  # a run setting, not a claim


def test_the_aggregation_steps_read_the_numbers_as_before():
    """claims.numbers strips the report's fields: the steps' params stay as they were."""
    tree = claims.numbers(claims.read_tree(PAPER))
    assert tree["table1"]["rigid"]["stochastic"] == {
        "value": 1.08, "err": 0.14, "doubtful": "1.08 may be 1.00 or 1.03 misread",
        "alternatives": [1.00, 1.03]}
    assert tree["table2"][2] == {"rho": 0.83, "gamma": 0.001, "alpha": 1.90}
    assert tree["fig2"] == {"mean_ke_T": 0.62}
    assert tree["fig4"]["variant_period_collision_times"] == 16
    assert tree["fig4"]["b_stochastic"] == {
        "clump": True, "reads": "moves to the right and stays: the extraordinary state"}
    assert set(tree["fig5"]) == {"stochastic_gamma_0.01_T", "nh_gamma_0.01_T", "panels"}
    assert tree["energy_loading"] == {
        "claim": "stochastic wall several orders of magnitude above the NH wall particle",
        "min_ratio": 100}


def parse_text(text, tmp_path):
    path = tmp_path / "paper.yaml"
    path.write_text(text)
    return claims.parse(claims.read_tree(path), SCHEMA, verdicts.RULES)


GOOD = """
fig2:
  x:
    where: "Fig. 2"
    says: "the particle at the wall below the mean"
    pm: claim
    rule: first_below_mean
    from: {ours: {table: fig2}}
"""


@pytest.mark.parametrize("edit, message", [
    (("rule: first_below_mean", "rule: no_such_rule"), "fig2.x: unknown rule 'no_such_rule'"),
    (("pm: claim", "pm: sigma"), "fig2.x: unknown \"+-\" kind pm: 'sigma'"),
    (("table: fig2}", "table: fig9}"), "fig2.x: from.ours: no pipeline step writes table 'fig9'"),
    (("table: fig2}", "table: fig2, row: {colour: red}}"), "fig2.x: from.ours: table fig2 has "
                                                           "no column 'colour'"),
    (("from: {ours: {table: fig2}}", "from: {ours: {table: fig2}}\n    args: {limit: 1}"),
     "fig2.x: rule first_below_mean takes no argument limit"),
    (("  x:\n", "  x:\n    where: again\n"), "key 'where' given twice"),
])
def test_bad_claim_data_stops_at_parse_time_naming_the_entry(edit, message, tmp_path):
    assert len(parse_text(GOOD, tmp_path)) == 1
    with pytest.raises(claims.ClaimError, match=message.replace("(", r"\(").replace(")", r"\)")
                       .replace("+", r"\+")):
        parse_text(GOOD.replace(*edit), tmp_path)


def test_a_duplicate_claim_key_stops_the_parse(tmp_path):
    with pytest.raises(claims.ClaimError, match="key 'x' given twice"):
        parse_text(GOOD + GOOD.split("\n", 2)[2], tmp_path)


def test_a_missing_column_of_a_rule_is_named(monkeypatch):
    schema = {**SCHEMA, "fig2": [c for c in SCHEMA["fig2"] if c != "first_T"]}
    with pytest.raises(claims.ClaimError, match="table fig2 has no column 'first_T'"):
        claims.parse(yaml.safe_load(GOOD), schema, verdicts.RULES)


# --------------------------------------------------------------------------- the paper's error

def test_the_papers_error_follows_what_its_pm_is():
    assert verdicts.half_unit("0.62") == 0.005 and verdicts.half_unit("16") == 0.5
    assert verdicts.half_unit("1.90") == 0.005 and verdicts.half_unit("5e5") == 0.5e5
    c = BY_KEY["table1.rigid.frequency_b"]
    # an rms of 0.09 over a run with our one-run error 0.004 at our rms 0.1: 0.0036
    err, how = verdicts.paper_error(c, one_run_err=0.004, our_rms=0.1)
    assert err == pytest.approx(0.09 * 0.004 / 0.1) and "correlation time" in how
    assert verdicts.paper_error(BY_KEY["fig2.mean_ke_T"])[0] == 0.005
    assert verdicts.paper_error(BY_KEY["table1.soft.constant"])[0] == 0.005


def test_few_replicas_widen_our_error_by_the_t_quantile():
    assert verdicts.t_widen(4) == pytest.approx(1.1966, rel=1e-3)  # t_3(0.8413)
    assert verdicts.t_widen(1000) == pytest.approx(1.0, abs=2e-3)
    assert verdicts.t_widen(None) == 1.0


# --------------------------------------------------------------------------- rules

def frames(**tables):
    return {name: pd.DataFrame(rows) for name, rows in tables.items()}


def test_a_spread_entry_is_judged_with_the_papers_error_of_its_mean():
    """Table I rigid frequency (b): z = 3.3 on our error alone; the paper's single run has an
    error of its mean of about our one-run error, which makes it agree."""
    c = BY_KEY["table1.rigid.frequency_b"]
    row = {"ours": 1.00, "ours_err": 0.006, "n_replicas": 8, "rms": 0.09, "block_err": 0.0055}
    v = verdicts.rms_spread_mean(c, frames(ours=[row]))
    assert v.verdict == AGREES, v.reason
    far = verdicts.rms_spread_mean(c, frames(ours=[{**row, "ours": 0.90}]))
    assert far.verdict == UNEXPLAINED


def test_a_match_with_a_doubtful_reading_is_explained_by_the_scan():
    c = BY_KEY["table1.rigid.stochastic"]
    row = {"ours": 1.001, "ours_err": 0.002, "n_replicas": 8, "rms": 0.14, "block_err": 0.002}
    v = verdicts.rms_spread_mean(c, frames(ours=[row]))
    assert v.verdict == EXPLAINED and v.evidence == "the scan" and "1" in v.reason


def test_the_constant_wall_keeps_T_below_its_bound_and_drops_readings_above_it():
    """Table I rigid, constant wall: T <= T_wall at all times (T_max), so the printed 1.08
    is no mean of it and of the scan's readings 1.00 and 1.03 only 1.00 can be; a gas that
    rose above the bound says so, and a reading it allows still explains the difference."""
    c = BY_KEY["table1.rigid.constant"]
    row = {"ours": 0.9982, "ours_err": 0.0009, "n_replicas": 16, "rms": 0.0019,
           "block_err": 0.00017, "T_max": 1.0, "t_at_T_max": 0.0, "rms_whole_run": 0.015}
    v = verdicts.bounded_by_wall(c, frames(ours=[row]), **c.args)
    assert v.verdict == EXPLAINED and v.evidence == "the scan", v.reason
    assert "T <= 1 at all times" in v.reason and "no mean of this wall" in v.reason
    assert "nor the reading 1.03" in v.reason and "our rms 0.002" in v.reason
    assert "whole run, the approach from t = 0 included, is 0.015" in v.reason
    # 1.03 would match a gas that reached 1.04; the printed 1.08 still lies above it
    near = {**row, "ours": 1.029, "T_max": 1.04, "t_at_T_max": 3.5}
    v = verdicts.bounded_by_wall(c, frames(ours=[near]), **c.args)
    assert v.verdict == EXPLAINED and "T rose above 1: T_max = 1.0400 at t = 3.5" in v.reason
    assert "nor the reading" not in v.reason
    # a mean no allowed reading matches stays unexplained
    v = verdicts.bounded_by_wall(c, frames(ours=[{**row, "ours": 0.95}]), **c.args)
    assert v.verdict == UNEXPLAINED


def test_a_match_on_a_run_that_is_not_steady_is_provisional():
    c = BY_KEY["fig5.stochastic_gamma_0.01_T"]
    row = {"T_mean": 0.43, "T_err": 0.004, "steady": False, "T_err_plateau": True,
           "t_end": 2e4}
    v = verdicts.number(c, frames(ours=[row]), **c.args)
    assert v.verdict == PROVISIONAL and "not steady" in v.reason
    assert verdicts.number(c, frames(ours=[{**row, "steady": True}]), **c.args).verdict == AGREES


def test_no_steady_state_is_a_time_dependent_quantity():
    c = BY_KEY["table1.rigid.gaussian"]
    ours = {"ours": 0.25, "ours_err": 0.003, "n_replicas": 8, "rms": 0.05, "block_err": 0.003}
    decay = {"b": 0.5, "b_err": 0.05, "t_target": 379.0, "observed": True, "t_max": 1000.0}
    v = verdicts.no_steady_state(c, frames(ours=[ours], decay=[decay]))
    assert v.verdict == EXPLAINED and v.evidence == "a time-dependent quantity"
    assert "t = 379" in v.reason
    flat = verdicts.no_steady_state(c, frames(ours=[ours], decay=[{**decay, "b": 0.01}]))
    assert flat.verdict == UNEXPLAINED


def test_fig2_takes_the_larger_error_of_the_same_system():
    c = BY_KEY["fig2.mean_ke_T"]
    data = frames(ours=[{"mean_T": 0.64, "mean_T_err": 0.002, "n_replicas": 4}],
                  same_system=[{"ours": 0.635, "ours_err": 0.010, "n_replicas": 8}])
    assert verdicts.mean_of_replicas_or_same_system(c, data).verdict == AGREES
    data["same_system"]["ours_err"] = 0.002
    assert verdicts.mean_of_replicas_or_same_system(c, data).verdict == UNEXPLAINED


def test_the_printed_rate_of_eq17_is_explained_by_the_haff_rate():
    c = BY_KEY["eq17.prefactor_N100"]
    row = {"N": 100, "e": 0.005, "ratio_to_eq17": 1.36, "ratio_err": 0.01, "C": 0.967,
           "C_err": 0.008, "C_haff": 1.0, "n_replicas": 16}
    v = verdicts.rate_prefactor(c, frames(ours=[row]), **c.args)
    assert v.verdict == EXPLAINED and v.evidence == "the paper's formula"
    v = verdicts.rate_prefactor(c, frames(ours=[{**row, "C": 0.8}]), **c.args)
    assert v.verdict == UNEXPLAINED


def test_the_law_exponent_is_explained_only_by_a_drifting_prefactor_of_homogeneous_cooling():
    """Eq. (17) alpha, one rule for N = 100 and 200: agrees within errors; a difference is
    explained when the rate coefficient falls, the end cools at the Haff rate of its own
    speeds and the exponent rises over the run; clustering (an end rate off the speeds'
    Haff rate) or no rise leaves it unexplained. Numbers of the paper run of main@5bea939."""
    c, c200 = BY_KEY["eq17.alpha_N100"], BY_KEY["eq17.alpha_N200"]
    assert c.args == c200.args and c.rule == c200.rule == "law_exponent"
    row = {"alpha_free": 1.99322, "alpha_free_err": 0.00026, "alpha_free_sys": 0.00285,
           "n_replicas": 16, "rate_first": 0.9222, "rate_first_err": 0.0013,
           "rate_last": 0.8906, "rate_last_err": 0.0020, "rate_to_speeds_end": 0.9999,
           "rate_to_speeds_end_err": 0.0022, "alpha_last_decade": 1.9973,
           "alpha_last_decade_err": 0.0010, "gap_spread_end": 1.12, "free_window_Ct_min": 1.0}
    v = verdicts.law_exponent(c, frames(ours=[row]), **c.args)
    assert v.verdict == EXPLAINED and v.evidence == "a time-dependent quantity", v.reason
    assert "|z| = 2.4" in v.reason and "0.9999 ± 0.0023 times the Haff rate" in v.reason
    for bad in ({"rate_to_speeds_end": 0.95}, {"alpha_last_decade": 1.9935},
                {"rate_last": 0.92}, {"alpha_last_decade": 2.01}):
        assert verdicts.law_exponent(c, frames(ours=[{**row, **bad}]), **c.args).verdict \
            == UNEXPLAINED, bad
    near = {**row, "alpha_free": 1.9974, "alpha_free_err": 0.0013, "alpha_free_sys": 0.0039}
    assert verdicts.law_exponent(c200, frames(ours=[near]), **c200.args).verdict == AGREES


def test_a_flat_top_is_not_two_modes(rng):
    """Sarle's coefficient of a uniform sample exceeds 5/9 about half the time; the dip
    test tells it from two modes."""
    from granular1d.stats.modes import two_mode_dip
    c = BY_KEY["velocity_dist.no_bimodal"]
    flat = two_mode_dip(rng.uniform(-1, 1, 4000))
    two = two_mode_dip(pd.concat([pd.Series(rng.normal(-1, 0.6, 2000)),
                                  pd.Series(rng.normal(1, 0.6, 2000))]).to_numpy())
    rows = [dip_row("flat", 0.556, flat, flat)]
    assert verdicts.unimodal(c, frames(ours=rows), **c.args).verdict == AGREES
    rows.append(dip_row("two", 0.7, two, two))
    assert verdicts.unimodal(c, frames(ours=rows), **c.args).verdict == UNEXPLAINED


def dip_row(case, bc, lab, rest, alone=None):
    alone = alone or rest
    return {"system": "soft", "case": case, "bimodality_coefficient": bc, **lab,
            "dip_depth_rest": rest["dip_depth"], "dip_z_rest": rest["dip_z"],
            "replica_dip_min": alone["dip_depth"], "replica_dip_min_z": alone["dip_z"],
            "replica_dip_max": alone["dip_depth"], "replica_dip_max_z": alone["dip_z"],
            "bulk_u_rms": 0.5, "t_first": 1.0, "t_final": 4.0,
            "dip_depth_first": rest["dip_depth"], "dip_z_first": rest["dip_z"]}


def test_replicas_moving_as_a_whole_pooled_make_a_dip_their_own_frames_do_not(rng):
    """Two gases with one Gaussian shape each, moving at bulk velocities -1 and +1 (in
    units of their thermal spread 0.6): pooled in the lab frame they show two modes, each
    alone and both pooled in their own frames one; the rule judges the latter and says
    the lab-frame dip is the pooling."""
    from granular1d.stats.modes import lab_frame, pooled_dip, rest_frame, two_mode_dip
    c = BY_KEY["velocity_dist.no_bimodal"]
    snaps = [rng.normal(u, 0.6, 4000) for u in (-1.0, 1.0)]
    lab, rest = pooled_dip(snaps, lab_frame), pooled_dip(snaps, rest_frame)
    alone = max((two_mode_dip(v) for v in snaps), key=lambda d: d["dip_depth"])
    assert lab["dip_depth"] > 0.3 and lab["dip_z"] > 10
    assert rest["dip_depth"] < 0.1 and alone["dip_depth"] < 0.1
    v = verdicts.unimodal(c, frames(ours=[dip_row("sloshing", 0.6, lab, rest, alone)]),
                          **c.args)
    assert v.verdict == AGREES and "pooling of replicas" in v.reason
    # a gas with two streams of its own keeps its dip in its own frame
    streams = [np.concatenate([rng.normal(-1, 0.6, 2000), rng.normal(1, 0.6, 2000)]) + u
               for u in (-0.5, 0.5)]
    own = pooled_dip(streams, rest_frame)
    assert own["dip_depth"] > 0.3
    v = verdicts.unimodal(c, frames(ours=[dip_row("streams", 0.7, own, own)]), **c.args)
    assert v.verdict == UNEXPLAINED and "not the pooling, every replica alone has it" in v.reason


def test_energy_loading_follows_its_table_and_states_the_step():
    c = BY_KEY["energy_loading"]
    ratio = [{"gamma": g, "ratio_per_event": r, "ratio_per_event_err": e,
              "ratio_hit_per_contact": 2.0, "ratio_hit_per_contact_err": 0.3,
              "ratio_per_time": 1.5, "ratio_per_time_err": 0.2,
              "per_event_meets_claim": r >= 100, "steady_both": True}
             for g, r, e in ((0.001, 136.0, 32.0), (0.01, 158.0, 11.0), (0.1, 731.0, 263.0))]
    nh = [{"gamma": g, "n_events": 700.0 * k, "n_contacts": 10.0 * k}
          for k, g in enumerate((0.001, 0.01, 0.1), 1)]
    v = verdicts.energy_per_step(c, frames(ratio=ratio, nh=nh))
    assert v.verdict == AGREES and "1/h" in v.reason and "70 steps per contact" in v.reason
    ratio[0]["per_event_meets_claim"] = False
    assert verdicts.energy_per_step(c, frames(ratio=ratio, nh=nh)).verdict == UNEXPLAINED


def test_a_verdict_names_evidence_exactly_when_explained():
    with pytest.raises(ValueError):
        verdicts.Verdict(EXPLAINED, "x")
    with pytest.raises(ValueError):
        verdicts.Verdict(AGREES, "x", evidence="the scan")
    with pytest.raises(ValueError):
        verdicts.Verdict("disagrees", "x")


# --------------------------------------------------------------------------- rows and pages

def write(folder, name, rows):
    (folder / "tables").mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows).to_csv(folder / "tables" / f"{name}.csv", index=False)


def test_an_empty_folder_gives_every_claim_not_run(tmp_path):
    rows = report_rows.report_rows(CLAIMS, report_inputs.load_results(tmp_path))
    assert list(rows.key) == [c.key for c in CLAIMS]
    assert (rows.verdict == NOT_RUN).all()
    md, html = report.build(tmp_path, PAPER, TABLES, ARTIFACTS, META)
    assert f"{len(CLAIMS)} published numbers and claims" in md
    assert "<img" not in html and html.count("<tr class=\"not-run\"") >= len(CLAIMS)


def test_a_table_without_a_column_the_rule_reads_fails_naming_it(tmp_path):
    write(tmp_path, "fig2", [{"mean_T": 0.6, "mean_T_err": 0.01, "n_replicas": 4}])
    with pytest.raises(report_rows.ReportError, match="fig2.no_equipartition: fig2.csv has no "
                                                      "column first_T"):
        report_rows.report_rows(CLAIMS, report_inputs.load_results(tmp_path))


def test_a_missing_row_is_not_run_and_other_rows_are_judged(tmp_path):
    rigid = [{"system": "rigid", "thermostat": th, "ours": o, "ours_err": 0.003, "rms": r,
              "block_err": 0.002, "n_replicas": 8, "unit_speed_fraction": u, "T_max": 1.0,
              "t_at_T_max": 0.0, "rms_whole_run": r, "all_equilibrated": True}
             for th, o, r, u in [("gaussian", 0.25, 0.05, math.nan),
                                 ("stochastic", 1.001, 0.140, math.nan),
                                 ("constant", 1.0, 0.002, 1.0),
                                 ("frequency_a", 1.002, 0.138, math.nan),
                                 ("frequency_b", 1.02, 0.09, math.nan)]]
    write(tmp_path, "table1", rigid)
    rows = report_rows.report_rows(CLAIMS, report_inputs.load_results(tmp_path))
    rows = rows.set_index("key")
    assert rows.loc["table1.soft.gaussian", "verdict"] == NOT_RUN
    assert "no row" in rows.loc["table1.soft.gaussian", "why"]
    assert rows.loc["table1.rigid.gaussian", "verdict"] == NOT_RUN  # gaussian_wall.csv
    assert rows.loc["table1.rigid.frequency_b", "verdict"] == AGREES
    assert rows.loc["table1.rigid.constant", "verdict"] == EXPLAINED
    assert rows.loc["fig1.constant_unit_speed", "verdict"] == AGREES
    assert rows.loc["fig1.gaussian_cools", "verdict"] == AGREES


def test_no_published_number_lives_in_the_code():
    """Claims are data: the numbers the issue found retyped in code are in paper.yaml only."""
    import re
    pattern = re.compile(r"0\.427|0\.62\b|1\.90|1\.16")
    for path in [*(ROOT / "src").rglob("*.py"), *(ROOT / "src").rglob("*.j2"),
                 *(ROOT / "workflow").rglob("*")]:
        if path.is_file():
            assert not pattern.search(path.read_text(errors="replace")), path


@pytest.mark.pipeline
def test_bad_claim_data_stops_the_pipeline_before_any_job(tmp_path):
    from conftest import copy_workflow, snakemake
    work = copy_workflow(tmp_path)
    paper = work / "config/paper.yaml"
    paper.write_text(paper.read_text().replace("table: gaussian_wall}", "table: gaussian_walls}"))
    out = snakemake(work, "-n", "--profile", "profiles/quick")
    assert out.returncode != 0
    assert ("claim table1.rigid.gaussian: from.decay: no pipeline step writes table "
            "'gaussian_walls'") in out.stdout


def test_cpu_to_reach_the_papers_error_follows_the_measured_law(tmp_path):
    assert report_rows.cpu_to_reach(10.0, 0.02, 0.01, -0.5) == pytest.approx(40.0)
    assert math.isnan(report_rows.cpu_to_reach(10.0, 0.02, math.nan, -0.5))
    rows = [{"study": "statistical", "quantity": q, "cpu_s": c, "err": k * c ** -0.5,
             "value": 1.0} for q, k in (("a", 1.0), ("b", 3.0)) for c in (1.0, 4.0, 16.0)]
    write(tmp_path, "error_vs_cost", rows)
    p, how = report_inputs.error_cost_exponent(report_inputs.load_results(tmp_path))
    assert p == pytest.approx(-0.5) and "6 points" in how


def test_the_summary_reason_is_one_clause():
    assert report.short_reason("|z| = 3.1 > 2 (ours; theirs); the scan") == \
        "|z| = 3.1 > 2 (ours; theirs)"
    assert report.short_reason("cut (open; never closed") == "cut"


def test_alpha_depending_on_gamma_is_explained_by_a_collapse_on_gamma_t():
    c = BY_KEY["table2_windows.alpha_depends_on_gamma"]
    rows = [{"rho": 0.83, "gamma": g, "gt_min": 3, "gt_max": 10, "covered": True,
             "alpha": a, "alpha_ci68": 0.004} for g, a in ((0.001, 1.80), (0.1, 1.81))]
    v = verdicts.gamma_dependence(c, frames(windows=rows), **c.args)
    assert v.verdict == EXPLAINED and v.evidence == "a definition"
    rows[1]["alpha"] = 1.59
    assert verdicts.gamma_dependence(c, frames(windows=rows), **c.args).verdict == AGREES


def test_no_error_of_ours_is_provisional_not_a_difference():
    c = BY_KEY["table1.soft.constant"]
    row = {"ours": 0.6, "ours_err": math.nan, "n_replicas": 1, "all_equilibrated": True}
    v = verdicts.number(c, frames(ours=[row]), **c.args)
    assert v.verdict == PROVISIONAL and "replicas" in v.reason


def test_onset_crossing_reads_the_paper_formula_value_as_explained():
    c = BY_KEY["fig4.clustering_N_min_e0.005"]
    row = {"collapse_tol": 1e-9, "t_cut": 1e8, "is_t_end": True, "N_half": 316.0,
           "N_half_lo": 313.0, "N_half_hi": 319.0, "bracket_lo": 300, "bracket_hi": 325,
           "mcnamara_young_N": 599.146}
    early = {**row, "t_cut": 1e3, "is_t_end": False, "N_half": 484.0}
    v = verdicts.onset_crossing(c, frames(ours=[early, row]))
    assert v.verdict == EXPLAINED and v.evidence == "the paper's formula" and "484" in v.reason
    inside = {**row, "bracket_lo": 500, "bracket_hi": 600}
    assert verdicts.onset_crossing(c, frames(ours=[inside])).verdict == AGREES
    other = {**row, "mcnamara_young_N": 700.0}
    assert verdicts.onset_crossing(c, frames(ours=[other])).verdict == UNEXPLAINED
    unresolved = {**row, "N_half": math.nan}  # a sweep too small (the quick profile's)
    assert verdicts.onset_crossing(c, frames(ours=[unresolved])).verdict == \
        verdicts.NOT_COMPARABLE


def test_master_curve_reaches_names_every_crossing_and_bounds_the_windows():
    c = BY_KEY["table2.rho0.83_gamma0.1"]
    fit = [{"alpha": 1.775, "alpha_err": 0.001, "fit_gt_min": 22.5, "fit_gt_max": 113,
            "n_replicas": 8}]
    base = {"curve_max": 1.793, "curve_max_err": 0.002, "gt_at_max": 40.0,
            "gt_covered_max": 400.0, "max_window_alpha": 1.797}
    up = {**base, "reached": True, "gt_cross": 15.5, "gt_cross_err": 0.1, "direction": "rising"}
    down = {**up, "gt_cross": 198.0, "gt_cross_err": 3.0, "direction": "falling"}
    v = verdicts.master_curve_reaches(c, frames(master=[down, up], fit=fit))
    assert v.verdict == AGREES and "rising" in v.reason and "falling" in v.reason
    never = {**base, "reached": False, "gt_cross": math.nan, "gt_cross_err": math.nan,
             "direction": ""}
    v = verdicts.master_curve_reaches(c, frames(master=[never], fit=fit))
    assert v.verdict == UNEXPLAINED and "1.797" in v.reason
    at_end = {**never, "gt_at_max": 300.0}  # the peak in the curve's last half-decade
    assert verdicts.master_curve_reaches(c, frames(master=[at_end], fit=fit)).verdict == \
        PROVISIONAL


def test_a_gas_still_cooling_toward_zero_is_the_claim_not_a_reason_to_wait():
    c = BY_KEY["fig5.c_cools"]
    row = {"panel": "c", "thermostat": "wall_particle_nh", "gamma": 0.1, "T_mean": 0.0011,
           "T_err": 1e-5, "T_err_plateau": True, "steady": False, "t_end": 1e5,
           "T_first_bin": 0.001, "T_last_bin": 0.001, "rho_max": 1.12,
           "right_tenth_fraction": 0.1, "T_late": 9.1e-4, "T_late_err": 1.7e-5, "t_late": 8e4,
           "late_exponent": 0.85, "late_exponent_err": 0.07, "still_cooling": True}
    v = verdicts.cold_and_uniform(c, frames(ours=[row]), **c.args)
    assert v.verdict == AGREES and "still falls" in v.reason
    hot = {**row, "T_late": 0.2}
    assert verdicts.cold_and_uniform(c, frames(ours=[hot]), **c.args).verdict == UNEXPLAINED
    drifting_up = {**row, "still_cooling": False}
    assert verdicts.cold_and_uniform(c, frames(ours=[drifting_up]), **c.args).verdict == \
        PROVISIONAL


def test_a_claims_cost_counts_the_runs_of_its_own_rows_when_scenes_share_a_case(tmp_path):
    """table1's rigid and soft scenes both have a case `constant`: a claim on the rigid row
    costs the table1 step and the rigid runs only (the table's provenance, the rows' scene
    and case), not every run named `constant`."""
    import json
    rows = [{"system": s, "thermostat": "constant", "scene": f"table1_{s}", "case": "constant"}
            for s in ("rigid", "soft")]
    write(tmp_path, "table1", rows)
    runs = [{"scene": f"table1_{s}", "case": "constant", "replica": k, "params_json": "{}"}
            for s in ("rigid", "soft") for k in (0, 1)]
    (tmp_path / "tables/table1.provenance.json").write_text(json.dumps({"runs": runs}))
    seconds = {"table1": 1.0, "table1_rigid": 10.0, "table1_soft": 100.0}
    bench = tmp_path / "benchmarks"
    for scene in ("table1_rigid", "table1_soft"):
        for k in (0, 1):
            path = bench / "simulate" / scene / "constant" / f"seed{k}.tsv"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(f"s\tcpu_time\n{seconds[scene]}\t{seconds[scene] / 2}\n")
    (bench / "table1.tsv").write_text("s\tcpu_time\n1.0\t0.5\n")
    res = report_inputs.load_results(tmp_path)
    cost = {key: report_rows._cost(BY_KEY[key], res, {"table1": "table1"}, "s")
            for key in ("table1.rigid.constant", "table1.soft.constant")}
    assert cost == {"table1.rigid.constant": 1.0 + 2 * 10.0,
                    "table1.soft.constant": 1.0 + 2 * 100.0}
    assert report_rows._cost(BY_KEY["table1.rigid.constant"], res, {"table1": "table1"},
                             "cpu_time") == 0.5 + 2 * 5.0
    # a table whose rows name no runs (table2_crossings: one row per density, all gammas):
    # the run parameters the row filter names select them (rho = 0.2 of both densities)
    write(tmp_path, "table2_crossings", [{"rho": rho, "paper_gamma": 0.001, "curve": "all"}
                                         for rho in (0.2, 0.83)])
    runs = [{"scene": "cooling_soft", "case": f"rho{rho}_gamma{g}", "replica": 0,
             "params_json": json.dumps({"rho": rho, "gamma": g})}
            for rho in (0.2, 0.83) for g in (0.001, 0.1)]
    (tmp_path / "tables/table2_crossings.provenance.json").write_text(json.dumps({"runs": runs}))
    for r in runs:
        path = bench / "simulate" / r["scene"] / r["case"] / "seed0.tsv"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(f"s\tcpu_time\n{1000.0 if r['case'].startswith('rho0.2_') else 1e4}\t1\n")
    (bench / "table2_master.tsv").write_text("s\tcpu_time\n3.0\t1.0\n")
    res = report_inputs.load_results(tmp_path)
    assert report_rows._cost(BY_KEY["table2.rho0.2_gamma0.001"], res,
                             {"table2_crossings": "table2_master"}, "s") == 3.0 + 2 * 1000.0
