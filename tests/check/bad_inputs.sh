#!/bin/bash
# bad_inputs.sh - every bad input is named: the simulator and the tools refuse it with a
# message saying what and where, exit non-zero, and leave nothing behind; every program has
# --help. One line per check ("ok NAME" / "FAIL NAME: why"), exit status 1 if any failed.
# BIN (default build/host/bin) selects the programs, so the same checks run on any build.
set -u
BIN=${BIN:-${BUILD:-build}/host/bin}
SIM=$BIN/cmpack-sim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

ok() { echo "ok $1"; }
bad() { echo "FAIL $1: $2"; fails=$((fails + 1)); }

# expect NAME RC_WANTED PATTERN CMD... : CMD exits RC_WANTED (any non-zero for "nz") and its
# stderr matches PATTERN (grep -E); a signal (rc >= 128) always fails.
expect() {
  local name=$1 want=$2 pat=$3; shift 3
  timeout 20 "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -ge 124 ]; then
    bad "$name" "exit $rc (signal or timeout): $(head -c 200 "$tmp/err")"
  elif [ "$want" = nz ] && [ "$rc" -eq 0 ]; then
    bad "$name" "exit 0, expected a refusal"
  elif [ "$want" != nz ] && [ "$rc" -ne "$want" ]; then
    bad "$name" "exit $rc, expected $want: $(head -c 200 "$tmp/err")"
  elif ! grep -qE -- "$pat" "$tmp/err"; then
    bad "$name" "message does not match /$pat/: $(head -c 200 "$tmp/err")"
  else
    ok "$name"
  fi
}

# --- numbers from the user -------------------------------------------------------------------
printf 'measured_forward_speed_mm_s nan\n' >"$tmp/nan_gait.txt"
expect sim_gait_nan 2 "measured_forward_speed_mm_s 'nan' is not a finite number" \
  "$SIM" --gait "$tmp/nan_gait.txt" --duration 0.1 --quiet --no-render
printf 'measured_forward_speed_mm_s 5000\n' >"$tmp/fast_gait.txt"
expect sim_gait_out_of_range 2 "out of range" "$SIM" --gait "$tmp/fast_gait.txt" --duration 0.1 --quiet
expect sim_gait_missing 2 "$tmp/none.txt: No such file" "$SIM" --gait "$tmp/none.txt" --duration 0.1 --quiet
for d in nan inf 1e300 -1 12x; do
  expect "sim_duration_$d" 2 "--duration" "$SIM" --duration "$d" --quiet --no-render
done
expect sim_seed_overflow 2 "--seed" "$SIM" --seed 99999999999999999999999 --duration 0.1 --quiet
for t in 0 65 1.5 nan; do
  expect "sim_threads_$t" 2 "--threads" "$SIM" --threads "$t" --duration 0.1 --quiet
done

# --- colour tables: which file and why ---------------------------------------------------------
table=data/tables/default.cmvt
head -c 1000 "$table" >"$tmp/short.cmvt"
expect table_truncated 2 "short.cmvt: colour table refused: shorter than" \
  "$SIM" --color-table "$tmp/short.cmvt" --duration 0.1 --quiet
# One cell byte flipped (offset 12 + 16 * 9 names + 100): only the CRC can notice.
cp "$table" "$tmp/crc.cmvt"
printf '\x07' | dd of="$tmp/crc.cmvt" bs=1 seek=256 conv=notrunc status=none
expect table_crc 2 "crc.cmvt: colour table refused: CRC-32 mismatch" \
  "$SIM" --color-table "$tmp/crc.cmvt" --duration 0.1 --quiet
cp "$table" "$tmp/ver.cmvt"
printf '\x09' | dd of="$tmp/ver.cmvt" bs=1 seek=4 conv=notrunc status=none
expect table_version 2 "ver.cmvt: colour table refused: a format version.*version 9" \
  "$SIM" --color-table "$tmp/ver.cmvt" --duration 0.1 --quiet
expect table_missing 2 "none.cmvt: No such file" "$SIM" --color-table "$tmp/none.cmvt" --duration 0.1 --quiet
# A refused table leaves no log and no folder behind.
"$SIM" --color-table "$tmp/short.cmvt" --duration 0.1 --quiet --out "$tmp/refused_out" \
  --log "$tmp/refused.lcmlog" >/dev/null 2>&1
if [ -e "$tmp/refused_out" ] || [ -e "$tmp/refused.lcmlog" ]; then
  bad table_refused_leaves_nothing "$(ls -d "$tmp"/refused* 2>/dev/null | tr '\n' ' ')"
else
  ok table_refused_leaves_nothing
fi

# --- --out onto something that is not a folder -------------------------------------------------
printf 'keep me\n' >"$tmp/regular"
expect sim_out_regular_file 1 "regular: exists and is not a folder" \
  "$SIM" --duration 0.1 --quiet --out "$tmp/regular"
if [ "$(cat "$tmp/regular")" = "keep me" ]; then ok sim_out_regular_file_intact; else bad sim_out_regular_file_intact "changed"; fi
expect sim_out_sys 1 "cannot write /sys/" "$SIM" --duration 0.1 --quiet --out /sys

# --- scenarios --------------------------------------------------------------------------------
scen() { printf '%b' "$2" >"$tmp/$1.yaml"; }
scen dup 'seed: 1\nduration_s: 1\nseed: 2\n'
expect scenario_duplicate_key 2 "dup.yaml:3: key 'seed': the same key twice" "$SIM" --scenario "$tmp/dup.yaml" --quiet
scen dup_robot 'robots:\n  - {team: red, number: 1, x_mm: 0, y_mm: 0, number: 2}\n'
expect scenario_duplicate_key_nested 2 "dup_robot.yaml:2: key 'number': the same key twice" \
  "$SIM" --scenario "$tmp/dup_robot.yaml" --quiet
scen dt 'physics:\n  dt_us: 100.7\n'
expect scenario_dt_fraction 2 "dt.yaml:2: key 'physics.dt_us': expected a whole number" "$SIM" --scenario "$tmp/dt.yaml" --quiet
scen seed 'seed: 1.5\n'
expect scenario_seed_fraction 2 "seed.yaml:1: key 'seed': expected a whole number" "$SIM" --scenario "$tmp/seed.yaml" --quiet
scen norobots 'robots: []\n'
expect scenario_no_robots 2 "norobots.yaml:1: key 'robots': an empty list" "$SIM" --scenario "$tmp/norobots.yaml" --quiet
scen zone 'kicks:\n  forward: {zone_x0_mm: 290, zone_x1_mm: 150}\n'
expect scenario_inverted_zone 2 "zone.yaml:2: key 'kicks.forward': empty or inverted zone" \
  "$SIM" --scenario "$tmp/zone.yaml" --quiet
scen faults 'camera:\n  drop_rate: 0.7\n  freeze_rate: 0.7\n'
expect scenario_camera_faults_sum 2 "drop_rate \+ freeze_rate is more than 1" "$SIM" --scenario "$tmp/faults.yaml" --quiet
scen faultkey 'camera:\n  drop_rate: 1.5\n'
expect scenario_camera_fault_range 2 "camera.drop_rate': 1.5 is out of range" "$SIM" --scenario "$tmp/faultkey.yaml" --quiet
python3 -c "print('seed: ' + '[' * 100000 + ']' * 100000)" >"$tmp/deep.yaml"
start=$(date +%s%N)
expect scenario_deep_nesting 2 "deep.yaml:1: nested deeper than 16 levels" "$SIM" --scenario "$tmp/deep.yaml" --quiet
ms=$(( ($(date +%s%N) - start) / 1000000 ))
if [ "$ms" -lt 2000 ]; then ok scenario_deep_nesting_fast; else bad scenario_deep_nesting_fast "${ms} ms"; fi
head -c 2000000 /dev/zero | tr '\0' '#' >"$tmp/big.yaml"
expect scenario_too_large 2 "big.yaml: 2000000 bytes, more than a scenario may have" "$SIM" --scenario "$tmp/big.yaml" --quiet

# --- c45 --------------------------------------------------------------------------------------
C45=$BIN/c45
printf '# classes: a,b\nf1,label,segment\n1,a,0\n2,x,0\n' >"$tmp/badlabel.csv"
expect c45_bad_label 1 "badlabel.csv: line 4: label 'x' is not a declared class" "$C45" train "$tmp/badlabel.csv"
printf 'f1,label\n1,a\n2,b,7\n' >"$tmp/badfields.csv"
expect c45_bad_fields 1 "badfields.csv: line 3: 3 fields, the header declares 2" "$C45" train "$tmp/badfields.csv"
printf 'f1,label\n1,a\nzz,b\n' >"$tmp/badint.csv"
expect c45_bad_integer 1 "badint.csv: line 3: feature f1: 'zz' is not a 32-bit integer" "$C45" train "$tmp/badint.csv"
printf '# classes: a,b\nf1,label,segment\n' >"$tmp/norows.csv"
expect c45_no_rows 1 "norows.csv: no data rows" "$C45" train "$tmp/norows.csv"
printf 'f1,label\n1,a\n2,b\n' >"$tmp/ok.csv"
expect c45_m_negative 2 "--m '-1' is not a whole number" "$C45" train "$tmp/ok.csv" --m -1
expect c45_cf_above 2 "--cf '0.6' is not a number in \(0, 0.5\]" "$C45" train "$tmp/ok.csv" --cf 0.6
expect c45_cf_zero 2 "--cf '0' is not a number in \(0, 0.5\]" "$C45" train "$tmp/ok.csv" --cf 0
expect c45_cf_nan 2 "--cf 'nan'" "$C45" train "$tmp/ok.csv" --cf nan
expect c45_missing 1 "none.csv: No such file" "$C45" train "$tmp/none.csv"

# --- other tools' numbers ---------------------------------------------------------------------
expect ballreplay_nan 2 "--tau-ms 'nan' is not a number" "$BIN/ballreplay" --tau-ms nan "$tmp/ok.csv"
expect loccheck_seeds 2 "--seeds 'x' is not a whole number" "$BIN/loccheck" --seeds x
expect statexp_stride 2 "--stride '1e300' is not a whole number" "$BIN/statexp" --stride 1e300
expect stategame_games 2 "--games '-3' is not a whole number" "$BIN/stategame" --games -3
expect walklab_measure 2 "--measure 'inf' is not a number" "$BIN/walklab-trial" --measure inf
expect walklab_lab 2 "--lab 4d: not 2d or 3d" "$BIN/walklab-trial" --lab 4d
expect gawalk_lab 2 "--lab 4d: not 2d or 3d" "$BIN/gawalk" eval --lab 4d
T=$BIN/tournament
expect tournament_radio_loss 2 "--radio-loss '2' is not a number in \[0, 1\]" "$T" --csv "$tmp/g.csv" --radio-loss 2
expect tournament_play 2 "--blue 'chase': expected roles or all_chase" "$T" --csv "$tmp/g.csv" --blue chase
expect tournament_pos 2 "--red-pos 'fields': expected constraint or potential" "$T" --csv "$tmp/g.csv" --red-pos fields
expect tournament_no_csv 2 "--csv GAME.csv is needed" "$T" --seed 3
expect tournament_table 2 "none.cmvt: No such file" "$T" --csv "$tmp/g.csv" --table "$tmp/none.cmvt"
if [ -e "$tmp/g.csv" ]; then bad tournament_leaves_nothing "$tmp/g.csv written"; else ok tournament_leaves_nothing; fi

# The camera calibration tool (tools/camcalib).
CC=$BIN/camcalib
expect camcalib_no_scenario 2 "^usage: camcalib" "$CC" frames --robot 0 --out "$tmp/f.txt"
expect camcalib_bad_robot 2 "^usage: camcalib" "$CC" truth --scenario host_sim/scenarios/realcam.yaml --robot 8
expect camcalib_scenario 2 "none.yaml: cannot open" "$CC" truth --scenario "$tmp/none.yaml" --robot 0
expect camcalib_table 1 "none.cmvt" "$CC" frames --scenario host_sim/scenarios/realcam.yaml --robot 0 \
  --table "$tmp/none.cmvt" --out "$tmp/f.txt"
if [ -e "$tmp/f.txt" ]; then bad camcalib_leaves_nothing "$tmp/f.txt written"; else ok camcalib_leaves_nothing; fi

# --- --help: usage on stdout, exit 0, nothing started ---------------------------------------
for prog in cmpack-sim c45 colortrain ballreplay statexp loccheck locgame stategame visioncheck gawalk walklab-trial \
    tournament camcalib; do
  rm -rf "$tmp/helpcwd"; mkdir -p "$tmp/helpcwd"
  # Run from an empty folder: a program that starts its experiment instead writes or fails there.
  if (cd "$tmp/helpcwd" && timeout 5 "$OLDPWD/$BIN/$prog" --help >"$tmp/out" 2>"$tmp/err"); then
    if grep -q '^usage:' "$tmp/out" && [ -z "$(ls -A "$tmp/helpcwd")" ]; then ok "help_$prog"
    else bad "help_$prog" "no usage on stdout or files written: $(head -c 120 "$tmp/out")"; fi
  else
    bad "help_$prog" "exit non-zero: $(head -c 120 "$tmp/err")"
  fi
done

[ "$fails" -eq 0 ]
