# Onset of inelastic collapse of the freely cooling rigid gas against N (config `onset`),
# swept with snakemake.utils.Paramspace (workflow/rules/onset_space.smk): the N_min the paper
# quotes for e = 0.005. Part of `all` (~70 s of job time at paper fidelity); alone:
# `snakemake --profile profiles/paper onset`.


rule onset_run:
    # One job per point runs all its replicas: a run costs ~0.1 s, a job ~1 s to start.
    input:
        out("logs/compile_rigid.sha256"),  # the rigid engine only: a soft edit reruns nothing here
    output:
        out(f"onset/runs/{ONSET_SPACE.wildcard_pattern}.json"),
    log:
        out(f"logs/onset/{ONSET_SPACE.wildcard_pattern}.log"),
    benchmark:
        out(f"benchmarks/onset/{ONSET_SPACE.wildcard_pattern}.tsv")
    params:
        run=onset_params,
        replicas=ONSET_LENGTHS["replicas"],
        base_seed=config["seed"],
        point=lambda w: ONSET_SPACE.wildcard_pattern.format(**w),
        fidelity=FIDELITY,
    threads: 1
    resources:
        runtime=240,
        mem_mb=500,
    script:
        "../scripts/onset_run.py"


rule onset:
    input:
        runs=expand(out("onset/runs/{point}.json"), point=ONSET_SPACE.instance_patterns),
    output:
        csv=out("tables/onset.csv"),
        meta=out("tables/onset.provenance.json"),
        nmin_csv=out("tables/onset_nmin.csv"),
        nmin_meta=out("tables/onset_nmin.provenance.json"),
        png=report(out("figures/onset.png"), caption="../report/onset.rst", category="Figures"),
        pdf=out("figures/onset.pdf"),
    log:
        out("logs/onset.log"),
    benchmark:
        out("benchmarks/onset.tsv")
    params:
        N_min=PAPER["fig4"]["clustering_N_min_e0.005"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/onset.py"
