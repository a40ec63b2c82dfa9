#!/bin/bash
# run.sh PROGRAM... - runs the scenario tests (and the LCM-over-udpm, TEAM_MSG log, kick lab, 3-D walk lab, replay video and camera calibration checks), one line per check,
# then exactly "sim-tests: N passed, N failed"; exits non-zero when anything failed.
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp)
one=$(mktemp)
trap 'rm -f "$out" "$one"' EXIT
for prog in "$@"; do
  "$prog" >"$one" 2>&1
  rc=$?
  if [ "$rc" -ne 0 ] && ! grep -q '^FAIL' "$one"; then
    echo "FAIL $(basename "$prog"): exited with status $rc (crash?)" >>"$one"
    tail -n 5 "$one" | sed 's/^/    /'
  fi
  grep -E '^(ok|FAIL)' "$one" | tee -a "$out"
done
"$here/lcm_udpm.sh" 2>&1 | grep -E '^(ok|FAIL)' | tee -a "$out"
"$here/team_msg_log.sh" 2>&1 | grep -E '^(ok|FAIL)' | tee -a "$out"
"$here/kicklab_trials.sh" 2>&1 | grep -E '^(ok|FAIL)' | tee -a "$out"
"$here/walklab_3d.sh" 2>&1 | grep -E '^(ok|FAIL)' | tee -a "$out"
"$here/replay_video.sh" 2>&1 | grep -E '^(ok|FAIL)' | tee -a "$out"
"$here/camcalib.sh" 2>&1 | grep -E '^(ok|FAIL)' | tee -a "$out"
p=$(grep -c '^ok ' "$out")
f=$(grep -c '^FAIL ' "$out")
echo "sim-tests: $p passed, $f failed"
[ "$f" -eq 0 ]
