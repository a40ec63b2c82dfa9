#!/bin/bash
# write_whole.sh - every file the project writes is written whole or not at all: each program
# is pointed at a full device (/dev/full) and at a small filesystem that fills up (a tmpfs in a
# user namespace, `unshare -rm`), and at a read-only one; it must exit non-zero naming the file
# and the reason, and leave neither the file nor a temporary beside it. One line per check
# ("ok NAME" / "FAIL NAME: why"); exit status 1 if any failed. BIN selects the programs.
set -u
BIN=${BIN:-${BUILD:-build}/host/bin}
if [ -z "${WRITE_WHOLE_IN_NS:-}" ]; then
  if unshare -rm true 2>/dev/null; then
    WRITE_WHOLE_IN_NS=1 exec unshare -rm "$0" "$@"
  fi
  echo "# unshare -rm unavailable: only the /dev/full checks run"
fi
tmp=$(mktemp -d)
trap 'umount "$tmp/full" "$tmp/ro" 2>/dev/null; rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok $1"; }
bad() { echo "FAIL $1: $2"; fails=$((fails + 1)); }

# refused NAME PATH PATTERN CMD... : CMD exits non-zero, says PATTERN on stderr, and neither
# PATH nor PATH.tmp* exists afterwards (PATH may be a device: then only the exit and message).
refused() {
  local name=$1 path=$2 pat=$3; shift 3
  timeout 60 "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  local left
  left=$(ls -d "$path".tmp* 2>/dev/null; [ -f "$path" ] && echo "$path")
  if [ "$rc" -eq 0 ] || [ "$rc" -ge 124 ]; then
    bad "$name" "exit $rc"
  elif ! grep -qE -- "$pat" "$tmp/err"; then
    bad "$name" "message does not match /$pat/: $(head -c 200 "$tmp/err")"
  elif [ -n "$left" ]; then
    bad "$name" "left behind: $left"
  else
    ok "$name"
  fi
}

SIM=$BIN/cmpack-sim
python3 -c "
for i in range(3000): print(f'{i*33000},0,0,0,1,{1000+i},{i%50},100,0,100')" >"$tmp/ball.csv"
python3 -c "
print('# classes: a,b'); print('f1,f2,label,segment')
for i in range(3000): print(f'{i},{i%7},{\"ab\"[i%2]},{i//300}')" >"$tmp/data.csv"
mkdir -p "$tmp/train"
"$SIM" --duration 0.1 --quiet --no-render >/dev/null 2>&1 # warm the page cache

# --- /dev/full: every program's output onto a full device ------------------------------------
refused devfull_sim_log /dev/full "cannot write LCM log /dev/full: No space left on device" \
  "$SIM" --duration 0.5 --quiet --no-render --log /dev/full
refused devfull_ballreplay /dev/full "cannot write /dev/full: No space left on device" \
  "$BIN/ballreplay" "$tmp/ball.csv" /dev/full
refused devfull_ballreplay_stdout /dev/full "cannot write standard output: No space left" \
  sh -c "'$BIN/ballreplay' '$tmp/ball.csv' >/dev/full"
refused devfull_c45_arff /dev/full "cannot write /dev/full: No space left on device" \
  "$BIN/c45" convert "$tmp/data.csv" /dev/full
refused devfull_camcalib /dev/full "/dev/full: No space left on device" \
  "$BIN/camcalib" frames --scenario host_sim/scenarios/realcam.yaml --robot 0 --out /dev/full

if [ -z "${WRITE_WHOLE_IN_NS:-}" ]; then
  [ "$fails" -eq 0 ]; exit
fi

# --- a small filesystem that fills up --------------------------------------------------------
mkdir -p "$tmp/full" "$tmp/ro"
mount -t tmpfs -o size=48k tmpfs "$tmp/full" || { bad tmpfs_mount "cannot mount"; exit 1; }
mount -t tmpfs -o ro tmpfs "$tmp/ro"
F=$tmp/full
# fill LEFT_KB : leaves about LEFT_KB kilobytes free on $F (0: nothing at all).
fill() {
  rm -f "$F/filler"
  local total
  total=$(df -k --output=avail "$F" | tail -n1)
  [ "$total" -gt "$1" ] && head -c $(( (total - $1) * 1024 )) /dev/zero >"$F/filler" 2>/dev/null
  true
}

fill 8
refused full_sim_log "$F/game.lcmlog" "cannot write LCM log $F/game.lcmlog: No space left on device" \
  "$SIM" --duration 2 --quiet --no-render --log "$F/game.lcmlog"
fill 8
refused full_sim_png "$F/out/sheet_000001.png" "cannot write $F/out/sheet_000001.png: No space left" \
  "$SIM" --duration 0.5 --quiet --out "$F/out"
rm -rf "$F/out"
fill 0
refused full_sim_summary "$F/out/summary.txt" "cannot write $F/out/summary.txt: No space left" \
  "$SIM" --duration 0.2 --quiet --no-render --out "$F/out"
rm -rf "$F/out"
fill 8
printf 'camera:\n  render: true\noutput:\n  picture_every_s: 0\n  train_every_s: 0.1\n' >"$tmp/train.yaml"
refused full_sim_training "$F/out/train/r0_000001_yuv.pgm" "cannot write $F/out/train/r[0-9]_[0-9]*_(yuv|label).pgm: No space left" \
  "$SIM" --scenario "$tmp/train.yaml" --duration 0.5 --quiet --out "$F/out"
if ls "$F"/out/train/*.tmp* >/dev/null 2>&1; then bad full_sim_training_no_temp "temporary files left"; else ok full_sim_training_no_temp; fi
rm -rf "$F/out"
fill 8
refused full_ballreplay "$F/est.csv" "cannot write $F/est.csv: No space left on device" \
  "$BIN/ballreplay" "$tmp/ball.csv" "$F/est.csv"
fill 8
refused full_c45_arff "$F/data.arff" "cannot write $F/data.arff: No space left on device" \
  "$BIN/c45" convert "$tmp/data.csv" "$F/data.arff"
fill 0
refused full_c45_table "$F/tree.c" "cannot write $F/tree.c" \
  "$BIN/c45" train "$tmp/data.csv" --table "$F/tree.c" --name t
fill 8
# colortrain's input: a training pair the simulator wrote (off the full filesystem).
"$SIM" --scenario "$tmp/train.yaml" --duration 0.05 --quiet --out "$tmp/pair" >/dev/null 2>&1
pair=$(ls "$tmp"/pair/train/*_yuv.pgm 2>/dev/null | head -n1)
refused full_colortrain "$F/t.cmvt" "cannot write $F/t.cmvt: No space left on device" \
  "$BIN/colortrain" --colors data/colors.txt --out "$F/t.cmvt" "${pair%_yuv.pgm}"
fill 0
refused full_loccheck "$F/loc.md" "cannot write $F/loc.md" "$BIN/loccheck" --out "$F" --seeds 1
fill 8
refused full_camcalib "$F/frames.txt" "$F/frames.txt: No space left on device" \
  "$BIN/camcalib" frames --scenario host_sim/scenarios/realcam.yaml --robot 0 --out "$F/frames.txt"

# An existing file that cannot be replaced whole stays as it was.
rm -f "$F/filler"
printf 'old contents\n' >"$F/keep.csv"
fill 4
refused full_keeps_old_file "$F/keep.csv.none" "cannot write $F/keep.csv" \
  "$BIN/ballreplay" "$tmp/ball.csv" "$F/keep.csv"
if [ "$(cat "$F/keep.csv")" = "old contents" ]; then ok full_old_file_intact; else bad full_old_file_intact "replaced or cut"; fi

# --- a read-only folder ----------------------------------------------------------------------
refused ro_sim_out "$tmp/ro/summary.txt" "--out $tmp/ro: cannot write there|cannot write $tmp/ro/" \
  "$SIM" --duration 0.1 --quiet --no-render --out "$tmp/ro"
refused ro_sim_log "$tmp/ro/g.lcmlog" "cannot write LCM log $tmp/ro/g.lcmlog: Read-only file system" \
  "$SIM" --duration 0.1 --quiet --no-render --log "$tmp/ro/g.lcmlog"
refused ro_c45 "$tmp/ro/d.arff" "cannot write $tmp/ro/d.arff: Read-only file system" \
  "$BIN/c45" convert "$tmp/data.csv" "$tmp/ro/d.arff"

[ "$fails" -eq 0 ]
