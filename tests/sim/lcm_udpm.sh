#!/bin/bash
# lcm_udpm.sh - a real LCM client (lcm-logger) receives a run's messages over UDP multicast,
# inside a private network namespace (unshare -rn: only a loopback, never the real network);
# and the run's own --log file is a valid LCM log with the same channels.
# Prints "ok NAME" / "FAIL NAME: why" lines.
set -u
BUILD=${BUILD:-build}
sim="$BUILD/host/bin/cmpack-sim"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
url='udpm://239.255.76.67:7667?ttl=0'

# Counts events per channel in an LCM log (format: magic 0xEDA1DA01, int64 event number,
# int64 timestamp, int32 channel length, int32 data length, channel, data; big-endian).
count_channels() {
  python3 - "$1" <<'PY'
import struct, sys, collections
data = open(sys.argv[1], 'rb').read()
pos, seen = 0, collections.Counter()
while pos + 28 <= len(data):
    magic, num, ts, cl, dl = struct.unpack('>IqqII', data[pos:pos + 28])
    if magic != 0xEDA1DA01:
        print('BAD'); sys.exit(0)
    ch = data[pos + 28:pos + 28 + cl].decode()
    if ch != 'LCM_SELF_TEST':  # udpm's own start-up probe
        seen[ch] += 1
    pos += 28 + cl + dl
print(' '.join('%s=%d' % kv for kv in sorted(seen.items())))
PY
}

if ! unshare -rn true 2>/dev/null; then
  echo "FAIL lcm_udpm_real_client: unshare -rn is not permitted here"
  exit 0
fi
unshare -rn bash -c "
  ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 3
  lcm-logger --lcm-url='$url' -q '$dir/heard.lcmlog' &
  logger=\$!
  # The logger is listening once its own udpm start-up probe is in its file.
  for i in \$(seq 100); do [ -s '$dir/heard.lcmlog' ] && break; sleep 0.1; done
  # --realtime: 3 s of messages at 10 Hz, not one burst a busy receiver could drop.
  '$sim' --no-render --duration 3 --quiet --realtime --lcm-url '$url' --log '$dir/own.lcmlog' >'$dir/sim.out' 2>&1
  sleep 0.5
  kill -INT \$logger
  wait \$logger
" >"$dir/ns.out" 2>&1
heard=$( [ -s "$dir/heard.lcmlog" ] && count_channels "$dir/heard.lcmlog" || echo none)
own=$( [ -s "$dir/own.lcmlog" ] && count_channels "$dir/own.lcmlog" || echo none)
# 3 s at 10 Hz: 30 x 8 robot poses, 30 x 8 commands, 30 balls, 3 scores.
if [ "$heard" = "BALL=30 COMMAND=240 PERCEPTS=240 ROBOT_POSE=240 SCORE=3" ]; then
  echo "ok lcm_udpm_real_client_receives_run"
else
  echo "FAIL lcm_udpm_real_client_receives_run: lcm-logger heard '$heard' ($(tail -n 3 "$dir/ns.out" | tr '\n' ' '))"
fi
if [ "$own" = "$heard" ]; then
  echo "ok lcm_log_matches_what_was_sent"
else
  echo "FAIL lcm_log_matches_what_was_sent: own log '$own', heard '$heard'"
fi
