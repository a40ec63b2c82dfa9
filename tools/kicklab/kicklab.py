#!/usr/bin/python3
"""kicklab.py - the kick lab's figures and tables (report Fig. 4) from make kick-lab's files.

    kicklab.py --dir build/kicks [--check]

Reads DIR/trials.csv (every trial, tools/kicklab merge), DIR/kicks.txt (the learned library)
and DIR/truth.csv (the scenario's hidden kick effects). Writes
    DIR/fig4a.png   Fig. 4(a): the angle distributions of the head left, forward and head right
                    kicks, as the robot measured them
    DIR/fig4b.md    Fig. 4(b) as a table: per kick the learned mean angle and distance (with
                    spreads and trials kept / discarded and why) beside the report's values and
                    the simulator's hidden truth; the error budget of the distance trials
The angle is every trial's whose angle fit was kept (column angle_kept): the angle trials' and
the distance trials' (the robot watches its kicked ball roll in both, report 6.1's fit).
--check fails (exit 1) unless every kick's learned mean is within 3 deg of the truth's mean
angle and within 10 % of its mean distance (issue 18), and within 1 deg and 5 % of the means of
the draws its own trials met (the measurement's error alone).
"""
import argparse
import collections
import csv
import os
import statistics
import sys

REPORT = {  # report Fig. 4(b): angle (deg, + = right), distance (mm)
    "forward": (2.1, 2200), "head_right": (72.6, 1640), "head_left": (-70.4, 1640),
    "hard_head_right": (72.6, 3070), "hard_head_left": (-70.4, 3070),
}
KICKS = list(REPORT)


def read_library(path):
    lib = {}
    for line in open(path):
        f = line.split()
        if f and f[0] == "kick":
            lib[f[1]] = [int(x) for x in f[2:8]]
    return lib


def angle_rows(by, k, procs=("angle", "distance")):
    """The trials of kick k whose angle fit was kept, angle trials first (the merge's order)."""
    return [r for proc in procs for r in by[(k, proc)] if r["angle_kept"] == "1"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dir", required=True)
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(os.path.join(a.dir, "trials.csv"))))
    truth = {r["kick"]: r for r in csv.DictReader(open(os.path.join(a.dir, "truth.csv")))}
    lib = read_library(os.path.join(a.dir, "kicks.txt"))
    by = collections.defaultdict(list)
    for r in rows:
        by[(r["kick"], r["proc"])].append(r)

    out = ["# Kick lab: the kick library the robot learned (report Fig. 4(b))", "",
           "Learned by the robot with its own vision and localisation (report 6.1 angle, 6.2 distance; "
           "make kick-lab); the truth is the simulator's hidden draw distribution (the scenario's "
           "`kicks:`), which the firmware never reads. Angles in degrees, + = to the robot's right.", "",
           "| kick | learned angle (sd) | report | truth | learned dist mm (sd) | report | truth | "
           "angle fits kept / discarded (angle + distance trials) | distance trials kept / discarded |",
           "|---|---|---|---|---|---|---|---|---|"]
    fails, meas_fails = [], []
    for k in KICKS:
        e = lib[k]
        t = truth[k]
        ta, td = float(t["angle_right_deg"]), float(t["dist_mm"])
        la, ld = e[0] / 100.0, e[3]

        def tally(procs, kept, verdict):
            rs = [r for proc in procs for r in by[(k, proc)]]
            c = collections.Counter(r[verdict] for r in rs if r[kept] != "1")
            why = ", ".join("%s %d" % kv for kv in sorted(c.items()))
            return "%d / %d%s" % (sum(r[kept] == "1" for r in rs), sum(c.values()), " (%s)" % why if why else "")

        out.append("| %s | %.1f (%.1f) | %.1f | %.1f (%.0f) | %d (%d) | %d | %.0f (%.0f) | %s | %s |" % (
            k, la, e[1] / 100.0, REPORT[k][0], ta, float(t["angle_sigma_deg"]), ld, e[4], REPORT[k][1], td,
            float(t["dist_sigma_mm"]), tally(("angle", "distance"), "angle_kept", "angle_verdict"),
            tally(("distance",), "kept", "verdict")))
        # The measurement alone: the learned mean against the mean of the very draws its trials
        # met (the sampling of 40 draws, sigma / sqrt(40) = 1.6 deg at 10 deg, is not the robot's).
        ka = angle_rows(by, k)
        kd = [r for r in by[(k, "distance")] if r["kept"] == "1"]
        da = statistics.mean(float(r["truth_angle_right_deg"]) for r in ka)
        dd = statistics.mean(float(r["truth_dist_mm"]) for r in kd)
        if abs(la - da) > 1.0 or abs(ld - dd) > 0.05 * dd:
            meas_fails.append("%s: %.2f deg / %d mm against its draws' %.2f / %.0f" % (k, la, ld, da, dd))
        if abs(la - ta) > 3.0:
            fails.append("%s: angle %.2f deg, truth %.2f (more than 3 deg off)" % (k, la, ta))
        if abs(ld - td) > 0.10 * td:
            fails.append("%s: distance %d mm, truth %.0f (more than 10 %% off)" % (k, ld, td))
    out += ["", "Each trial against its own hidden draw (the measurement's own error, not the sampling "
            "of the draws) and, for the distance trials, the error budget from the truth: how far the "
            "robot's believed pose at the kick and its believed final ball were from the true ones.", "",
            "| kick | angle error mean (sd) deg, angle trials | ... distance trials | distance error mean (sd) mm "
            "| pose at the kick off by mm (mean) | final ball off by mm (mean) | trials whose ball met a wall |",
            "|---|---|---|---|---|---|---|"]
    for k in KICKS:
        kd = [r for r in by[(k, "distance")] if r["kept"] == "1"]
        ea = [float(r["angle_right_deg"]) - float(r["truth_angle_right_deg"]) for r in angle_rows(by, k, ("angle",))]
        eda = [float(r["angle_right_deg"]) - float(r["truth_angle_right_deg"])
               for r in angle_rows(by, k, ("distance",))]
        ed = [float(r["dist_mm"]) - float(r["truth_dist_mm"]) for r in kd]

        def ms(v, f):
            return (f + " (" + f + ")") % (statistics.mean(v), statistics.stdev(v)) if len(v) > 1 else "-"

        ie = [float(r["truth_initial_err_mm"]) for r in kd]
        fe = [float(r["truth_final_err_mm"]) for r in kd]
        out.append("| %s | %s | %s | %s | %s | %s | %d |" % (
            k, ms(ea, "%.2f"), ms(eda, "%.2f"), ms(ed, "%.0f"), "%.0f" % statistics.mean(ie) if ie else "-",
            "%.0f" % statistics.mean(fe) if fe else "-", sum(r["truth_open_field"] != "1" for r in kd)))
    out += ["", "Check (issue 18: within 3 deg and 10 %% of the truth's means, every kick): %s" %
            ("passed" if not fails else "FAILED: " + "; ".join(fails)),
            "",
            "Measurement check (the learned means against the means of the hidden draws their own trials "
            "met, within 1 deg and 5 %%): %s" % ("passed" if not meas_fails else "FAILED: " + "; ".join(meas_fails)),
            ""]
    with open(os.path.join(a.dir, "fig4b.md"), "w") as f:
        f.write("\n".join(out))
    print("\n".join(out))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.6))
    bins = list(range(-110, 111, 4))
    for k, c in (("head_left", "tab:blue"), ("forward", "tab:green"), ("head_right", "tab:red")):
        v = [float(r["angle_right_deg"]) for r in angle_rows(by, k)]
        ax.hist(v, bins=bins, color=c, alpha=0.75, label="%s (n = %d, mean %.1f)" % (k, len(v), statistics.mean(v)))
    ax.set_xlabel("ball angle, degrees (+ = to the robot's right)")
    ax.set_ylabel("trials")
    ax.set_title("Fig. 4(a): ball angle distribution, as the robot measured it (kick lab)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.dir, "fig4a.png"), dpi=100)
    if a.check and (fails or meas_fails):
        print("kicklab: check failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
