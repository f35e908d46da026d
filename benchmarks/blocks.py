"""Where the soft loop's instructions go, instruction by instruction (a script, not a test):

    python benchmarks/blocks.py [--ref REF] [--case 1000:0.2] [--steps 4000] [--listing FILE]

Runs benchmarks/bench_soft.py's case under valgrind's callgrind with a count for every
instruction address, reads the compiled time loop's machine code where numba put it,
disassembles it with objdump and prints the instructions a step grouped by how many times a
step each one runs: once (the per-step bookkeeping), about as often as there are chains or
pairs in contact, or as particles (N / 8 for the contact scan's words, N / 4 for a loop
vectorised 4-wide). `--listing` writes the disassembly with each instruction's executions
per step: two refs' listings side by side show what one executes more (how the back
substitution's per-chain cost was found, docs/numerics.md). The counts are of the code numba
compiles for the CPU valgrind reports (see benchmarks/instructions.py); the first run of a
ref compiles under valgrind, a few minutes. Needs valgrind and objdump.
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

MAX_CODE = 1 << 18  # bytes read from the loop's address on (to the first unmapped page)


def child(ref, N, rho, steps, dump):
    """Run the case (benchmarks/instructions.py's), then write the time loop's code and
    address to dump.bin, dump.addr."""
    import instructions

    kernel = instructions.child(ref, N, rho, steps * N)._kernel
    compiled = kernel.overloads[kernel.signatures[0]]
    addr = compiled.library.get_pointer_to_function(compiled.fndesc.llvm_func_name)
    code = bytearray()
    with open("/proc/self/mem", "rb", buffering=0) as mem:
        while len(code) < MAX_CODE:
            try:
                code += os.pread(mem.fileno(), 4096, addr + len(code))
            except OSError:
                break
    Path(dump + ".bin").write_bytes(code)
    Path(dump + ".addr").write_text(hex(addr))


def executions(callgrind_out):
    """Executions of each instruction address (callgrind --dump-instr=yes: positions
    "instr line", addresses absolute or relative to the line before; the cost line after a
    calls= line is the call's inclusive cost, not the instruction's)."""
    counts, last, skip = Counter(), 0, False
    for line in open(callgrind_out):
        if line.startswith("calls="):
            skip = True
            continue
        if not line[:1] or line[0] not in "0123456789+-*":
            continue
        parts = line.split()
        a = parts[0]
        if a[0] in "+-":
            step = int(a[1:], 0)
            last = last + step if a[0] == "+" else last - step
        elif a != "*":
            last = int(a, 0)
        if skip:
            skip = False
        elif len(parts) > 2:
            counts[last] += int(parts[2])
    return counts


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ref", default="work", help="git ref of the engine (default: the "
                        "working copy)")
    parser.add_argument("--case", default="1000:0.2", help="N:rho (default %(default)s)")
    parser.add_argument("--steps", type=int, default=4000, help="time steps of the run "
                        "(at least 200: T is sampled every 100)")
    parser.add_argument("--listing", help="write the annotated disassembly to this file")
    parser.add_argument("--child", nargs=5, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        ref, N, rho, steps, dump = args.child
        child(ref, int(N), float(rho), int(steps), dump)
        return
    N, rho = args.case.split(":")
    with tempfile.TemporaryDirectory() as tmp:
        dump, out = f"{tmp}/kernel", f"{tmp}/callgrind.out"
        run = [sys.executable, __file__, "--child", args.ref, N, rho]
        # warm-up: numba compiles for valgrind's CPU once, outside the counted run
        subprocess.run(["valgrind", "--tool=none", *run, "200", dump], check=True,
                       capture_output=True)
        subprocess.run(["valgrind", "--tool=callgrind", "--dump-instr=yes",
                        f"--callgrind-out-file={out}", *run, str(args.steps), dump],
                       check=True, capture_output=True)
        base = int(Path(dump + ".addr").read_text(), 16)
        listing = subprocess.run(["objdump", "-D", "-b", "binary", "-mi386:x86-64",
                                  f"--adjust-vma={base:#x}", dump + ".bin"], check=True,
                                 capture_output=True, text=True).stdout
        counts = executions(out)
    rows, by_rate = [], Counter()
    for line in listing.splitlines():
        m = re.match(r"\s*([0-9a-f]+):\s+(?:[0-9a-f]{2} )+\s*(.*)", line)
        if m and counts.get(int(m.group(1), 16)):
            per_step = counts[int(m.group(1), 16)] / args.steps
            rows.append(f"{int(m.group(1), 16) - base:6x} {per_step:9.3f}  {m.group(2)}")
            by_rate[round(per_step)] += per_step
    print(f"soft N={N} rho={rho}, {args.ref}: the time loop's instructions a step "
          f"{sum(by_rate.values()):.1f}; by executions a step (rounded):")
    for rate, total in sorted(by_rate.items()):
        if total >= 1.0:
            print(f"  {rate:6d} x  {total:9.1f}")
    if args.listing:
        Path(args.listing).write_text("offset  per step  instruction\n" + "\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
