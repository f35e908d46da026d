# Numerical stability on stiff and extreme cases: each case of the config's `stability`
# block run for real and classified (granular1d.paper.stability).


rule stability:
    input:
        expand(out("logs/compile_{engine}.sha256"), engine=param_checks.ENGINES),
    output:
        csv=out("tables/stability.csv"),
        meta=out("tables/stability.provenance.json"),
        png=report(out("figures/stability.png"), caption="../report/stability.rst",
                   category="Numerics"),
        pdf=out("figures/stability.pdf"),
    log:
        out("logs/stability.log"),
    benchmark:
        out("benchmarks/stability.tsv")
    params:
        block=config["stability"],
        seed=config["seed"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        runtime=15,
        mem_mb=1000,
    script:
        "../scripts/stability.py"
