# One replica of one case of one scene -> one HDF5 file with its provenance.


rule compile_engines:
    # Compile the numba kernels once, before parallel jobs would race to fill the cache.
    input:
        SOURCES,
    output:
        # The sources' hashes, not an empty flag: Snakemake compares checksums, so the
        # simulations downstream rerun exactly when an engine source changed.
        out("logs/compile_engines.sha256"),
    log:
        out("logs/compile_engines.log"),
    benchmark:
        out("benchmarks/compile_engines.tsv")
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/compile_engines.py"


rule simulate:
    input:
        rules.compile_engines.output,
    output:
        out("runs/{scene}/{case}/seed{seed}.h5"),
    log:
        out("logs/simulate/{scene}/{case}/seed{seed}.log"),
    benchmark:
        out("benchmarks/simulate/{scene}/{case}/seed{seed}.tsv")
    params:
        engine=lambda w: scene(w.scene)["engine"],
        run=lambda w: run_params(w.scene, w.case),
        observables=lambda w: scene(w.scene).get("observables", []),
        # > 1: checkpointed segments beside the output; a rerun after a kill resumes
        segments=lambda w: run_segments(w.scene, w.case),
        base_seed=config["seed"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        runtime=simulate_runtime,
        mem_mb=simulate_mem_mb,
    script:
        "../scripts/simulate.py"
