# Cooling without a thermostat: Table II, Fig. 3, the local slope behind Table II
# (soft), and the Eq. (17) check (rigid).


rule table2:
    input:
        runs=run_files("cooling_soft"),
    output:
        csv=report(out("tables/table2.csv"), caption="../report/table2.rst", category="Tables"),
        meta=out("tables/table2.provenance.json"),
    log:
        out("logs/table2.log"),
    benchmark:
        out("benchmarks/table2.tsv")
    params:
        paper=PAPER["table2"],
        fit=fit_settings("cooling_soft"),
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/table2.py"


rule table2_windows:
    input:
        runs=run_files("cooling_soft"),
    output:
        windows=report(out("tables/table2_windows.csv"), caption="../report/table2_windows.rst",
                       category="Tables"),
        windows_meta=out("tables/table2_windows.provenance.json"),
        slope=report(out("tables/table2_slope.csv"), caption="../report/table2_slope.rst",
                     category="Tables"),
        slope_meta=out("tables/table2_slope.provenance.json"),
    log:
        out("logs/table2_windows.log"),
    benchmark:
        out("benchmarks/table2_windows.tsv")
    params:
        paper=PAPER["table2"],
        grid=config["scenes"]["cooling_soft"]["fit"]["window_grid_gamma_t"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/table2_windows.py"


rule fig3:
    input:
        runs=run_files("cooling_soft"),
        table2=rules.table2.output.csv,
    output:
        png=report(out("figures/fig3.png"), caption="../report/fig3.rst", category="Figures"),
        pdf=out("figures/fig3.pdf"),
    log:
        out("logs/fig3.log"),
    benchmark:
        out("benchmarks/fig3.tsv")
    params:
        case=case_of("cooling_soft", "rho0.83_gamma0.001"),
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/plot_fig3.py"


rule local_slope:
    input:
        runs=run_files("cooling_soft"),
    output:
        png=report(out("figures/local_slope.png"), caption="../report/local_slope.rst",
                   category="Figures"),
        pdf=out("figures/local_slope.pdf"),
    log:
        out("logs/local_slope.log"),
    benchmark:
        out("benchmarks/local_slope.tsv")
    params:
        paper=PAPER["table2"],
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/plot_local_slope.py"


rule velocity_dist:
    input:
        soft=run_files("cooling_soft"),
        rigid=run_files("cooling_rigid"),
    output:
        csv=report(out("tables/velocity_dist.csv"), caption="../report/velocity_dist_table.rst",
                   category="Tables"),
        meta=out("tables/velocity_dist.provenance.json"),
        png=report(out("figures/velocity_dist.png"), caption="../report/velocity_dist.rst",
                   category="Figures"),
        pdf=out("figures/velocity_dist.pdf"),
    log:
        out("logs/velocity_dist.log"),
    benchmark:
        out("benchmarks/velocity_dist.tsv")
    params:
        cases={
            "soft": [case_of("cooling_soft", c) for c in ("rho0.83_gamma0.1", "rho0.2_gamma0.1")],
            "rigid": [case_of("cooling_rigid", c) for c in ("N100", "N200")],
        },
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/plot_velocity_dist.py"


rule eq17:
    input:
        runs=run_files("cooling_rigid"),
    output:
        csv=report(out("tables/eq17.csv"), caption="../report/eq17_table.rst", category="Tables"),
        meta=out("tables/eq17.provenance.json"),
        png=report(out("figures/eq17.png"), caption="../report/eq17.rst", category="Figures"),
        pdf=out("figures/eq17.pdf"),
    log:
        out("logs/eq17.log"),
    benchmark:
        out("benchmarks/eq17.tsv")
    params:
        fidelity=FIDELITY,
        fit=fit_settings("cooling_rigid"),
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/eq17.py"


rule table2_master:
    # Table II on its master curve: the local slope against gamma t from every gamma of a
    # density together, with replica bands, and every crossing of the paper's alphas.
    input:
        runs=run_files("cooling_soft"),
    output:
        master=out("tables/table2_master.csv"),
        master_meta=out("tables/table2_master.provenance.json"),
        crossings=out("tables/table2_crossings.csv"),
        crossings_meta=out("tables/table2_crossings.provenance.json"),
        png=report(out("figures/table2_master.png"), caption="../report/table2_master.rst",
                   category="Figures"),
        pdf=out("figures/table2_master.pdf"),
    log:
        out("logs/table2_master.log"),
    benchmark:
        out("benchmarks/table2_master.tsv")
    params:
        paper=PAPER["table2"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/table2_master.py"


RHO083_WEAK = next(r["alpha"] for r in PAPER["table2"] if r["rho"] == 0.83 and r["gamma"] < 0.01)
RHO083_CASES = [c for c, v in config["scenes"]["cooling_soft"]["cases"].items()
                if v.get("rho") == 0.83]


rule table2_peak:
    # rho = 0.83: the local slope's peak against N (100, 1000) and h_max (0.005, 0.01).
    input:
        reference=[f for c in RHO083_CASES for f in case_files("cooling_soft", c)],
        variants=run_files("cooling_peak"),
    output:
        csv=out("tables/table2_peak.csv"),
        meta=out("tables/table2_peak.provenance.json"),
    log:
        out("logs/table2_peak.log"),
    benchmark:
        out("benchmarks/table2_peak.tsv")
    params:
        paper_alpha=RHO083_WEAK,
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/table2_peak.py"


rule table2_peak_referee:
    # The same with the referee's expensive checks: N = 4000, fixed h = 0.001, exponent 3/2.
    input:
        reference=[f for c in RHO083_CASES for f in case_files("cooling_soft", c)],
        variants=run_files("cooling_peak") + run_files("cooling_referee"),
    output:
        csv=out("tables/table2_peak_referee.csv"),
        meta=out("tables/table2_peak_referee.provenance.json"),
    log:
        out("logs/table2_peak_referee.log"),
    benchmark:
        out("benchmarks/table2_peak_referee.tsv")
    params:
        paper_alpha=RHO083_WEAK,
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/table2_peak.py"
