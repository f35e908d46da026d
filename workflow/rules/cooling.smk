# Cooling without a thermostat: Table II, Fig. 3, the local slope behind Table II
# (soft), and the Eq. (17) check (rigid).


rule table2:
    input:
        runs=run_files("cooling_soft"),
    output:
        csv="results/tables/table2.csv",
        meta="results/tables/table2.provenance.json",
    log:
        "results/logs/table2.log",
    benchmark:
        "results/benchmarks/table2.tsv"
    params:
        paper=PAPER["table2"],
        fit=config["scenes"]["cooling_soft"]["fit"][FIDELITY],
        fidelity=FIDELITY,
    script:
        "../scripts/table2.py"


rule fig3:
    input:
        runs=run_files("cooling_soft"),
        table2=rules.table2.output.csv,
    output:
        png=report("results/figures/fig3.png", caption="../report/fig3.rst", category="Figures"),
        pdf="results/figures/fig3.pdf",
    log:
        "results/logs/fig3.log",
    benchmark:
        "results/benchmarks/fig3.tsv"
    params:
        case=case_of("cooling_soft", "rho0.83_gamma0.001"),
    script:
        "../scripts/plot_fig3.py"


rule local_slope:
    input:
        runs=run_files("cooling_soft"),
    output:
        png=report("results/figures/local_slope.png", caption="../report/local_slope.rst",
                   category="Figures"),
        pdf="results/figures/local_slope.pdf",
    log:
        "results/logs/local_slope.log",
    benchmark:
        "results/benchmarks/local_slope.tsv"
    params:
        paper=PAPER["table2"],
    script:
        "../scripts/plot_local_slope.py"


rule velocity_dist:
    input:
        soft=run_files("cooling_soft"),
        rigid=run_files("cooling_rigid"),
    output:
        csv="results/tables/velocity_dist.csv",
        meta="results/tables/velocity_dist.provenance.json",
        png=report("results/figures/velocity_dist.png", caption="../report/velocity_dist.rst",
                   category="Figures"),
        pdf="results/figures/velocity_dist.pdf",
    log:
        "results/logs/velocity_dist.log",
    benchmark:
        "results/benchmarks/velocity_dist.tsv"
    params:
        cases={
            "soft": [case_of("cooling_soft", c) for c in ("rho0.83_gamma0.1", "rho0.2_gamma0.1")],
            "rigid": [case_of("cooling_rigid", c) for c in ("N100", "N200")],
        },
    script:
        "../scripts/plot_velocity_dist.py"


rule eq17:
    input:
        runs=run_files("cooling_rigid"),
    output:
        csv="results/tables/eq17.csv",
        meta="results/tables/eq17.provenance.json",
        png=report("results/figures/eq17.png", caption="../report/eq17.rst", category="Figures"),
        pdf="results/figures/eq17.pdf",
    log:
        "results/logs/eq17.log",
    benchmark:
        "results/benchmarks/eq17.tsv"
    params:
        fidelity=FIDELITY,
        fit=config["scenes"]["cooling_rigid"]["fit"],
    script:
        "../scripts/eq17.py"
