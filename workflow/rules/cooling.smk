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
        code=code_of("table2"),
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
        code=code_of("table2_windows"),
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
        code=code_of("plot_fig3"),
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
        code=code_of("plot_local_slope"),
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
        code=code_of("plot_velocity_dist"),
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
        code=code_of("eq17"),
        fidelity=FIDELITY,
        fit=fit_settings("cooling_rigid"),
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/eq17.py"
