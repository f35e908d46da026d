# The wall particle + Nose-Hoover against the Maxwellian; boundary energy per step.


rule wall_particle:
    input:
        runs=run_files("table1_soft"),
    output:
        csv=report(out("tables/wall_particle.csv"), caption="../report/wall_particle_table.rst",
                   category="Tables"),
        meta=out("tables/wall_particle.provenance.json"),
        png=report(out("figures/wall_particle.png"), caption="../report/wall_particle.rst",
                   category="Figures"),
        pdf=out("figures/wall_particle.pdf"),
    log:
        out("logs/wall_particle.log"),
    benchmark:
        out("benchmarks/wall_particle.tsv")
    params:
        nh_case=case_of("table1_soft", "wall_particle_nh"),
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/plot_wall_particle.py"
