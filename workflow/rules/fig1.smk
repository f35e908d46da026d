# Fig. 1: T(t) of the elastic rigid gas under the Gaussian, constant, frequency and
# stochastic walls.


rule fig1:
    input:
        runs=run_files("fig1"),
    output:
        png=report(out("figures/fig1.png"), caption="../report/fig1.rst", category="Figures"),
        pdf=out("figures/fig1.pdf"),
        csv=report(out("tables/fig1.csv"), caption="../report/fig1_table.rst", category="Tables"),
        meta=out("tables/fig1.provenance.json"),
    log:
        out("logs/fig1.log"),
    benchmark:
        out("benchmarks/fig1.tsv")
    params:
        cases=list(scene("fig1")["cases"]),
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/plot_fig1.py"
