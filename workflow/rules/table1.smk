# Table I: final temperature per thermostat, ours (replica mean +- s.e.) beside the paper's.


rule table1:
    input:
        rigid=run_files("table1_rigid"),
        soft=run_files("table1_soft"),
    output:
        csv=report(out("tables/table1.csv"), caption="../report/table1.rst", category="Tables"),
        meta=out("tables/table1.provenance.json"),
    log:
        out("logs/table1.log"),
    benchmark:
        out("benchmarks/table1.tsv")
    params:
        paper=PAPER["table1"],
        soft_average_steps=PAPER["table1"]["soft_average_steps"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/table1.py"


rule gaussian_wall:
    # The rigid Gaussian wall has no steady state: T against ln t, and when ours is 0.15.
    input:
        runs=run_files("table1_rigid"),
    output:
        csv=report(out("tables/gaussian_wall.csv"), caption="../report/gaussian_wall_table.rst",
                   category="Tables"),
        meta=out("tables/gaussian_wall.provenance.json"),
        png=report(out("figures/gaussian_wall.png"), caption="../report/gaussian_wall.rst",
                   category="Figures"),
        pdf=out("figures/gaussian_wall.pdf"),
    log:
        out("logs/gaussian_wall.log"),
    benchmark:
        out("benchmarks/gaussian_wall.tsv")
    params:
        case=case_of("table1_rigid", "gaussian"),
        paper=PAPER["table1"]["rigid"]["gaussian"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/gaussian_wall.py"
