"""What a whole profile costs (a script, not a test).

    python benchmarks/pipeline_cost.py results/quick              # measured
    python benchmarks/pipeline_cost.py results/quick --predict paper

Measured: from the Snakemake benchmark TSVs of a finished results folder, the wall seconds
of every job (the TSV's `s`: exact, start-up included), their sum, the five slowest jobs and
the makespan of those times on `--cores` cores (longest job first onto the least loaded
core; Snakemake's "Elapsed time" is the real figure), and the engines' own CPU seconds
(the run files' cpu_s). The TSV's `cpu_time` is not used: Snakemake samples it every
0.5 s, then every 30 s, and misses the last interval (a 90 s job shows ~70 s).
Predicted: each simulate job's CPU seconds per unit of work (granular1d.engine.cost.work_estimate:
particle-steps or collisions) measured in that folder's run files, per scene and case,
times the other fidelity's work (a case whose replicas run in one job, `one_job_per_case`:
one job of their sum); aggregation jobs as measured. Adaptive soft runs and
cooling rigid runs are bounded above by the work estimate, so the prediction is rough
(say so beside any figure taken from it).
"""

import argparse
import csv
import heapq
import sys
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from granular1d.engine import cost  # noqa: E402
from granular1d.pipeline import scenes  # noqa: E402
from granular1d.engine.runner import check_params  # noqa: E402


def measured_jobs(results):
    """{job name: wall seconds} from benchmarks/**/*.tsv."""
    jobs = {}
    for tsv in sorted((results / "benchmarks").rglob("*.tsv")):
        row = next(csv.DictReader(tsv.open(), delimiter="\t"))
        jobs[str(tsv.relative_to(results / "benchmarks").with_suffix(""))] = float(row["s"])
    return jobs


def engine_cpu(results):
    """Sum of the engines' CPU seconds over the run files (the simulations alone)."""
    total = 0.0
    for run in (results / "runs").rglob("seed*.h5"):
        with h5py.File(run) as f:
            total += float(f.attrs["cpu_s"])
    return total


def makespan(seconds, cores):
    """Longest-processing-time-first schedule of independent jobs on `cores` cores."""
    load = [0.0] * cores
    for s in sorted(seconds, reverse=True):
        heapq.heapreplace(load, load[0] + s)
    return max(load)


def units(config, scene, case, fidelity):
    s = scenes.scene(config, scene, fidelity)
    p = check_params(s["engine"], scenes.run_params(config, scene, case, fidelity),
                     s.get("observables", []))
    return cost.work_estimate(s["engine"], p)[2], scenes.case_replicas(config, scene, case,
                                                                       fidelity)


def predict(results, config, fidelity, jobs):
    """{job: predicted CPU s} for `fidelity` from the measured folder `results`."""
    measured_fidelity = results.name
    out = {}
    for job, cpu in jobs.items():
        if not job.startswith("simulate/"):
            out[job] = cpu
    per_unit = {}
    for run in (results / "runs").rglob("seed*.h5"):
        scene, case = run.parent.parent.name, run.parent.name
        if scene not in config["scenes"]:
            continue
        with h5py.File(run) as f:
            cpu = float(f.attrs["cpu_s"])
        u, _ = units(config, scene, case, measured_fidelity)
        per_unit.setdefault((scene, case), []).append(cpu / u)
    for (scene, case), rates in per_unit.items():
        u, replicas = units(config, scene, case, fidelity)
        rate = sum(rates) / len(rates)
        if case in scenes.grouped_cases(config, scene):  # one job runs every replica
            out[f"simulate/{scene}/{case}/seeds0-{replicas - 1}"] = rate * u * replicas
            continue
        for seed in range(replicas):
            out[f"simulate/{scene}/{case}/seed{seed}"] = rate * u
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", type=Path, help="a finished results/{fidelity} folder")
    parser.add_argument("--predict", metavar="FIDELITY", help="predict this fidelity instead")
    parser.add_argument("--cores", type=int, default=2)
    args = parser.parse_args()
    jobs = measured_jobs(args.results)
    what = f"measured in {args.results}"
    if args.predict:
        config = scenes.load_config(ROOT / "config/config.yaml")
        jobs = predict(args.results, config, args.predict, jobs)
        what = f"PREDICTED for {args.predict} from {args.results} (rough: see docstring)"
    total = sum(jobs.values())
    print(f"{what}: {len(jobs)} jobs, {total:.0f} s of job time, makespan on {args.cores} "
          f"cores {makespan(jobs.values(), args.cores):.0f} s")
    if not args.predict:
        print(f"engines' CPU (run files' cpu_s): {engine_cpu(args.results):.0f} s")
    print("five slowest jobs (s):")
    for job, s in sorted(jobs.items(), key=lambda kv: -kv[1])[:5]:
        print(f"  {s:8.1f}  {job}")
    by_rule = {}
    for job, s in jobs.items():
        key = "/".join(job.split("/")[:2]) if job.startswith("simulate/") else job.split("/")[0]
        by_rule[key] = by_rule.get(key, 0.0) + s
    print("by rule / scene (s):")
    for key, s in sorted(by_rule.items(), key=lambda kv: -kv[1])[:12]:
        print(f"  {s:8.1f}  {key}")


if __name__ == "__main__":
    main()
