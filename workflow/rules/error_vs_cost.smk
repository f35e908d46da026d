# The error of every number the report judges against averaging time and CPU seconds,
# from the runs their own artifacts read (sub-windows, groups of replicas), and the
# time-step checks: the soft engine at three h (timestep_soft), the cooling exponent at
# h_max 0.005 against cooling_soft's 0.01 (timestep_cooling), Fig. 5 (e)'s T at h 0.001
# against 0.002 (timestep_fig5).


rule error_vs_cost:
    input:
        table1_rigid=run_files("table1_rigid"),
        table1_soft=run_files("table1_soft"),
        fig2=run_files("fig2"),
        cooling_rigid=run_files("cooling_rigid"),
        cooling_soft=run_files("cooling_soft"),
        table2=out("tables/table2.csv"),
        fig5=run_files("fig5"),
        timestep=run_files("timestep_soft"),
        timestep_cooling=run_files("timestep_cooling"),
        timestep_fig5=run_files("timestep_fig5"),
    output:
        csv=out("tables/error_vs_cost.csv"),
        meta=out("tables/error_vs_cost.provenance.json"),
        fits=out("tables/error_vs_cost_fits.csv"),
        fits_meta=out("tables/error_vs_cost_fits.provenance.json"),
        checks=out("tables/timestep_checks.csv"),
        checks_meta=out("tables/timestep_checks.provenance.json"),
        png=report(out("figures/error_vs_cost.png"), caption="../report/error_vs_cost.rst",
                   category="Numerics"),
        pdf=out("figures/error_vs_cost.pdf"),
        step_png=report(out("figures/timestep_checks.png"),
                        caption="../report/timestep_checks.rst", category="Numerics"),
        step_pdf=out("figures/timestep_checks.pdf"),
    log:
        out("logs/error_vs_cost.log"),
    benchmark:
        out("benchmarks/error_vs_cost.tsv")
    params:
        eq17_fit=fit_settings("cooling_rigid"),
        fig5_rule=config["scenes"]["fig5"]["fit"],
        fig5_reference=run_params("fig5", case_of("fig5", "stochastic_gamma0.01")),
        paper_table2=PAPER["table2"],
        soft_average_steps=PAPER["table1"]["soft_average_steps"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    script:
        "../scripts/error_vs_cost.py"
