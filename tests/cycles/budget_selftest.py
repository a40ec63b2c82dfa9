#!/usr/bin/env python3
"""budget_selftest.py - tools/cycles/budget.py refuses what it must (run by make test, phase 5).

    budget_selftest.py --table tests/bench/budget.tsv --work DIR

From the committed table it writes cycles.json files of its own (no bench is run): every figure
exactly at its budget (must pass), one figure planted one unit over its budget for every row in
turn (must fail, naming the case, the figure, the value and the budget), a case missing (must
fail), and a table with a bad row (must exit 2). One PASS / FAIL line per check.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
BUDGET = os.path.join(HERE, "..", "..", "tools", "cycles", "budget.py")
sys.path.insert(0, os.path.dirname(BUDGET))
import budget  # noqa: E402


def write_json(path, values):
    """values: case -> {figure: value}; every figure budget.py reads is present."""
    results = []
    for case, figs in values.items():
        r = {"case": case, "bench": "selftest", "cycles": 1.0, "cycles_first": 1.0, "frame_pct": 0.0}
        r.update(figs)
        results.append(r)
    with open(path, "w") as f:
        json.dump({"results": results}, f)


def run(table, js):
    p = subprocess.run([sys.executable, BUDGET, "--table", table, "--json", js], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--table", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    rows = budget.read_table(a.table)
    at = {}
    for _, case, figure, limit in rows:
        at.setdefault(case, {})[figure] = limit
    bad = 0

    def check(name, ok, out):
        nonlocal bad
        print(("PASS " if ok else "FAIL ") + name)
        if not ok:
            bad += 1
            print("    " + out.replace("\n", "\n    "))

    js = os.path.join(a.work, "at_budget.json")
    write_json(js, at)
    rc, out = run(a.table, js)
    check("budget: every figure at its budget passes", rc == 0, out)

    for _, case, figure, limit in rows:
        over = {c: dict(f) for c, f in at.items()}
        over[case][figure] = limit + (0.01 if figure == "frame_pct" else 1.0)
        js = os.path.join(a.work, "over.json")
        write_json(js, over)
        rc, out = run(a.table, js)
        fails = [ln for ln in out.splitlines() if ln.startswith("FAIL")]
        named = (len(fails) == 1 and f" {case} {figure} " in fails[0] and budget.fmt(figure, limit) in fails[0]
                 and budget.fmt(figure, over[case][figure]) in fails[0])
        check(f"budget: {case} {figure} planted over budget fails and is named", rc == 1 and named, out)

    missing = {c: f for c, f in at.items() if c != rows[0][1]}
    js = os.path.join(a.work, "missing.json")
    write_json(js, missing)
    rc, out = run(a.table, js)
    check(f"budget: a case missing from cycles.json ({rows[0][1]}) fails", rc == 1 and rows[0][1] in out, out)

    tbl = os.path.join(a.work, "bad.tsv")
    with open(tbl, "w") as f:
        f.write("robot_frame\tcycles\tlots\twhy\n")
    rc, out = run(tbl, os.path.join(a.work, "at_budget.json"))
    check("budget: a budget that is not a number is refused (exit 2)", rc == 2, out)

    print(f"budget selftest: {2 + len(rows) + 1 - bad} passed, {bad} failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
