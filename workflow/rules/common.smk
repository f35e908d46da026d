# Helpers shared by the rules: scenes with the chosen fidelity applied, run file lists,
# and a check of every run's parameters before any job starts.
import math
import re
from pathlib import Path

import granular1d
import yaml
from snakemake.exceptions import WorkflowError
from granular1d import params as param_checks
from granular1d import scenes
from granular1d.runner import check_params

FIDELITY = config["fidelity"]
# Results of each fidelity live side by side: a quick run never touches paper results.
RESULTS = f"results/{FIDELITY}"


def out(path):
    """Path of a generated file under the chosen fidelity's results folder."""
    return f"{RESULTS}/{path}"

PAPER = yaml.safe_load(Path(workflow.source_path("../../config/paper.yaml")).read_text())
# What a run's result depends on: a change recompiles the numba cache and reruns the
# simulations; analysis and plotting modules only rerun the steps that use them.
ENGINE_MODULES = ("rigid", "soft", "walls", "params", "runner", "store", "errors")
SOURCES = [str(Path(granular1d.__file__).parent / f"{m}.py") for m in ENGINE_MODULES]


def scene(name, fidelity=FIDELITY):
    """The scene block with a fidelity's lengths applied (granular1d.scenes, shared with
    the CLI and the aggregation checks)."""
    try:
        return scenes.scene(config, name, fidelity)
    except param_checks.ConfigError as err:
        raise WorkflowError(str(err)) from None


def run_params(name, case, fidelity=FIDELITY):
    """Parameters of one run: scene params, case params, then the fidelity's lengths."""
    return scenes.run_params(config, name, case, fidelity)


def case_of(name, case):
    """A case name a rule relies on, checked against the config at parse time."""
    if case not in config["scenes"][name]["cases"]:
        raise WorkflowError(f"config: scenes.{name}.cases: rule needs case {case!r}")
    return case


def run_files(name):
    """Every replica file of a scene, all cases."""
    s = scene(name)
    return expand(
        out("runs/{scene}/{case}/seed{seed}.h5"),
        scene=name,
        case=list(s["cases"]),
        seed=range(s["replicas"]),
    )


def check_all_runs():
    """Fail before any job with the first bad parameter, naming scene, case and key;
    both fidelities, so a broken quick block cannot hide behind a paper run."""
    for name, block in config["scenes"].items():
        for fidelity in block["lengths"]:
            for case in block["cases"]:
                try:
                    check_params(block["engine"], run_params(name, case, fidelity),
                                 block.get("observables", []))
                except param_checks.ConfigError as err:
                    raise WorkflowError(f"config: scenes.{name}.cases.{case} ({fidelity}): "
                                        f"{err}") from None


check_all_runs()


wildcard_constraints:
    scene="|".join(map(re.escape, config["scenes"])),
    case="|".join(sorted({re.escape(c) for s in config["scenes"].values() for c in s["cases"]})),
    seed=r"\d+",


# Cluster resources. Every rule declares threads and resources (runtime in minutes, mem_mb)
# so the same rules run on 2 cores or through profiles/slurm. A simulate job's are derived
# from its run's size and length; aggregation and plotting rules take AGGREGATE.
# Costs measured in the quick-profile run files (ns_per_particle_step; loop_wall_s over
# count_collisions): soft 20-60 ns per particle-step, rigid 1-2 us per collision.
SOFT_NS_PER_PARTICLE_STEP = 60.0
RIGID_NS_PER_COLLISION = 2000.0
SAFETY = 3.0  # slower or shared cluster cores: a time limit must not kill a healthy run
JOB_OVERHEAD_S = 120.0  # interpreter, imports, numba cache load, HDF5 write
MIN_RUNTIME = 10  # minutes
BASE_MEM_MB = 1000  # measured peak RSS of a simulate job: 220-260 MB
AGGREGATE = {"runtime": 15, "mem_mb": 2000}


def _run_size(name, case):
    """(checked parameters, estimated loop time in ns, recorded samples) of one run; upper
    bounds where the engine adapts (adaptive soft step, rigid collision rate)."""
    block = config["scenes"][name]
    p = check_params(block["engine"], run_params(name, case), block.get("observables", []))
    N = p["N"]
    if block["engine"] == "soft":
        steps = p["n_steps"]
        if p["h_mode"] == "adaptive":  # h only grows from h: at most t_end / h steps
            steps = min(steps, p["t_end"] / p["h"])
            samples = p["t_end"] / p["sample_dt"]
        else:
            samples = steps / p["sample_every"]
        return p, N * steps * SOFT_NS_PER_PARTICLE_STEP, samples
    # Rigid: ~N^2 sqrt(T) / L collisions per unit time (measured 0.5-0.6 N^2 for the
    # thermostatted gas). Cooling between reflecting walls follows Haff's law,
    # sqrt(T) = sqrt(T0) / (1 + C t), so time t_end counts as ln(1 + C t_end) / C.
    t = p["t_end"]
    haff = 4 * (N / p["L"]) * p["e"] * (1 - p["e"]) * (p["T0"] / math.pi) ** 0.5
    if p["thermostat"] == "reflecting" and haff > 0:
        t = math.log1p(haff * t) / haff
    collisions = N**2 * max(p["T0"], p["T_wall"]) ** 0.5 / p["L"] * t
    if p["sample_grid"] == "log":
        samples = math.log10(p["t_end"] / p["sample_dt"]) * p["samples_per_decade"]
    else:
        samples = p["t_end"] / p["sample_dt"]
    return p, collisions * RIGID_NS_PER_COLLISION, samples


def simulate_runtime(wildcards):
    """Time limit of one simulate job in minutes: SAFETY x the estimated loop time."""
    _, work_ns, _ = _run_size(wildcards.scene, wildcards.case)
    return max(MIN_RUNTIME, math.ceil((JOB_OVERHEAD_S + SAFETY * work_ns * 1e-9) / 60))


def simulate_mem_mb(wildcards):
    """Memory of one simulate job: the process plus its state and recordings (N-sized
    arrays, up to 64 per particle; per sample, up to 16 scalars and a histogram), twice
    for the copy HDF5 writes."""
    p, _, samples = _run_size(wildcards.scene, wildcards.case)
    data = 8 * (64 * p["N"] + samples * (16 + p["hist_bins"]))
    return BASE_MEM_MB + math.ceil(2 * data / 1e6)
