#!/bin/bash
# camcalib.sh - the camera calibration tool (tools/camcalib, issue 28) in the simulator, against
# the robots' hidden errors (host_sim/camerr, drawn from the seed; `camcalib truth` prints them,
# the fit never sees them):
# - the fitter's camera model projects field points where the simulator's own double chain with
#   the hidden errors does (camcalib project);
# - for two robots of realcam.yaml at seeds other than make camcalib's, the estimate is within
#   0.2 deg of the hidden tilt and pan offsets and mounting angles, and within 1.5 mm of the
#   displacements (the nod offset moved into the mounting, computed here by hand: the chain's
#   Ry(-(nod - o)) = Ry(-nod) Ry(o), so the fit's mounting is Ry(o) R and Ry(o) (L + m) - L),
#   with the residual reported and under 0.6 px;
# - the firmware's own fixed-point camera (vision/cam.c) given the estimated file through the
#   simulator's parser puts field points within 1.5 px of where the true camera draws them, 95 %
#   within 0.5 px, at head angles the calibration did not use (camcalib verify);
# - the simulator refuses a corrupt calibration file named by camera.calib_file with a message
#   naming the file and the key.
# Prints "ok NAME" / "FAIL NAME".
set -u
BUILD=${BUILD:-build}
cc="$BUILD/host/bin/camcalib"
sim="$BUILD/host/bin/cmpack-sim"
scenario=host_sim/scenarios/realcam.yaml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

if "$cc" project --scenario "$scenario" --seed 4 --robot 6 >"$tmp/proj.txt" &&
  "$cc" truth --scenario "$scenario" --seed 4 --robot 6 >"$tmp/proj_truth.txt" &&
  /usr/bin/python3 tools/camcalib/camcalib.py check-model --reference "$tmp/proj.txt" --truth "$tmp/proj_truth.txt" >"$tmp/model.txt"; then
  echo "ok camcalib_model_matches_chain"
else
  echo "FAIL camcalib_model_matches_chain: $(tail -n 1 "$tmp/model.txt" 2>/dev/null)"
fi
sed 's/^/# /' "$tmp/model.txt"

cases="2:3 5:7" # robot:seed; make camcalib calibrates seed 1 (realcam.yaml's)
for c in $cases; do
  r=${c%%:*}
  s=${c##*:}
  if ! "$cc" frames --scenario "$scenario" --seed "$s" --robot "$r" --out "$tmp/frames_$r.txt" ||
    ! "$cc" truth --scenario "$scenario" --seed "$s" --robot "$r" >"$tmp/truth_$r.txt" ||
    ! /usr/bin/python3 tools/camcalib/camcalib.py fit --features "$tmp/frames_$r.txt" --out "$tmp/est_$r.txt" >"$tmp/fit_$r.txt" 2>&1; then
    echo "FAIL camcalib_fit_runs: robot $r seed $s: $(tail -n 1 "$tmp/fit_$r.txt" 2>/dev/null)"
    exit 0
  fi
  sed 's/^/# /' "$tmp/fit_$r.txt"
done
echo "ok camcalib_fit_runs"

/usr/bin/python3 - "$tmp" $cases <<'PY'
import math, sys
import numpy as np

tmp, cases = sys.argv[1], sys.argv[2:]
LENS = np.array([81.06, 0.0, -14.6])  # firmware/vision/cam.h: nod joint to camera, mm


def read(path):
    out = {}
    for line in open(path):
        w = line.split()
        if len(w) == 2 and not w[0].startswith("#"):
            try:
                out[w[0]] = float(w[1])
            except ValueError:
                pass
    return out


def rot(axis, a):
    c, s = math.cos(a), math.sin(a)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


worst_deg, worst_mm, worst_res, msgs = 0.0, 0.0, 0.0, []
for c in cases:
    r = c.split(":")[0]
    t, e = read(f"{tmp}/truth_{r}.txt"), read(f"{tmp}/est_{r}.txt")
    d = math.radians
    o = d(t["nod_offset_deg"])
    m = rot(1, o) @ rot(2, d(t["mount_yaw_deg"])) @ rot(1, d(t["mount_pitch_deg"])) @ rot(0, d(t["mount_roll_deg"]))
    # m = Rz(yaw) Ry(pitch) Rx(roll) of the mounting the fit should find
    want = {"tilt_offset_deg": t["tilt_offset_deg"], "pan_offset_deg": t["pan_offset_deg"],
            "mount_roll_deg": math.degrees(math.atan2(m[2, 1], m[2, 2])),
            "mount_pitch_deg": math.degrees(-math.asin(m[2, 0])),
            "mount_yaw_deg": math.degrees(math.atan2(m[1, 0], m[0, 0]))}
    disp = rot(1, o) @ (LENS + np.array([t["mount_fwd_mm"], t["mount_left_mm"], t["mount_up_mm"]])) - LENS
    for k, v in want.items():
        err = abs(e[k] - v)
        worst_deg = max(worst_deg, err)
        if err > 0.2:
            msgs.append(f"robot {r} {k} {e[k]:.3f} (hidden {v:.3f})")
    for k, v in zip(["mount_fwd_mm", "mount_left_mm", "mount_up_mm"], disp):
        err = abs(e[k] - v)
        worst_mm = max(worst_mm, err)
        if err > 1.5:
            msgs.append(f"robot {r} {k} {e[k]:.3f} (hidden {v:.3f})")
    worst_res = max(worst_res, e.get("residual_px", math.inf))
    if abs(e["nod_offset_deg"]) > 0:
        msgs.append(f"robot {r} nod offset {e['nod_offset_deg']} (the fit holds it at 0)")
ok = not msgs
print(("ok" if ok else "FAIL") + " camcalib_estimate_within_bounds" + ("" if ok else ": " + "; ".join(msgs)))
ok = worst_res < 0.6
print(("ok" if ok else "FAIL") + " camcalib_residual_reported" + ("" if ok else f": residual {worst_res} px"))
print(f"# worst: angles {worst_deg:.3f} deg, displacements {worst_mm:.3f} mm, residual {worst_res:.3f} px")
PY

# The firmware's camera with each estimate, at other head angles (camcalib verify).
vbad=""
for c in $cases; do
  r=${c%%:*}
  s=${c##*:}
  line=$("$cc" verify --scenario "$scenario" --seed "$s" --robot "$r" --calib "$tmp/est_$r.txt" 2>&1)
  echo "# robot $r seed $s: $line"
  read -r p95 mx unc <<<"$(echo "$line" | sed -n 's/.*calibrated median [0-9.]* p95 \([0-9.]*\) max \([0-9.]*\) px; uncalibrated median \([0-9.]*\).*/\1 \2 \3/p')"
  if [ -z "${mx:-}" ] || ! awk -v p="$p95" -v m="$mx" -v u="$unc" 'BEGIN { exit !(p < 0.5 && m < 1.5 && u > 1.0) }'; then
    vbad="$vbad robot $r seed $s: $line;"
  fi
done
if [ -z "$vbad" ]; then echo "ok camcalib_firmware_camera_matches"; else echo "FAIL camcalib_firmware_camera_matches:$vbad"; fi

# A corrupt calibration file stops the simulator with a message (its robot, file, line and key).
printf 'cmpack04-camcalib 1\ntilt_offset_deg 0.5\npan_offset_deg zero\n' >"$tmp/bad_0.txt"
printf 'camera:\n  mount_deg: 0.5\n  calib_file: %s/bad_{robot}.txt\n' "$tmp" >"$tmp/bad.yaml"
if "$sim" --scenario "$tmp/bad.yaml" --duration 1 --quiet --out "$tmp/out" >"$tmp/sim.txt" 2>&1; then
  echo "FAIL camcalib_corrupt_file_refused: the simulator ran"
elif grep -q "bad_0.txt:3: key 'pan_offset_deg'" "$tmp/sim.txt"; then
  echo "ok camcalib_corrupt_file_refused"
  sed 's/^/# /' "$tmp/sim.txt" | head -n 2
else
  echo "FAIL camcalib_corrupt_file_refused: $(head -n 2 "$tmp/sim.txt")"
fi
