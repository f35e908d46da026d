"""Speed figures of the engines (a script, not a test): `python benchmarks/bench.py [--json]`.

Prints one line per figure, or with --json one JSON list of
{"engine", "N", "case", "ns_per_unit", "unit"} objects for other scripts to compare.
Run it on an otherwise idle machine; every figure is on one core.
"""

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_rigid  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--json", action="store_true", help="print one JSON list")
    parser.add_argument("--engine", choices=("rigid", "soft", "all"), default="all")
    args = parser.parse_args()
    rows = []
    if args.engine in ("rigid", "all"):
        rows += bench_rigid.run()
    if args.engine in ("soft", "all"):
        import bench_soft

        rows += bench_soft.rows()
    if args.json:
        print(json.dumps(rows))
        return
    for r in rows:
        per = r["ns_per_unit"]
        text = f"{per / 1e9:.3f} s" if r["unit"] == "run" else f"{per:.1f} ns/{r['unit']}"
        rate = f"  ({1e3 / per:.1f} M {r['unit']}s/s)" if r["unit"] == "collision" else ""
        print(f"{r['engine']:6s} N={r['N']:<6d} {r['case']:24s} {text}{rate}")


if __name__ == "__main__":
    main()
