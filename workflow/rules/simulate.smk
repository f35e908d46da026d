# One replica of one case of one scene -> one HDF5 file with its provenance.


rule compile_engine:
    # Compile an engine's numba kernels once, before parallel jobs would race to fill the
    # cache; reruns when the engine's code changes (params). The cache itself is keyed on
    # that code (granular1d.engine.kernelcache), so no stale kernel is ever loaded.
    # One rule per engine: a file dependency carries every rerun downstream (Snakemake's
    # ancient() would stop that, but then drops the downstream jobs from the DAG).
    output:
        out("logs/compile_{engine}.sha256"),
    log:
        out("logs/compile_{engine}.log"),
    benchmark:
        out("benchmarks/compile_{engine}.tsv")
    params:
        code=lambda w: ENGINE_CODE[w.engine],
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/compile_engine.py"


SIMULATE_PARAMS = dict(
    engine=lambda w: scene(w.scene)["engine"],
    run=lambda w: run_params(w.scene, w.case),
    observables=lambda w: scene(w.scene).get("observables", []),
    # > 1: checkpointed segments beside the output; a rerun after a kill resumes
    segments=lambda w: run_segments(w.scene, w.case),
    base_seed=config["seed"],
    fidelity=FIDELITY,
    code=lambda w: ENGINE_CODE[scene(w.scene)["engine"]],
)


# One job per replica, the seed a wildcard (so a cluster spreads the replicas): every case
# that one_job_per_case does not group, of every scene (the wildcard constraint names the
# scene-case pairs, so every run file has one rule).
rule simulate:
    input:
        lambda w: out(f"logs/compile_{scene(w.scene)['engine']}.sha256"),
    output:
        out("runs/{scene}/{case}/seed{seed}.h5"),
    log:
        out("logs/simulate/{scene}/{case}/seed{seed}.log"),
    benchmark:
        out("benchmarks/simulate/{scene}/{case}/seed{seed}.tsv")
    wildcard_constraints:
        scene=scene_then_case(PER_REPLICA),
    params:
        **SIMULATE_PARAMS,
    threads: 1
    priority: simulate_priority
    resources:
        runtime=simulate_runtime,
        mem_mb=simulate_mem_mb,
    script:
        "../scripts/simulate.py"


for _name in PER_CASE:
    _seeds = list(range(scene(_name)["replicas"]))

    rule:
        # Every replica of one grouped case in one process: one start-up instead of one
        # each. A killed job reruns whole (Snakemake removes the outputs of an incomplete job).
        name:
            f"simulate_{_name}"
        input:
            out(f"logs/compile_{scene(_name)['engine']}.sha256"),
        output:
            [out(f"runs/{{scene}}/{{case}}/seed{s}.h5") for s in _seeds],
        log:
            [out(f"logs/simulate/{{scene}}/{{case}}/seed{s}.log") for s in _seeds],
        benchmark:
            out(f"benchmarks/simulate/{{scene}}/{{case}}/seeds{_seeds[0]}-{_seeds[-1]}.tsv")
        wildcard_constraints:
            scene=one_name([_name]),
            case=one_name(GROUPED[_name]),
        params:
            **SIMULATE_PARAMS,
            seeds=_seeds,
        threads: 1
        priority: simulate_priority
        resources:
            runtime=simulate_runtime,
            mem_mb=simulate_mem_mb,
        script:
            "../scripts/simulate.py"
