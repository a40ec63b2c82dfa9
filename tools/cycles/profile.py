#!/usr/bin/env python3
"""profile.py - where a bench case's MIPS instructions go, per function (and per instruction).

    profile.py --plugin build/cycles/cycle_plugin.so [--iters N] [--annotate FUNC] [--callers FUNC]
               [--divides] [--misses] CASE BENCH...

Runs the case twice under qemu with the plugin's profile=FILE, as cycles.py does: X(1) and
X(1+N), and prints (X(1+N) - X(1)) / N per function, i.e. the steady-state instructions of one
iteration, largest first, for the BENCH program that lists CASE. --annotate FUNC also prints
FUNC's disassembly with each instruction's count per iteration; --callers FUNC the calls of FUNC
by caller; --divides the hardware divides by function. Counts are exact and deterministic (cycles.py's runner: env -i, -seed 1).
"""
import argparse
import bisect
import collections
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cycles  # noqa: E402  (the same runner, case list and iteration argument as the table)


def run(runner, binary, case, iters):
    """Per-instruction counts of one run: address -> executions."""
    path = os.path.join(runner.tmpdir, f"prof{iters}.txt")
    try:
        runner.counted(binary, ["run", case, cycles.it(iters)], cache=False, extra=f"profile={path}")
    except cycles.RunError as e:
        sys.exit(str(e))
    counts = {}
    with open(path) as f:
        for line in f:
            a, c = line.split()
            counts[int(a, 16)] = int(c)
    return counts


def run_misses(runner, binary, case, iters):
    """Per-instruction misses of one run (the cache model on): address -> (L1, L2)."""
    path = os.path.join(runner.tmpdir, f"miss{iters}.txt")
    try:
        runner.counted(binary, ["run", case, cycles.it(iters)], cache=True, extra=f"misses={path}")
    except cycles.RunError as e:
        sys.exit(str(e))
    counts = {}
    with open(path) as f:
        for line in f:
            a, l1, l2 = line.split()
            counts[int(a, 16)] = (int(l1), int(l2))
    return counts


def find_binary(runner, binaries, case):
    """The bench program whose case list has CASE."""
    for b in binaries:
        if any(c["case"] == case for c in cycles.list_cases(runner, b)):
            return b
    sys.exit(f"profile.py: no bench program lists a case {case!r} ({' '.join(binaries)})")


def symbols(nm, binary):
    out = subprocess.run([nm, "-n", "--defined-only", binary], stdout=subprocess.PIPE, text=True,
                         check=True).stdout
    addrs, names = [], []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "tTwW":
            addrs.append(int(parts[0], 16))
            names.append(parts[2])
    return addrs, names


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--qemu", default="qemu-mipsel")
    ap.add_argument("--nm", default="mipsel-linux-gnu-nm")
    ap.add_argument("--objdump", default="mipsel-linux-gnu-objdump")
    ap.add_argument("--iters", type=int, default=200)
    ap.add_argument("--annotate", default="")
    ap.add_argument("--callers", default="", help="who calls this function, and how often")
    ap.add_argument("--divides", action="store_true",
                    help="also the hardware divides (div, divu) executed per function")
    ap.add_argument("--misses", action="store_true",
                    help="also the cache misses per function and their estimated cycles")
    ap.add_argument("case")
    ap.add_argument("binaries", nargs="+", help="bench programs: the one that lists CASE is used")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        runner = cycles.Runner(a.qemu, a.plugin, tmp)
        a.binary = find_binary(runner, a.binaries, a.case)
        c1 = run(runner, a.binary, a.case, 1)
        cn = run(runner, a.binary, a.case, 1 + a.iters)
        if a.misses:
            m1 = run_misses(runner, a.binary, a.case, 1)
            mn = run_misses(runner, a.binary, a.case, 1 + a.iters)
    per_insn = {addr: (cn.get(addr, 0) - c1.get(addr, 0)) / a.iters for addr in set(cn) | set(c1)}
    addrs, names = symbols(a.nm, a.binary)
    per_func = collections.Counter()
    for addr, c in per_insn.items():
        i = bisect.bisect_right(addrs, addr) - 1
        per_func[names[i] if i >= 0 else "?"] += c
    total = sum(per_func.values())
    print(f"{a.case}: {total:.1f} instructions per iteration")
    for name, c in per_func.most_common():
        if c >= 0.5:
            print(f"  {c:10.1f}  {100 * c / total:5.1f} %  {name}")
    if a.misses:
        miss_func = collections.defaultdict(lambda: [0.0, 0.0])
        for addr in set(mn) | set(m1):
            i = bisect.bisect_right(addrs, addr) - 1
            f = miss_func[names[i] if i >= 0 else "?"]
            for k in (0, 1):
                f[k] += (mn.get(addr, (0, 0))[k] - m1.get(addr, (0, 0))[k]) / a.iters
        l1c, l2c = cycles.P_L2, cycles.P_MEM  # the table's cycle model
        rows = sorted(miss_func.items(), key=lambda kv: -(l1c * kv[1][0] + l2c * kv[1][1]))
        tot1, tot2 = sum(v[0] for v in miss_func.values()), sum(v[1] for v in miss_func.values())
        print(f"{a.case}: {tot1:.1f} L1 misses, {tot2:.1f} L2 misses per iteration "
              f"({l1c * tot1 + l2c * tot2:.0f} cycles at {l1c} and {l2c})")
        for name, (m1_, m2_) in rows:
            cyc = l1c * m1_ + l2c * m2_
            if cyc >= 50:
                print(f"  {cyc:10.0f} cycles  {m1_:9.1f} L1  {m2_:8.1f} L2  {name}")
    if a.divides:
        dis = subprocess.run([a.objdump, "-d", "--no-show-raw-insn", a.binary], stdout=subprocess.PIPE,
                             text=True, check=True).stdout
        div_func = collections.Counter()
        for line in dis.splitlines():
            parts = line.split()
            if len(parts) >= 2 and parts[1] in ("div", "divu", "ddiv", "ddivu"):
                addr = int(parts[0].rstrip(":"), 16)
                i = bisect.bisect_right(addrs, addr) - 1
                div_func[names[i] if i >= 0 else "?"] += per_insn.get(addr, 0)
        print(f"{a.case}: {sum(div_func.values()):.1f} hardware divides per iteration")
        for name, c in div_func.most_common():
            if c >= 0.5:
                print(f"  {c:10.1f}  {name}")
    if a.callers:
        target = addrs[names.index(a.callers)] if a.callers in names else None
        if target is None:
            sys.exit(f"{a.callers}: no such function")
        dis = subprocess.run([a.objdump, "-d", "--no-show-raw-insn", a.binary], stdout=subprocess.PIPE,
                             text=True, check=True).stdout
        by_caller = collections.Counter()
        for line in dis.splitlines():
            parts = line.split()
            if len(parts) >= 3 and parts[1] in ("jal", "bal") and parts[2].lstrip("0x").lower() == f"{target:x}":
                addr = int(parts[0].rstrip(":"), 16)
                i = bisect.bisect_right(addrs, addr) - 1
                by_caller[names[i]] += per_insn.get(addr, 0)
        print(f"calls of {a.callers} per iteration, by caller:")
        for name, c in by_caller.most_common():
            if c > 0:
                print(f"  {c:10.1f}  {name}")
    if a.annotate:
        dis = subprocess.run([a.objdump, "-d", "--no-show-raw-insn", f"--disassemble={a.annotate}",
                              a.binary], stdout=subprocess.PIPE, text=True, check=True).stdout
        for line in dis.splitlines():
            head = line.strip().split(":", 1)[0]
            try:
                addr = int(head, 16)
            except ValueError:
                print(line)
                continue
            print(f"{per_insn.get(addr, 0):9.1f} {line}")


if __name__ == "__main__":
    main()
