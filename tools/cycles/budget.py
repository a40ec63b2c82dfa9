#!/usr/bin/env python3
"""budget.py - hold `make cycles` to the committed budget table (tests/bench/budget.tsv).

    budget.py [--table tests/bench/budget.tsv] [--json build/cycles/cycles.json]

The table has one row per budget, tab-separated:

    case    figure    budget    why

case names a bench case of cycles.json; figure is `cycles` (steady-state estimated cycles per
unit), `cycles_first` (the first, cold iteration) or `frame_pct` (share of the 19.2 M-cycle
camera frame); budget is the largest figure allowed; why is free text (required when a budget
was raised: say why). Lines starting with # and blank lines are ignored.

Counts are exact and repeatable (cycles.py's runner), so this is a deterministic check, not a
timed one. Every row is checked; a case the table names that cycles.json lacks fails too (a
renamed case must not pass silently). Prints one line per row, `ok budget ...` or
`FAIL budget CASE FIGURE VALUE > BUDGET`, and exits 1 when any row failed, 2 on a bad table.
"""
import argparse
import json
import sys

FIGURES = ("cycles", "cycles_first", "frame_pct")


def read_table(path):
    rows = []
    with open(path) as f:
        for no, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            parts = line.split("\t")
            if len(parts) < 3:
                raise ValueError(f"{path}:{no}: want case<TAB>figure<TAB>budget[<TAB>why]")
            case, figure, budget = parts[0].strip(), parts[1].strip(), parts[2].strip()
            if figure not in FIGURES:
                raise ValueError(f"{path}:{no}: figure {figure!r} is not one of {', '.join(FIGURES)}")
            try:
                limit = float(budget)
            except ValueError:
                raise ValueError(f"{path}:{no}: budget {budget!r} is not a number") from None
            if limit <= 0:
                raise ValueError(f"{path}:{no}: budget must be positive")
            rows.append((no, case, figure, limit))
    if not rows:
        raise ValueError(f"{path}: no budgets")
    return rows


def fmt(figure, v):
    return f"{v:.2f} %" if figure == "frame_pct" else f"{v:,.0f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--table", default="tests/bench/budget.tsv")
    ap.add_argument("--json", default="build/cycles/cycles.json")
    a = ap.parse_args()
    try:
        rows = read_table(a.table)
        with open(a.json) as f:
            results = {r["case"]: r for r in json.load(f)["results"]}
    except (OSError, ValueError, KeyError, json.JSONDecodeError) as e:
        print(f"budget: {e}", file=sys.stderr)
        return 2
    failed = 0
    for no, case, figure, limit in rows:
        r = results.get(case)
        if r is None:
            print(f"FAIL budget {case} {figure}: no such case in {a.json} (table line {no})")
            failed += 1
            continue
        v = float(r[figure])
        if v > limit:
            print(f"FAIL budget {case} {figure} {fmt(figure, v)} > budget {fmt(figure, limit)} "
                  f"({a.table} line {no})")
            failed += 1
        else:
            print(f"ok budget {case} {figure} {fmt(figure, v)} <= {fmt(figure, limit)}")
    print(f"budget: {len(rows) - failed} of {len(rows)} within budget")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
