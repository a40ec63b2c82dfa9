#!/bin/bash
# sim_san.sh - the simulator itself (build/san/bin/cmpack-sim: every source instrumented with
# ASan + UBSan, `make sim-san`) on a few scenarios: the default game with cameras, pictures and
# a log; radio and camera faults with training pairs; the learned gait without cameras; and the
# refusals (a NaN gait, a refused table, a deep scenario, a full log device). Any sanitizer
# report fails. The game with cameras must also give the host build's LCM log byte for byte.
# One line per check ("ok NAME" / "FAIL NAME: why"); exit status 1 if any failed.
set -u
BUILD=${BUILD:-build}
SAN=$BUILD/san/bin/cmpack-sim
HOST=$BUILD/host/bin/cmpack-sim
here=$(cd "$(dirname "$0")" && pwd)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export LSAN_OPTIONS=suppressions=$here/sim_san.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok $1"; }
bad() { echo "FAIL $1: $2"; fails=$((fails + 1)); }

# run NAME WANT_RC CMD... : exit WANT_RC ("nz": any refusal, not a crash), no sanitizer report.
run() {
  local name=$1 want=$2; shift 2
  timeout 300 "$@" >"$tmp/$name.out" 2>"$tmp/$name.err"
  local rc=$?
  if grep -qE 'ERROR: (Address|Leak)Sanitizer|runtime error:' "$tmp/$name.err"; then
    bad "$name" "sanitizer: $(grep -m1 -E 'ERROR|runtime error' "$tmp/$name.err")"
  elif { [ "$want" = nz ] && { [ "$rc" -eq 0 ] || [ "$rc" -ge 124 ]; }; } || { [ "$want" != nz ] && [ "$rc" -ne "$want" ]; }; then
    bad "$name" "exit $rc (wanted $want): $(tail -n 2 "$tmp/$name.err")"
  else
    ok "$name"
  fi
}

[ -x "$SAN" ] || { bad sim_san_built "$SAN missing (make sim-san)"; exit 1; }

run san_default_game 0 "$SAN" --scenario host_sim/scenarios/default.yaml --duration 10 --quiet \
  --out "$tmp/out" --log "$tmp/san.lcmlog"
"$HOST" --scenario host_sim/scenarios/default.yaml --duration 10 --quiet --log "$tmp/host.lcmlog" >/dev/null 2>&1
if cmp -s "$tmp/san.lcmlog" "$tmp/host.lcmlog"; then ok san_log_equals_host; else bad san_log_equals_host "logs differ"; fi

cat >"$tmp/faults.yaml" <<'YAML'
seed: 5
radio: {loss: 0.3, delay_ms: 200, duplicate: 0.2}
camera: {render: true, drop_rate: 0.2, freeze_rate: 0.2}
robots:
  - {team: red, number: 1, x_mm: -1950, y_mm: 0, heading_deg: 0, camera_drop_rate: 0.7}
  - {team: red, number: 4, x_mm: -500, y_mm: 0, heading_deg: 0}
  - {team: blue, number: 1, x_mm: 1950, y_mm: 0, heading_deg: 180, camera_freeze_rate: 0.8}
  - {team: blue, number: 4, x_mm: 500, y_mm: 0, heading_deg: 180}
output: {picture_every_s: 1, train_every_s: 1}
YAML
run san_faults_training 0 "$SAN" --scenario "$tmp/faults.yaml" --duration 2 --quiet --out "$tmp/faults"
run san_gait_no_render 0 "$SAN" --gait data/walk/best_gait.txt --no-render --duration 10 --quiet

printf 'measured_forward_speed_mm_s nan\n' >"$tmp/nan.txt"
run san_refuse_nan_gait 2 "$SAN" --gait "$tmp/nan.txt" --duration 0.1 --quiet
head -c 5000 data/tables/default.cmvt >"$tmp/short.cmvt"
run san_refuse_table 2 "$SAN" --color-table "$tmp/short.cmvt" --duration 0.1 --quiet --out "$tmp/r" --log "$tmp/r.log"
python3 -c "print('a: ' + '{b: ' * 5000 + '1' + '}' * 5000)" >"$tmp/deep.yaml"
run san_refuse_deep 2 "$SAN" --scenario "$tmp/deep.yaml" --quiet
run san_refuse_full_log 1 "$SAN" --duration 1 --no-render --quiet --log /dev/full

[ "$fails" -eq 0 ]
