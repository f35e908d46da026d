"""What a whole profile costs (a script, not a test).

    python benchmarks/pipeline_cost.py results/quick              # measured
    python benchmarks/pipeline_cost.py results/quick --predict paper

Measured: from the Snakemake benchmark TSVs of a finished results folder, the CPU seconds
of every job, their sum, the five slowest jobs and the makespan of those CPU times on
`--cores` cores (longest job first onto the least loaded core: what an idle machine
could do, start-up included; Snakemake's "Elapsed time" is the real figure).
Predicted: each simulate job's CPU seconds per unit of work (granular1d.cost.work_estimate:
particle-steps or collisions) measured in that folder's run files, per scene and case,
times the other fidelity's work; aggregation jobs as measured. Adaptive soft runs and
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

from granular1d import cost, scenes  # noqa: E402
from granular1d.runner import check_params  # noqa: E402


def measured_jobs(results):
    """{job name: CPU seconds} from benchmarks/**/*.tsv."""
    jobs = {}
    for tsv in sorted((results / "benchmarks").rglob("*.tsv")):
        row = next(csv.DictReader(tsv.open(), delimiter="\t"))
        jobs[str(tsv.relative_to(results / "benchmarks").with_suffix(""))] = float(row["cpu_time"])
    return jobs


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
    return cost.work_estimate(s["engine"], p)[2], s["replicas"]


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
    print(f"{what}: {len(jobs)} jobs, {total:.0f} CPU s, makespan on {args.cores} cores "
          f"{makespan(jobs.values(), args.cores):.0f} s")
    print("five slowest jobs (CPU s):")
    for job, s in sorted(jobs.items(), key=lambda kv: -kv[1])[:5]:
        print(f"  {s:8.1f}  {job}")
    by_rule = {}
    for job, s in jobs.items():
        key = "/".join(job.split("/")[:2]) if job.startswith("simulate/") else job.split("/")[0]
        by_rule[key] = by_rule.get(key, 0.0) + s
    print("by rule / scene (CPU s):")
    for key, s in sorted(by_rule.items(), key=lambda kv: -kv[1])[:12]:
        print(f"  {s:8.1f}  {key}")


if __name__ == "__main__":
    main()
