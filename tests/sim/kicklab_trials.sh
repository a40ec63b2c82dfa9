#!/bin/bash
# kicklab_trials.sh - the kick lab's procedures (behavior/klab.h, report 6.1 and 6.2) in the
# simulator, a few trials of every kick: each kept, and what the robot measured with its own
# vision and localisation against the simulator's hidden draw for that very trial (columns
# truth_* of tools/kicklab's row, which the robot never sees): the trajectory angle within
# 2 deg (the angle trials' and the distance trials', which fit it too), the distance the ball
# travelled within 10 %. (The library's figures over 40 trials
# are make kick-lab's; here each trial is checked on its own.) Prints "ok NAME" / "FAIL NAME".
set -u
BUILD=${BUILD:-build}
lab="$BUILD/host/bin/kicklab"
scenario=host_sim/scenarios/kicklab.yaml
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for kick in forward head_right head_left hard_head_right hard_head_left; do
  for proc in angle distance; do
    for trial in 0 1 2; do
      if ! "$lab" trial --kick "$kick" --proc "$proc" --trial "$trial" --scenario "$scenario" >>"$out" 2>&1; then
        echo "FAIL kicklab_trial_runs: $kick $proc $trial: $(tail -n 1 "$out")"
        exit 0
      fi
    done
  done
done
/usr/bin/python3 - "$out" <<'PY'
import csv, math, sys
# tools/kicklab/main.c's row: kick,proc,trial,seed,verdict,kept,angle_right_deg,frames,seen,
# speed_mm_s,dist_mm,...,truth_angle_right_deg (18),truth_dist_mm,truth_open_field,
# truth_travel_mm (21),...,angle_verdict (26),angle_kept (27)
rows = list(csv.reader(open(sys.argv[1])))
bad_kept = [r[:3] for r in rows if r[4] != "kept" or r[27] != "1"]
print(("ok" if not bad_kept and len(rows) == 30 else "FAIL") + " kicklab_trials_kept" +
      ("" if not bad_kept and len(rows) == 30 else f": {len(rows)} rows, not kept: {bad_kept}"))
ang = [(r[0], r[1] + " " + r[2], float(r[6]), float(r[18])) for r in rows if r[27] == "1"]
worst_a = max((abs(m - t), k, n) for k, n, m, t in ang) if ang else (math.inf, "", "")
print(("ok" if worst_a[0] <= 2.0 else "FAIL") + " kicklab_angle_matches_each_draw" +
      ("" if worst_a[0] <= 2.0 else f": {worst_a[1]} trial {worst_a[2]} off by {worst_a[0]:.2f} deg"))
dist = [(r[0], r[2], float(r[10]), float(r[21])) for r in rows if r[1] == "distance" and r[4] == "kept"]
worst_d = max((abs(m - t) / t, k, n) for k, n, m, t in dist) if dist else (math.inf, "", "")
print(("ok" if worst_d[0] <= 0.10 else "FAIL") + " kicklab_distance_matches_each_draw" +
      ("" if worst_d[0] <= 0.10 else f": {worst_d[1]} trial {worst_d[2]} off by {100 * worst_d[0]:.1f} %"))
print(f"# {len(ang)} angle trials, worst {worst_a[0]:.2f} deg; {len(dist)} distance trials, worst {100 * worst_d[0]:.1f} %")
PY
