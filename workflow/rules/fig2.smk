# Fig. 2: per-particle mean kinetic energy of the soft system under the Gaussian wall.


rule fig2:
    input:
        runs=run_files("fig2"),
    output:
        png=report(out("figures/fig2.png"), caption="../report/fig2.rst", category="Figures"),
        pdf=out("figures/fig2.pdf"),
        csv=report(out("tables/fig2.csv"), caption="../report/fig2_table.rst", category="Tables"),
        meta=out("tables/fig2.provenance.json"),
    log:
        out("logs/fig2.log"),
    benchmark:
        out("benchmarks/fig2.tsv")
    params:
        paper_mean=PAPER["fig2"]["mean_ke_T"],
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/plot_fig2.py"
