#!/bin/bash
# replay_video.sh - cmpack-replay makes the field sheets and the video of a game from its LCM log
# alone, and the video is what it should be: ffprobe counts one frame per 100 ms of the game's
# time (the simulator's telemetry period) and a duration of the game's length, the length read
# from cmpack-sim's own summary. One "ok NAME" / "FAIL NAME: why" line per check.
set -u
BUILD=${BUILD:-build}
sim="$BUILD/host/bin/cmpack-sim"
replay="$BUILD/host/bin/cmpack-replay"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat >"$dir/short.yaml" <<'YAML'
seed: 2
duration_s: 600
referee:
  on: true
  half_s: 4
  ready_s: 4
  set_s: 1
  break_s: 2
YAML
if ! "$sim" --scenario "$dir/short.yaml" --no-render --quiet --log "$dir/game.lcmlog" >"$dir/summary.txt" 2>&1; then
  echo "FAIL replay_video_game: cmpack-sim failed"; sed 's/^/    /' "$dir/summary.txt" | tail -5; exit 0
fi
game_s=$(sed -n 's/^cmpack-sim summary: seed [0-9]*, \([0-9.]*\) s game time.*/\1/p' "$dir/summary.txt")
want=$(awk -v s="$game_s" 'BEGIN { printf "%d", s * 10 + 0.5 }')
if "$replay" "$dir/game.lcmlog" --out "$dir/sheets" --video "$dir/game.mp4" --sheet-every 5 --quiet >"$dir/replay.txt" 2>&1; then
  echo "ok replay_video_runs"
else
  echo "FAIL replay_video_runs: $(tail -n 2 "$dir/replay.txt")"; exit 0
fi
got=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$dir/game.mp4")
dur=$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$dir/game.mp4")
if [ "$got" = "$want" ] && awk -v d="$dur" -v s="$game_s" 'BEGIN { exit !(d > s - 0.05 && d < s + 0.05) }'; then
  echo "ok replay_video_frames_and_duration"
else
  echo "FAIL replay_video_frames_and_duration: $got frames (want $want), $dur s (want $game_s s)"
fi
sheets=$(ls "$dir/sheets"/field_*.png 2>/dev/null | wc -l)
want_sheets=$(awk -v s="$game_s" 'BEGIN { printf "%d", int((s - 0.1) / 5) + 1 }')
if [ "$sheets" -eq "$want_sheets" ] && file "$dir/sheets"/field_*.png | grep -qv 'PNG image'; then
  echo "FAIL replay_video_sheets: a sheet is not a PNG"
elif [ "$sheets" -eq "$want_sheets" ]; then
  echo "ok replay_video_sheets"
else
  echo "FAIL replay_video_sheets: $sheets sheets (want $want_sheets)"
fi
# The log is an ordinary LCM log: lcm-logplayer reads it (to memq, no network) to the end.
if timeout 60 lcm-logplayer --lcm-url=memq:// --speed=1000 "$dir/game.lcmlog" >/dev/null 2>&1; then
  echo "ok replay_log_lcm_logplayer"
else
  echo "FAIL replay_log_lcm_logplayer: lcm-logplayer refused the log"
fi
# A log that is not one: a clear refusal.
head -c 100 /dev/urandom >"$dir/bad.lcmlog"
"$replay" "$dir/bad.lcmlog" --quiet >"$dir/bad.txt" 2>&1
rc=$?
if grep -q "0 frames" "$dir/bad.txt" || [ "$rc" -ne 0 ]; then
  echo "ok replay_bad_log"
else
  echo "FAIL replay_bad_log: status $rc, $(head -n 1 "$dir/bad.txt")"
fi
