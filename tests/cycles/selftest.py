#!/usr/bin/env python3
"""selftest.py - checks the cycle counter plugin against hand-counted MIPS programs.

    selftest.py --plugin build/cycles/cycle_plugin.so --cc mipsel-linux-gnu-gcc --work DIR

count_loop.S: insns = 6 + 4*K (hand count in the file), checked exactly for several K, with
the cache model on and off, and the per-iteration difference = 4.
stride.S: insns = 7 + PASSES*(7 + 4*NLINES) and the cache counts derived in the file (fits in
L1D / 4 lines in a 4-way set / 5 lines thrash the set / 5 lines thrash an L2 set / dirty
write-backs). The profile=FILE output is checked on count_loop too. Prints one line per check ('ok' or 'FAIL') and a PASS/FAIL summary; exit 1 on any failure.
"""
import argparse
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FLAGS = ["-mabi=32", "-march=mips4", "-mno-abicalls", "-fno-pic", "-nostdlib", "-static",
         "-Wl,-e,_start", "-Wl,--build-id=none"]

failures = 0
checks = 0


def check(what, got, want):
    global failures, checks
    checks += 1
    ok = got == want
    if not ok:
        failures += 1
    # one line per check; only failures and the summary say PASS/FAIL (make test greps those)
    print(f"{'  ok' if ok else 'FAIL'}  {what}: measured {got}, hand count {want}")


def build(cc, src, out, defs):
    cmd = [cc] + FLAGS + [f"-D{k}={v}" for k, v in defs.items()] + ["-o", out, src]
    subprocess.run(cmd, check=True)


def run(qemu, plugin, prog, work, cache=True):
    out = os.path.join(work, "counts.txt")
    if os.path.exists(out):
        os.unlink(out)
    plug = f"{plugin},out={out}" + ("" if cache else ",cache=off")
    r = subprocess.run(["env", "-i", qemu, "-seed", "1", "-plugin", plug, prog],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL  {prog}: exit {r.returncode}: {r.stderr.strip()}")
    c = {}
    with open(out) as f:
        for line in f:
            k, _, v = line.strip().partition("=")
            if v.isdigit():
                c[k] = int(v)
    return c


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--cc", default="mipsel-linux-gnu-gcc")
    ap.add_argument("--qemu", default="qemu-mipsel")
    ap.add_argument("--work", default="build/cycles/selftest")
    a = ap.parse_args()
    qemu = shutil.which(a.qemu) or sys.exit(f"FAIL  {a.qemu} not found")
    plugin = os.path.abspath(a.plugin)
    work = os.path.abspath(a.work)
    os.makedirs(work, exist_ok=True)

    # --- exact instruction counts: count_loop.S, insns = 6 + 4*K
    loop_src = os.path.join(HERE, "count_loop.S")
    got = {}
    for k in (1, 1000, 100000):
        prog = os.path.join(work, f"count_loop_{k}")
        build(a.cc, loop_src, prog, {"K": k})
        c = run(qemu, plugin, prog, work)
        got[k] = c["insns"]
        check(f"count_loop K={k} insns", c["insns"], 6 + 4 * k)
        check(f"count_loop K={k} insns with cache=off", run(qemu, plugin, prog, work, False)["insns"],
              6 + 4 * k)
        check(f"count_loop K={k} l1i_miss (40 B of code from a 32 B boundary = 2 lines)",
              c["l1i_miss"], 2)
        check(f"count_loop K={k} loads+stores", c["loads"] + c["stores"], 0)
    check("count_loop per-iteration difference (X(100000)-X(1000))/99000",
          (got[100000] - got[1000]) / 99000, 4.0)
    prog = os.path.join(work, "count_loop_1000")
    check("count_loop K=1000 run twice: identical counters", run(qemu, plugin, prog, work),
          run(qemu, plugin, prog, work))

    # --- profile=FILE: per-instruction counts of count_loop K=1000, in address order, are the
    # hand counts 1 1 1 K K K K 1 1 1 (the syscall's count is taken before it exits)
    prof = os.path.join(work, "profile.txt")
    if os.path.exists(prof):
        os.unlink(prof)
    r = subprocess.run(["env", "-i", qemu, "-seed", "1", "-plugin", f"{plugin},profile={prof}", prog],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL  profile run: exit {r.returncode}: {r.stderr.strip()}")
    with open(prof) as f:
        rows = sorted((int(a, 16), int(c)) for a, c in (line.split() for line in f))
    check("count_loop K=1000 profile: counts per instruction in address order", [c for _, c in rows],
          [1, 1, 1, 1000, 1000, 1000, 1000, 1, 1, 1])
    check("count_loop K=1000 profile: consecutive addresses", [b - a for (a, _), (b, _) in zip(rows, rows[1:])],
          [4] * 9)

    # --- divide count: div_loop.S, insns = 6 + 4*K, divs = K; count_loop has none
    div_src = os.path.join(HERE, "div_loop.S")
    for k in (1, 5000):
        prog = os.path.join(work, f"div_loop_{k}")
        build(a.cc, div_src, prog, {"K": k})
        c = run(qemu, plugin, prog, work)
        check(f"div_loop K={k} insns", c["insns"], 6 + 4 * k)
        check(f"div_loop K={k} divs", c["divs"], k)
    check("count_loop K=1000 divs", run(qemu, plugin, os.path.join(work, "count_loop_1000"), work)["divs"], 0)

    # --- cache model: stride.S (see the table in the file)
    stride_src = os.path.join(HERE, "stride.S")
    P = 10
    cases = [
        # name, defs, expected counters
        ("fits L1D: 256 lines x 32 B, 4 passes", dict(STRIDE=32, NLINES=256, PASSES=4, STORE=0),
         dict(loads=1024, l1d_miss=256, l2_miss=256 + 3, l1i_miss=3, l1d_wb=0)),
        ("32 KB sequential, 3 passes (> L1D, < L2)", dict(STRIDE=32, NLINES=1024, PASSES=3, STORE=0),
         dict(loads=3072, l1d_miss=3072, l2_miss=1024 + 3, l1i_miss=3)),
        ("4 lines in one L1D set (4-way: fits)", dict(STRIDE=4096, NLINES=4, PASSES=P, STORE=0),
         dict(loads=4 * P, l1d_miss=4, l2_miss=4 + 3, l1i_miss=3)),
        ("5 lines in one L1D set (LRU thrash)", dict(STRIDE=4096, NLINES=5, PASSES=P, STORE=0),
         dict(loads=5 * P, l1d_miss=5 * P, l2_miss=5 + 3, l1i_miss=3)),
        ("5 lines in one L2 set (L2 thrash)", dict(STRIDE=65536, NLINES=5, PASSES=P, STORE=0),
         dict(loads=5 * P, l1d_miss=5 * P, l2_miss=5 * P + 3, l1i_miss=3)),
        ("5 dirty lines in one L1D set (write-back)", dict(STRIDE=4096, NLINES=5, PASSES=P, STORE=1),
         dict(stores=5 * P, loads=0, l1d_miss=5 * P, l1d_wb=5 * P - 4, l2_miss=5 + 3, l2_wb=0)),
    ]
    for name, defs, want in cases:
        tag = "_".join(f"{k}{v}" for k, v in defs.items())
        prog = os.path.join(work, f"stride_{tag}")
        build(a.cc, stride_src, prog, defs)
        c = run(qemu, plugin, prog, work)
        check(f"stride [{name}] insns", c["insns"],
              7 + defs["PASSES"] * (7 + 4 * defs["NLINES"]))
        for k, v in want.items():
            check(f"stride [{name}] {k}", c[k], v)

    print(f"{'PASS' if failures == 0 else 'FAIL'}: cycle counter self-test, "
          f"{checks - failures}/{checks} checks")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
