# Statistical error against simulated length and CPU seconds, from the existing runs
# (prefixes of their time series, groups of replicas), and the soft time-step error.


rule error_vs_cost:
    input:
        rigid=case_files("table1_rigid", "stochastic"),
        soft=case_files("table1_soft", "stochastic"),
        cooling=case_files("cooling_rigid", "N100"),
        timestep=run_files("timestep_soft"),
    output:
        csv=out("tables/error_vs_cost.csv"),
        meta=out("tables/error_vs_cost.provenance.json"),
        png=report(out("figures/error_vs_cost.png"), caption="../report/error_vs_cost.rst",
                   category="Numerics"),
        pdf=out("figures/error_vs_cost.pdf"),
    log:
        out("logs/error_vs_cost.log"),
    benchmark:
        out("benchmarks/error_vs_cost.tsv")
    params:
        code=code_of("error_vs_cost"),
        fit=fit_settings("cooling_rigid"),
        fidelity=FIDELITY,
    threads: 1
    resources:
        runtime=30,
        mem_mb=1000,
    script:
        "../scripts/error_vs_cost.py"
