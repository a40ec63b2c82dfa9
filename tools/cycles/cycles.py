#!/usr/bin/env python3
"""cycles.py - run ERS-7 bench programs under qemu-mipsel with the counting plugin and print
per-unit instruction counts, cache misses and estimated R7000 cycles.

    cycles.py --plugin build/cycles/cycle_plugin.so --out build/cycles build/bench/bench_*

Protocol (tests/bench/README.md): for each case, three counted runs of the same binary with
the same argv except the zero-padded iteration count:
    X(0)    start-up + setup, no iteration
    X(1)    ... + the first iteration        -> first = X(1) - X(0)   (caches as setup left them)
    X(1+N)  ... + N more iterations          -> steady = (X(1+N) - X(1)) / N
The table shows `steady`: warm caches, the first (colder) iteration excluded. `first` is in
the JSON. Runs use `env -i`, `qemu -seed 1` and fixed argv, so every count is exactly
reproducible; the runner re-runs X(0) once per binary and fails if any counter differs.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

CLOCK_HZ = 576_000_000
FRAME_HZ = 30
FRAME_CYCLES = CLOCK_HZ // FRAME_HZ  # 19.2 M
# Cost model (README): 1 cycle per instruction (single-issue bound of the dual-issue
# in-order RM7000, no stall modelling), + P_L2 per L1 miss (I or D) served by the on-chip L2
# (3-cycle latency + 4 x 64-bit beats for a 32-byte line), + P_MEM per L2 miss (SDRAM).
# Write-backs are not charged (write buffer), only counted. Integer divides (DIV/DIVU) are
# counted apart and charged P_DIV more cycles each: the RM7000's divider is not pipelined and
# takes about 36 cycles for 32 bits (assumed from the RM7000 family's published latencies).
CPI = 1.0
P_L2 = 7
P_MEM = 60
P_DIV = 35
COUNTERS = ["insns", "divs", "ifetch", "l1i_miss", "loads", "stores", "l1d_miss", "l1d_wb", "l2_miss",
            "l2_wb"]
ITER_WIDTH = 10          # iters passed zero-padded to this width
TARGET_INSNS = 4_000_000  # auto N: about this many instructions in the N measured iterations
N_MIN, N_MAX = 4, 1_000_000


class RunError(Exception):
    pass


def est_cycles(c):
    return (CPI * c["insns"] + P_L2 * (c["l1i_miss"] + c["l1d_miss"]) + P_MEM * c["l2_miss"]
            + P_DIV * c.get("divs", 0))


class Runner:
    def __init__(self, qemu, plugin, tmpdir):
        self.qemu = qemu
        self.plugin = plugin
        self.tmpdir = tmpdir

    def counted(self, binary, args, cache=True, extra=""):
        """The counters of one run; `extra` is more plugin options (profile.py: profile=FILE)."""
        fd, out = tempfile.mkstemp(prefix="c", suffix=".txt", dir=self.tmpdir)
        os.close(fd)
        plug = f"{self.plugin},out={out}" + ("" if cache else ",cache=off") + (f",{extra}" if extra else "")
        cmd = ["env", "-i", self.qemu, "-seed", "1", "-plugin", plug, binary] + list(args)
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise RunError(f"{' '.join(cmd)}: exit {r.returncode}\n{r.stderr.strip()}")
        counts = {}
        with open(out) as f:
            for line in f:
                k, _, v = line.strip().partition("=")
                if k in COUNTERS:
                    counts[k] = int(v)
        os.unlink(out)
        missing = [k for k in COUNTERS if k not in counts]
        if missing:
            raise RunError(f"{binary}: plugin output lacks {missing}")
        return counts

    def plain(self, binary, args):
        cmd = ["env", "-i", self.qemu, binary] + list(args)
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise RunError(f"{' '.join(cmd)}: exit {r.returncode}\n{r.stderr.strip()}")
        return r.stdout


def list_cases(runner, binary):
    cases = []
    for line in runner.plain(binary, ["list"]).splitlines():
        f = line.split()
        if len(f) != 6:
            raise RunError(f"{binary} list: bad line {line!r}")
        cases.append({"case": f[0], "unit": f[1], "iters": int(f[2]), "per": int(f[3]),
                      "per_unit": None if f[4] == "-" else f[4], "rate_hz": int(f[5])})
    return cases


def it(n):
    return str(n).zfill(ITER_WIDTH)


def measure(runner, binary, case, n_override):
    name = case["case"]
    x0 = runner.counted(binary, ["run", name, it(0)])
    x1 = runner.counted(binary, ["run", name, it(1)])
    first = {k: x1[k] - x0[k] for k in COUNTERS}
    if n_override:
        n = n_override
    elif case["iters"]:
        n = case["iters"]
    else:
        n = max(N_MIN, min(N_MAX, math.ceil(TARGET_INSNS / max(first["insns"], 1))))
    xn = runner.counted(binary, ["run", name, it(1 + n)])
    diff = {k: xn[k] - x1[k] for k in COUNTERS}
    steady = {k: diff[k] / n for k in COUNTERS}
    cyc = est_cycles(steady)
    per = case["per"]
    res = dict(case)
    res.update({
        "n": n,
        "steady": steady,
        "first": first,
        "totals": {"x0": x0, "x1": x1, "x1_plus_n": xn},
        "uniform": diff["insns"] % n == 0,
        "cycles": cyc,
        "cycles_first": est_cycles(first),
        "cycles_per_item": cyc / per if per else None,
        "insns_per_item": steady["insns"] / per if per else None,
        "frame_pct": 100.0 * cyc / FRAME_CYCLES,
        "cpu_pct": 100.0 * cyc * case["rate_hz"] / CLOCK_HZ if case["rate_hz"] else None,
    })
    return res, x0


def fmt_num(v):
    if v is None:
        return "-"
    if abs(v - round(v)) < 1e-9:
        return f"{int(round(v))}"
    if abs(v) >= 1000:
        return f"{v:.0f}"
    if abs(v) >= 10:
        return f"{v:.1f}"
    return f"{v:.2f}"


def fmt_pct(v):
    if v is None:
        return "-"
    if v >= 10:
        return f"{v:.1f}"
    if v >= 0.01:
        return f"{v:.2f}"
    return f"{v:.4f}"


def print_table(results, out=sys.stdout):
    print(f"ERS-7 cycle estimate: cycles = {CPI:g} x insns + {P_L2} x (L1I+L1D misses) + "
          f"{P_MEM} x L2 misses + {P_DIV} x divides; frame budget {FRAME_CYCLES / 1e6:.1f} M cycles "
          f"({CLOCK_HZ / 1e6:.0f} MHz / {FRAME_HZ} fps)", file=out)
    print("steady state per unit: (X(1+N) - X(1)) / N, warm caches; L1 16K+16K 4-way, "
          "L2 256K 4-way, 32 B lines, LRU, write-back write-allocate", file=out)
    hdr = ["bench", "case", "unit", "N", "insns", "div", "L1I", "L1D", "L2", "est.cycles", "%frame",
           "%cpu@Hz", "per item"]
    rows = []
    for r in results:
        s = r["steady"]
        item = "-"
        if r["per"]:
            item = f"{fmt_num(r['cycles_per_item'])} cyc/{r['per_unit'] or 'item'}"
        cpu = "-"
        if r["rate_hz"]:
            cpu = f"{fmt_pct(r['cpu_pct'])}@{r['rate_hz']}"
        flag = "" if r["uniform"] else "~"
        rows.append([r["bench"], r["case"], r["unit"], str(r["n"]), flag + fmt_num(s["insns"]),
                     fmt_num(s.get("divs", 0)), fmt_num(s["l1i_miss"]), fmt_num(s["l1d_miss"]), fmt_num(s["l2_miss"]),
                     fmt_num(r["cycles"]), fmt_pct(r["frame_pct"]), cpu, item])
    widths = [max(len(h), *(len(row[i]) for row in rows)) if rows else len(h)
              for i, h in enumerate(hdr)]
    left = {0, 1, 2, 12}

    def line(cells):
        return "  ".join(c.ljust(widths[i]) if i in left else c.rjust(widths[i])
                         for i, c in enumerate(cells)).rstrip()
    print(line(hdr), file=out)
    print(line(["-" * w for w in widths]), file=out)
    for row in rows:
        print(line(row), file=out)
    if any(not r["uniform"] for r in results):
        print("~ = instruction count differs between iterations (data-dependent work); "
              "figure is the mean over N", file=out)


def write_files(results, outdir, deterministic):
    os.makedirs(outdir, exist_ok=True)
    model = {"clock_hz": CLOCK_HZ, "frame_hz": FRAME_HZ, "frame_cycles": FRAME_CYCLES,
             "cpi": CPI, "l1_miss_l2_hit_cycles": P_L2, "l2_miss_cycles": P_MEM, "div_extra_cycles": P_DIV,
             "caches": "L1I 16KB 4-way, L1D 16KB 4-way, L2 256KB 4-way unified, 32B lines, "
                       "LRU, write-back write-allocate, non-inclusive, virtually indexed",
             "method": "steady = (X(1+N) - X(1)) / N (warm caches); first = X(1) - X(0)"}
    with open(os.path.join(outdir, "cycles.json"), "w") as f:
        json.dump({"model": model, "deterministic": deterministic, "results": results}, f,
                  indent=1, sort_keys=True)
        f.write("\n")
    cols = ["bench", "case", "unit", "n", "per", "per_unit", "rate_hz"]
    with open(os.path.join(outdir, "cycles.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols + [f"{k}_per_unit" for k in COUNTERS] +
                   ["est_cycles", "frame_pct", "cpu_pct", "cycles_per_item", "uniform"] +
                   [f"first_{k}" for k in COUNTERS] + ["first_est_cycles"])
        for r in results:
            w.writerow([r[c] if r[c] is not None else "" for c in cols] +
                       [repr(r["steady"][k]) for k in COUNTERS] +
                       [repr(r["cycles"]), repr(r["frame_pct"]),
                        "" if r["cpu_pct"] is None else repr(r["cpu_pct"]),
                        "" if r["cycles_per_item"] is None else repr(r["cycles_per_item"]),
                        int(r["uniform"])] +
                       [r["first"][k] for k in COUNTERS] + [repr(r["cycles_first"])])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--qemu", default="qemu-mipsel")
    ap.add_argument("--out", default="build/cycles", help="directory for cycles.json/.csv")
    ap.add_argument("--iters", type=int, default=0, help="force N for every case")
    ap.add_argument("--cases", default="", help="regex on bench/case")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("binaries", nargs="*")
    a = ap.parse_args()

    qemu = shutil.which(a.qemu)
    if not qemu:
        sys.exit(f"cycles: {a.qemu} not found")
    plugin = os.path.abspath(a.plugin)
    if "," in plugin or not os.path.exists(plugin):
        sys.exit(f"cycles: bad plugin path {plugin}")
    os.makedirs(a.out, exist_ok=True)
    tmpdir = tempfile.mkdtemp(prefix="run.", dir=os.path.abspath(a.out))
    if "," in tmpdir:
        sys.exit("cycles: output directory path must not contain ','")
    runner = Runner(qemu, plugin, tmpdir)
    pat = re.compile(a.cases) if a.cases else None

    jobs = []
    for b in a.binaries:
        bench = os.path.basename(b)
        bench = bench[len("bench_"):] if bench.startswith("bench_") else bench
        for c in list_cases(runner, b):
            if pat and not pat.search(f"{bench}/{c['case']}"):
                continue
            c["bench"] = bench
            c["binary"] = b
            jobs.append(c)
    if not jobs:
        print("cycles: no benchmark cases (add tests/bench/bench_<name>.c)")
        write_files([], a.out, True)
        shutil.rmtree(tmpdir, ignore_errors=True)
        return 0

    ok = True
    results = [None] * len(jobs)
    x0s = [None] * len(jobs)
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
            futs = {ex.submit(measure, runner, j["binary"], j, a.iters): i
                    for i, j in enumerate(jobs)}
            # determinism: X(0) of the first case of every binary, run again
            firsts = {}
            for i, j in enumerate(jobs):
                firsts.setdefault(j["binary"], i)
            again = {i: ex.submit(runner.counted, jobs[i]["binary"],
                                  ["run", jobs[i]["case"], it(0)]) for i in firsts.values()}
            for f in concurrent.futures.as_completed(futs):
                i = futs[f]
                results[i], x0s[i] = f.result()
            for i, f in again.items():
                if f.result() != x0s[i]:
                    ok = False
                    print(f"cycles: NOT DETERMINISTIC: {jobs[i]['binary']} run "
                          f"{jobs[i]['case']} 0 gave {x0s[i]} then {f.result()}",
                          file=sys.stderr)
    except RunError as e:
        shutil.rmtree(tmpdir, ignore_errors=True)
        sys.exit(f"cycles: {e}")
    shutil.rmtree(tmpdir, ignore_errors=True)
    for r in results:
        r.pop("binary", None)
    print_table(results)
    write_files(results, a.out, ok)
    print(f"cycles: wrote {os.path.join(a.out, 'cycles.json')} and cycles.csv; "
          f"determinism check ({len(again)} binaries): {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
