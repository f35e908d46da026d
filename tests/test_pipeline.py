"""Quick-profile pipeline run in a temporary directory: every artifact, its columns, and
the CI checks of fitted exponents against the expectations stored in the config."""
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import snakemake

from granular1d.report import claims, inputs as report_inputs, rows as report_rows, verdicts

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())
TABLE1_COLUMNS = ["system", "thermostat", "paper", "paper_err", "ours", "ours_err", "z",
                  "n_replicas", "sim_time", "wall_s"]
TABLE2_COLUMNS = ["system", "rho", "gamma", "paper_alpha", "alpha", "alpha_err", "z",
                  "fit_t_min", "fit_t_max", "n_replicas", "wall_s"]
REGISTRY = yaml.safe_load((ROOT / "workflow/artifacts.yaml").read_text())
ARTIFACTS = [path for artifact in REGISTRY.values() for path in artifact["outputs"]]
# How far a fitted exponent may drift from its expectation, in combined standard errors
# (replica spread of this run and of the recorded reference).
N_SIGMA = 4.0
# Table I values against physical laws: how many replica standard errors they may be off.
K_SIGMA = 4.0


@pytest.mark.pipeline
def test_lint_is_clean_but_for_conda(workdir):
    """The only lint allowed: no conda env per rule (software comes from environment.lock)."""
    out = snakemake(workdir, "--lint", "--config", "fidelity=quick")  # no default fidelity
    assert "Lints for" in out.stdout or "Congratulations" in out.stdout, out.stdout[-3000:]
    items = [line for line in out.stdout.splitlines() if line.startswith("    * ")]
    assert all("conda environment or container" in line for line in items), out.stdout


@pytest.mark.pipeline
def test_quick_profile_builds_every_artifact(results):
    for name in ARTIFACTS:
        assert (results / name).stat().st_size > 0, name
    assert not list(results.rglob("*.part*"))
    for rule in REGISTRY:
        assert (results / "benchmarks" / f"{rule}.tsv").exists()
        assert (results / "logs" / f"{rule}.log").exists()


@pytest.mark.pipeline
def test_table1_columns_and_provenance(results):
    table = pd.read_csv(results / "tables/table1.csv")
    assert list(table.columns[: len(TABLE1_COLUMNS)]) == TABLE1_COLUMNS
    rigid, soft = table[table.system == "rigid"], table[table.system == "soft"]
    assert set(rigid.thermostat) == {"gaussian", "stochastic", "constant", "frequency_a",
                                     "frequency_b"}
    assert set(soft.thermostat) == set(rigid.thermostat) | {"wall_particle_nh"}
    assert table[["ours", "ours_err", "z"]].notna().all().all()
    meta = json.loads((results / "tables/table1.provenance.json").read_text())
    assert meta["fidelity"] == "quick" and meta["package_version"] and meta["runs"]
    assert all("git_commit" in run and "base_seed" in run for run in meta["runs"])


@pytest.mark.pipeline
def test_table1_values_follow_the_physics(results):
    """Against laws, within K_SIGMA of our replica standard error: the rigid stochastic and
    frequency walls and the soft stochastic wall and wall particle hold T_wall = 1; the
    constant wall gives every rigid speed exactly sqrt(T_wall); the elastic rigid Gaussian
    wall cools the gas (no steady state); the soft Gaussian and constant walls and the
    every-step frequency thermostat hold it below T_wall. (The quick soft runs, 1e5 steps,
    are too short to compare those with the paper's values: tests/test_soft.py does it at
    the paper's length.)"""
    table = pd.read_csv(results / "tables/table1.csv").set_index(["system", "thermostat"])
    for key in [("rigid", "stochastic"), ("rigid", "frequency_a"), ("rigid", "frequency_b"),
                ("soft", "stochastic"), ("soft", "wall_particle_nh")]:
        row = table.loc[key]
        assert abs(row.ours - 1.0) < K_SIGMA * row.ours_err, (key, row.ours, row.ours_err)
    assert table.loc[("rigid", "constant")].unit_speed_fraction == 1.0
    assert table.loc[("rigid", "constant")].T_max <= 1.0 + 1e-12  # from T0 = T_wall, never above
    for key in [("rigid", "gaussian"), ("soft", "gaussian"), ("soft", "constant"),
                ("soft", "frequency_b")]:
        row = table.loc[key]
        assert row.ours + K_SIGMA * row.ours_err < 1.0, (key, row.ours, row.ours_err)


@pytest.mark.pipeline
def test_table2_alphas_match_the_recorded_quick_profile_values(results):
    """Soft alphas (fixed seeds, window gamma t in [3, 10]) against config expect.quick."""
    table = pd.read_csv(results / "tables/table2.csv")
    assert list(table.columns[: len(TABLE2_COLUMNS)]) == TABLE2_COLUMNS
    expect = CONFIG["scenes"]["cooling_soft"]["expect"]["quick"]
    assert set(table.case) == set(expect)
    for row in table.itertuples():
        ref = expect[row.case]
        tolerance = N_SIGMA * np.hypot(row.alpha_err, ref["err"])
        assert abs(row.alpha - ref["alpha"]) <= tolerance, (row.case, row.alpha, ref)


@pytest.mark.pipeline
def test_rigid_cooling_exponent_is_two(results):
    """Rigid alpha (slope of ln T against ln(1 + C t), C t >= 1e3) equals 2 within N_SIGMA
    combined errors: replica standard error and the window systematic measured in the same
    run (the exponent approaches 2 from below); Eq. (17)'s ratio is reported either way."""
    table = pd.read_csv(results / "tables/eq17.csv")
    expect = CONFIG["scenes"]["cooling_rigid"]["expect"]["quick"]
    for row in table.itertuples():
        ref = expect[row.case]
        tolerance = N_SIGMA * np.sqrt(row.alpha_err**2 + row.alpha_sys**2 + ref["err"] ** 2)
        assert abs(row.alpha - ref["alpha"]) <= tolerance, (row.case, row.alpha, row.alpha_err)
        assert np.isfinite(row.ratio_to_eq17) and np.isfinite(row.ratio_to_haff)


@pytest.mark.pipeline
@pytest.mark.parametrize("scene, case, replica", [("cooling_rigid", "N200", 2),
                                                  ("table1_soft", "wall_particle_nh", 1),
                                                  ("cooling_soft", "rho0.83_gamma0.1", 3)])
def test_cli_reproduces_a_pipeline_replica(workdir, results, tmp_path, scene, case, replica):
    """`granular1d run --scene --case --replica` gives the pipeline file's arrays exactly."""
    from granular1d.engine.store import read_run

    out = tmp_path / "cli.h5"
    done = subprocess.run([sys.executable, "-m", "granular1d", "run", str(out), "--scene",
                           scene, "--case", case, "--replica", str(replica), "--fidelity",
                           "quick", "--quiet"], cwd=workdir, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    ours, attrs, params = read_run(out)
    theirs, pipe_attrs, pipe_params = read_run(results / f"runs/{scene}/{case}/seed{replica}.h5")
    assert params == pipe_params and set(ours) == set(theirs)
    for name in theirs:
        assert np.array_equal(ours[name], theirs[name]), name
    for key in ("fidelity", "scene", "case", "replica", "base_seed", "spawn_key", "observables"):
        assert attrs[key] == pipe_attrs[key], key


@pytest.mark.pipeline
def test_simulate_logs_parameters_start_and_summary(results):
    log = (results / "logs/simulate/table1_soft/gaussian/seed0.log").read_text()
    assert re.match(r"\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC\] start soft run scene=table1_soft "
                    r"case=gaussian replica=0 fidelity=quick", log)
    assert '"n_steps": 100000' in log and "work: 1e+05 steps" in log
    assert re.search(r"done in [0-9.e+-]+ s, [0-9.e+-]+ steps/s in the engine loop", log)


@pytest.mark.pipeline
def test_one_job_per_case_runs_every_replica_with_its_own_seed_and_log(results):
    """table1_soft (one_job_per_case): one job and benchmark file per case, one log and run
    file per replica, each replica on its own random stream (replica_seed)."""
    n = CONFIG["scenes"]["table1_soft"]["lengths"]["quick"]["replicas"]
    case = results / "benchmarks/simulate/table1_soft/gaussian"
    assert [p.name for p in case.iterdir()] == [f"seeds0-{n - 1}.tsv"]
    keys, finals = set(), set()
    for seed in range(n):
        log = (results / f"logs/simulate/table1_soft/gaussian/seed{seed}.log").read_text()
        assert f"replica={seed} " in log and log.count(" start soft run ") == 1
        with h5py.File(results / f"runs/table1_soft/gaussian/seed{seed}.h5") as f:
            assert f.attrs["replica"] == seed
            assert json.loads(f.attrs["spawn_key"])[1] == seed
            keys.add(f.attrs["spawn_key"])
            finals.add(float(f["series/T"][-1]))
    assert len(keys) == len(finals) == n


FIG5_COLUMNS = ["panel", "thermostat", "gamma", "T_mean", "T_err", "steady", "t_steady",
                "paper", "paper_err", "z"]


@pytest.mark.pipeline
def test_fig5_fig6_energy_loading_tables(results):
    """Six panels with the paper's two numbers; profiles normalised; every steady-state
    average flagged; the energy balance (input = dissipation + dE/dt, energy conservation
    of the particles) holds within 4 errors in every run of the quick profile."""
    fig5 = pd.read_csv(results / "tables/fig5.csv")
    assert set(FIG5_COLUMNS) <= set(fig5.columns), set(FIG5_COLUMNS) - set(fig5.columns)
    assert list(fig5.panel) == list("abcdef")
    assert fig5.set_index("panel").loc[["b", "e"], "paper"].tolist() == [0.28, 0.427]
    assert fig5.steady.dtype == bool and fig5[["T_mean", "T_err", "t_steady"]].notna().all().all()
    profiles = pd.read_csv(results / "tables/fig5_profiles.csv")
    # rho(X)/rho-bar averages to 1 exactly; the CSV keeps 6 significant digits per bin
    assert np.allclose(profiles.groupby("panel").rho.mean(), 1.0, rtol=0, atol=1e-5)
    loading = pd.read_csv(results / "tables/energy_loading.csv")
    assert len(loading) == 6 and (loading.balance_z.abs() < 4).all(), loading.balance_z
    ratio = pd.read_csv(results / "tables/energy_loading_ratio.csv")
    assert ratio[["ratio_per_time", "ratio_per_event"]].notna().all().all()
    fig6 = pd.read_csv(results / "tables/fig6.csv")
    assert set(fig6.thermostat) == {"stochastic", "wall_particle_nh"}
    meta = json.loads((results / "tables/fig5.provenance.json").read_text())
    assert meta["fidelity"] == "quick" and meta["steady_rule"] and meta["runs"]


@pytest.mark.pipeline
def test_fig4_clump_only_with_the_stochastic_wall_at_e_0005(results):
    """Fig. 4 (quick: t = 1000, 2 replicas, fixed seeds): the clump verdict (majority in
    the right-most tenth) in panel (b) only, as the paper reads its panels; (c) keeps the
    density uniform at T near T_wall (4 standard errors); the variant row says whether its
    <x> oscillates more than (c)'s, and the table carries its rules and runs."""
    table = pd.read_csv(results / "tables/fig4.csv").set_index("panel")
    assert list(table.index) == ["a", "b", "c", "variant", "variant_e0.005", "variant_e1e-5"]
    claimed = table.loc[["a", "b", "c", "variant"]]
    assert list(claimed.verdict) == ["no clump", "clump", "no clump", "no clump"]
    assert claimed.agrees.astype(bool).all()
    assert table.loc[["variant_e0.005", "variant_e1e-5"], "agrees"].isna().all()  # no claim
    assert table.loc["b", "frac_right"] > 0.5 and table.loc["b", "com_mean"] > 0.3
    c = table.loc["c"]
    assert c.uniform and abs(c["T"] - 1.0) < 4 * c.T_err + 0.05
    assert table.loc["variant", "larger_oscillation"] in ("yes", "no")
    assert np.isfinite(table.loc["variant", ["osc_ratio_to_c", "period", "collision_time",
                                             "period_system_collision_times",
                                             "period_mean_free_times", "period_wall_times"]]
                       .astype(float)).all()
    assert table.loc["variant", "unit_nearest_paper"] in (
        "period", "period_in_collision_times", "period_system_collision_times",
        "period_mean_free_times", "period_wall_times")
    meta = json.loads((results / "tables/fig4.provenance.json").read_text())
    assert {"clump", "uniform", "larger_oscillation"} <= set(meta["rules"])
    assert len(meta["runs"]) == (len(CONFIG["scenes"]["fig4"]["cases"])
                                 * CONFIG["scenes"]["fig4"]["lengths"]["quick"]["replicas"])


@pytest.mark.pipeline
def test_onset_sweep_collapses_above_and_not_below(workdir, results):
    """The Paramspace sweep (target onset, in `all`; quick: N = 100 and 1000, 3 replicas,
    t_end = 1e4, e = 0.005): at N = 100 no replica collapses, at N = 1000 every one does
    (measured with other seeds: 0 of 8 at N = 100 to t = 1e5, 8 of 8 at N = 1000 before
    t = 210); onset_nmin.csv then brackets the crossing of 1/2 by 100 and 1000 (a perfect
    separation: no fit)."""
    out = snakemake(workdir, "--profile", "profiles/quick", "onset")
    assert out.returncode == 0, out.stdout[-4000:]
    table = pd.read_csv(results / "tables/onset.csv").set_index("N")
    assert table.loc[100, "n_collapsed"] == 0 and table.loc[1000, "fraction"] == 1.0
    assert table.loc[1000, "t_collapse_max"] < table.loc[1000, "t_end"]
    assert (results / "figures/onset.png").stat().st_size > 0
    meta = json.loads((results / "tables/onset.provenance.json").read_text())
    assert meta["onset"]["paper_N_min"] == 599 and len(meta["points"]) == 2
    nmin = pd.read_csv(results / "tables/onset_nmin.csv")
    last = nmin[nmin.is_t_end].iloc[0]
    assert last.bracket_lo == 100 and last.bracket_hi == 1000 and np.isnan(last.N_half)
    assert round(last.mcnamara_young_N) == 599


def report_claims():
    return claims.load(ROOT / "config/paper.yaml", ROOT / "workflow/tables.yaml",
                       sections=set(REGISTRY))


@pytest.mark.pipeline
def test_every_table_has_the_columns_it_declares(results):
    """workflow/tables.yaml is what claims are checked against at parse time: every table
    the quick run writes holds at least the columns declared there."""
    schema = yaml.safe_load((ROOT / "workflow/tables.yaml").read_text())
    for name, columns in schema.items():
        csv = results / "tables" / f"{name}.csv"
        if name == "onset" and not csv.exists():  # `snakemake onset`, not in `all`
            continue
        missing = set(columns) - set(pd.read_csv(csv, nrows=0).columns)
        assert not missing, (name, missing)


@pytest.mark.pipeline
def test_every_verdict_of_the_report_is_recomputed_from_its_table(results):
    """The summary table of report.md holds one row per claim, each verdict the one its
    rule gives on the CSVs the claim names: a report that contradicts its own tables
    cannot pass."""
    cl = report_claims()
    rows = report_rows.report_rows(cl, report_inputs.load_results(results))
    md = (results / "report/report.md").read_text()
    cells = [[c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
             for line in md.splitlines() if line.startswith("| [")]
    summary = [(re.match(r"\[([^\]]+)\]", row[0])[1], row[3]) for row in cells]
    assert [k for k, _ in summary] == [c.key for c in cl]
    assert dict(summary) == dict(zip(rows.key, rows.verdict))
    assert set(rows.verdict) <= set(verdicts.VERDICTS)
    assert report_rows.summary_line(rows) in md
    assert "profile: quick" in md and "git commit:" in md and "total wall time" in md
    html = (results / "report/report.html").read_text()
    assert html.count("data:image/png;base64,") >= 8 and "../figures" not in html
    assert "data:text/csv;base64," in html


@pytest.mark.pipeline
def test_report_marks_a_removed_table_as_not_run(results, tmp_path):
    copy = tmp_path / "quick"
    shutil.copytree(results, copy, ignore=shutil.ignore_patterns("runs"))
    cl = report_claims()
    full = report_rows.report_rows(cl, report_inputs.load_results(copy)).set_index("key")
    (copy / "tables/table2.csv").unlink()
    rows = report_rows.report_rows(cl, report_inputs.load_results(copy)).set_index("key")
    reads = {c.key for c in cl if any(s["table"] == "table2" for s in c.inputs.values())}
    assert len(reads) >= 4 and (rows.loc[sorted(reads), "verdict"] == verdicts.NOT_RUN).all()
    assert (full.loc[sorted(reads), "verdict"] != verdicts.NOT_RUN).all()
    others = rows.drop(sorted(reads))
    assert (others.verdict == full.loc[others.index, "verdict"]).all()


@pytest.mark.pipeline
def test_snakemake_report_builds(workdir, results):
    out = snakemake(workdir, "--profile", "profiles/quick", "--report", "snakemake_report.zip")
    assert out.returncode == 0, out.stdout[-4000:]
    assert (workdir / "snakemake_report.zip").stat().st_size > 0


@pytest.mark.pipeline
def test_stability_cases_give_their_expected_outcome(results):
    """Every configured stiff or extreme case ran and gave its expected outcome; a
    completed run carries finite measures, a stopped one the exact error raised."""
    table = pd.read_csv(results / "tables/stability.csv")
    assert list(table.case) == list(CONFIG["stability"]["cases"])
    assert table.as_expected.all(), table[~table.as_expected][["case", "status", "message"]]
    assert "garbage" not in set(table.status)
    done = table[table.status == "stable"]
    assert done[["T_final", "event_rate", "cpu_s"]].notna().all().all()
    assert done.order_kept.astype(bool).all()
    assert table[table.status != "stable"].message.str.len().gt(0).all()
    # "stable" states accuracy: every elastic soft case that is stable shows it
    tol = CONFIG["stability"]["accuracy_tol"]
    elastic = done[(done.engine == "soft") & done.energy_error_rate.notna()]
    assert len(elastic) >= 10
    assert (elastic.energy_error_rate.abs() + 2 * elastic.energy_error_err <= tol).all()
    meta = json.loads((results / "tables/stability.provenance.json").read_text())
    assert meta["fidelity"] == "quick" and meta["cases"] and meta["git_commit"]


@pytest.mark.pipeline
def test_error_vs_cost_table(results):
    """Every judged claim has levels with finite errors and costs, and a fitted slope with
    its interval; the time-step studies and checks are there with finite differences."""
    table = pd.read_csv(results / "tables/error_vs_cost.csv")
    fits = pd.read_csv(results / "tables/error_vs_cost_fits.csv")
    stat, step = table[table.study == "statistical"], table[table.study == "time_step"]
    claims = set(fits.claim)
    for prefix in ("table1.rigid.", "table1.soft.", "fig2.mean_ke_T", "eq17.alpha.",
                   "eq17.prefactor.", "table2.", "fig5.stochastic_gamma_0.01_T",
                   "fig5.nh_gamma_0.01_T", "energy_loading"):
        assert any(c.startswith(prefix) for c in claims), prefix
    assert stat[["value", "err", "avg_time_total", "cpu_s"]].notna().all().all()
    assert (stat.err > 0).all() and (stat.cpu_s > 0).all()
    fitted = fits[fits.n_points >= 2]
    assert (fitted.ci_lo <= fitted.slope).all() and (fitted.slope <= fitted.ci_hi).all()
    assert step.quantity.nunique() == 2 and set(step.h) == {0.002, 0.004, 0.008}
    checks = pd.read_csv(results / "tables/timestep_checks.csv")
    assert set(checks.check) == {"cooling h_max", "Fig. 5 (e) h"}
    assert checks[["diff", "diff_err"]].notna().all().all()


def dry_run_after(workdir, tmp_path, edits, remove=()):
    """{(rule, scene or engine)} that a dry run would run after `edits` ({dotted module: (old, new)}
    text replacements, old None = append new) to a copy of the package, and with the files
    `remove` (paths in the working directory) deleted, in a copy of the pipeline's finished
    working directory (mtimes and Snakemake's metadata kept)."""
    work = tmp_path / "work"
    shutil.copytree(workdir, work, symlinks=True)
    for path in remove:
        (work / path).unlink()
    src = work / "src"
    shutil.copytree(ROOT / "src", src, ignore=shutil.ignore_patterns("__pycache__"))
    for module, (old, new) in edits.items():
        path = src.joinpath(*module.split(".")).with_suffix(".py")
        text = path.read_text()
        assert old is None or old in text, (module, old)
        path.write_text(text + new if old is None else text.replace(old, new, 1))
    env = {**os.environ, "PYTHONPATH": str(src)}
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--profile", "profiles/quick"],
                         cwd=work, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-3000:]
    jobs = set()
    for block in re.split(r"^(?:local)?rule ", out.stdout, flags=re.M)[1:]:
        which = re.search(r"wildcards: (?:scene|engine)=([\w.]+)", block)
        jobs.add((block.split(":", 1)[0], which.group(1) if which else None))
    return jobs - {("all", None)}


# the soft scenes of the default target (the Snakefile's REFEREE_SCENES run only in `referee`)
REFEREE_SCENES = set(re.findall(r'"(\w+)"', re.search(r"REFEREE_SCENES = \((.*?)\)",
                                                      (ROOT / "Snakefile").read_text()).group(1)))
SOFT_SCENES = {name for name, s in CONFIG["scenes"].items()
               if s["engine"] == "soft" and name not in REFEREE_SCENES}


@pytest.mark.pipeline
def test_docstring_and_comment_edits_rerun_nothing(results, workdir, tmp_path):
    edits = {"granular1d.engine.soft": ('"""', '"""Edited docstring. '),
             "granular1d.engine.rigid": (None, "# a comment\n"),
             "granular1d.stats.fit": ('"""', '"""Edited. '),
             "granular1d.engine.walls": ("import math\n", "import math  # why\n")}
    assert dry_run_after(workdir, tmp_path, edits) == set()


@pytest.mark.pipeline
def test_a_deleted_run_file_is_remade_with_the_steps_that_read_it(results, workdir, tmp_path):
    """Snakemake looks for missing files only among a target's own: rule all lists every run
    file, so a run file deleted after fig1 was made is remade (before: nothing to be done)."""
    jobs = dry_run_after(workdir, tmp_path, {},
                         remove=["results/quick/runs/fig1/stochastic/seed0.h5"])
    assert jobs == {("simulate", "fig1"), ("fig1", None), ("report", None)}, jobs


@pytest.mark.pipeline
def test_soft_physics_edit_reruns_soft_simulations_only(results, workdir, tmp_path):
    jobs = dry_run_after(workdir, tmp_path, {"granular1d.engine.soft": (None, "_EDITED = 1.0\n")})
    simulated = ({scene for rule, scene in jobs if rule == "simulate"}  # a job per replica
                 | {scene for rule, scene in jobs if rule.startswith("simulate_")})  # per case
    assert simulated == SOFT_SCENES, jobs
    assert ("compile_engine", "soft") in jobs and ("compile_engine", "rigid") not in jobs
    rules = {rule for rule, _ in jobs}
    assert {"table1", "table2", "fig2"} <= rules
    assert not {"fig1", "eq17", "onset_run", "onset"} & rules, jobs  # rigid runs only


@pytest.mark.pipeline
def test_fit_edit_reruns_exactly_the_steps_that_fit(results, workdir, tmp_path):
    edit = {"granular1d.stats.fit": (None, "_EDITED = 1\n")}
    rules = {rule for rule, _ in dry_run_after(workdir, tmp_path, edit)}
    assert {"table2", "eq17", "local_slope", "fig3"} <= rules
    assert not {"compile_engine", "table1", "fig1", "fig2"} & rules, rules
    assert not [rule for rule in rules if rule.startswith("simulate")], rules
