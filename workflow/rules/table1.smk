# Table I: final temperature per thermostat, ours (replica mean +- s.e.) beside the paper's.


rule table1:
    input:
        rigid=run_files("table1_rigid"),
        soft=run_files("table1_soft"),
    output:
        csv=out("tables/table1.csv"),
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
