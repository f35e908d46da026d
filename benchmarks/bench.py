"""Speed figures of the engines (a script, not a test):

    python benchmarks/bench.py [--engine soft] [--against REF] [--contacts] [--json]

Prints one line per figure, or with --json one JSON list of
{"engine", "N", "case", "ns_per_unit", "unit"} objects for other scripts to compare.
`--against REF` also times the engines as of git REF (benchmarks/gitref.py) in the
same run, case by case, and prints old, new and old / new (the soft engine: in two fresh
processes with the load order swapped, each order's ratio in brackets; see
benchmarks/bench_soft.py). Run it on an otherwise idle machine; every figure is on one core.
"""

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_rigid  # noqa: E402


def contact_report(bench_soft, table):
    print("soft N=1000 gamma=0.001 stochastic: ns per particle-step against the fraction of "
          "pairs in contact")
    print(f"{'rho':>5s} {'contact':>8s} {'old':>7s} {'chains':>7s} {'line':>7s} {'auto':>7s}"
          f" {'old/auto':>9s}")
    for r in table:
        orders = (f"  (new first {r['old_auto_new_first']:.3f}, old first "
                  f"{r['old_auto_old_first']:.3f})" if "old_auto_new_first" in r else "")
        print(f"{r['rho']:5.2f} {r['contact']:8.3f} {r['old']:7.2f} {r['chains']:7.2f} "
              f"{r['line']:7.2f} {r['auto']:7.2f} {r['old'] / r['auto']:9.3f}{orders}")
    print("soft free flight, N=1000, rho=0.2: ns per particle")
    for name, ns in bench_soft.free_flight().items():
        print(f"  {name:24s} {ns:6.2f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--json", action="store_true", help="print one JSON list")
    parser.add_argument("--engine", choices=("rigid", "soft", "all"), default="all")
    parser.add_argument("--against", metavar="REF", help="also time the engines at REF")
    parser.add_argument("--contacts", action="store_true",
                        help="soft: cost against the fraction of pairs in contact, and the "
                             "free-flight parts against a plain x += h * v")
    args = parser.parse_args()
    rows = []
    if args.against:
        import gitref
    if args.engine in ("rigid", "all"):
        rows += bench_rigid.run(gitref.engine_at(args.against, "rigid") if args.against else None)
    if args.engine in ("soft", "all"):
        import bench_soft

        soft_rows, table = bench_soft.rows(args.against, args.contacts and not args.json)
        rows += soft_rows
    if args.json:
        print(json.dumps(rows))
        return
    for r in rows:
        per = r["ns_per_unit"]
        text = f"{per / 1e9:.3f} s" if r["unit"] == "run" else f"{per:.1f} ns/{r['unit']}"
        rate = f"  ({1e3 / per:.1f} M {r['unit']}s/s)" if r["unit"] == "collision" else ""
        if "ns_old" in r:
            text = (f"{r['ns_old']:6.2f} -> {per:6.2f} ns/{r['unit']}  "
                    f"(old/new {r['ratio']:.3f}")
            if "ratio_new_first" in r:
                text += (f"; new first {r['ratio_new_first']:.3f}, "
                         f"old first {r['ratio_old_first']:.3f}")
            text += ")"
        print(f"{r['engine']:6s} N={r['N']:<6d} {r['case']:24s} {text}{rate}")
    if args.contacts and args.engine in ("soft", "all"):
        contact_report(bench_soft, table)


if __name__ == "__main__":
    main()
