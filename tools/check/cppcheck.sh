#!/bin/bash
# cppcheck.sh - Debian's cppcheck over the project, `make cppcheck`; part of make test.
# Two runs, each with the include path its code is compiled with:
#   robot  firmware/ and hal/target/ with --platform=mips32 (the ERS-7's o32 ABI: 32-bit int,
#          long, size_t and pointers; char signed as gcc has it on mipsel), so sizes, shifts
#          and overflows are judged for the robot, not for the x86-64 host;
#   host   hal/host/, host_sim/ (with the walk lab and the accelerometer model), tools/ and
#          common/ with --platform=unix64 and cppcheck's posix library.
# Checks: --enable=warning,style,performance,portability: bounds, null pointers, uninitialised
# reads, integer overflow and too-large shifts, sign and width of conversions, redundant or
# always-true conditions, scope, const-correctness. Left out: --inconclusive (findings cppcheck
# itself is unsure of: noise), unusedFunction (the firmware's API is partly used by tests/ only,
# and the check needs one process, no -j), the MISRA addon (the rules' texts are not free and
# the code was not written to MISRA).
# Every suppression is inline, on the line before the finding, with its reason:
#   /* cppcheck-suppress ID ; reason */
# The one global one is missingIncludeSystem (the system headers are not cppcheck's to read:
# its own library files describe libc and POSIX).
#
#   tools/check/cppcheck.sh [--robot FILE...] [--host FILE...]    (default: the whole tree)
# Prints one line per finding, "file:line: cppcheck(run) [id] message", and "cppcheck: N findings";
# exits 1 when N > 0.
set -u
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}
JOBS=${JOBS:-2}
CPPCHECK=${CPPCHECK:-cppcheck}
command -v "$CPPCHECK" >/dev/null || { echo "cppcheck.sh: $CPPCHECK not found (tools/bootstrap/bootstrap.sh quality)" >&2; exit 2; }

robot=() host=() which=""
if [ $# -eq 0 ]; then
  robot=(firmware hal/target)
  host=(hal/host host_sim tools common)
fi
while [ $# -gt 0 ]; do
  case "$1" in
    --robot) which=robot ;;
    --host) which=host ;;
    -h|--help) sed -n '2,27p' "$0"; exit 0 ;;
    *) if [ "$which" = robot ]; then robot+=("$1"); elif [ "$which" = host ]; then host+=("$1");
       else echo "cppcheck.sh: say --robot or --host before $1" >&2; exit 2; fi ;;
  esac
  shift
done

# The generated headers the code includes (the team message's LCM type, the simulator's).
gen=$(make --no-print-directory -s print-GEN_HDR print-SIM_LCM_H | sed 's/^[A-Z_]*=//' | tr '\n' ' ')
# shellcheck disable=SC2086
make --no-print-directory -s $gen >/dev/null || { echo "cppcheck.sh: could not generate $gen" >&2; exit 2; }

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
common=(--enable=warning,style,performance,portability --std=c11 --inline-suppr --quiet
        -j"$JOBS" --suppress=missingIncludeSystem -U__clang_analyzer__
        --template='{file}:{line}: cppcheck(RUN) [{id}] {message}')
t0=$SECONDS
if [ ${#robot[@]} -gt 0 ]; then
  "$CPPCHECK" "${common[@]/RUN/robot}" --platform=mips32 -Ifirmware -Ihal/include -I"$BUILD"/gen \
      "${robot[@]}" 2>"$out/robot.txt"
fi
if [ ${#host[@]} -gt 0 ]; then
  "$CPPCHECK" "${common[@]/RUN/host}" --platform=unix64 --library=posix -Ifirmware -Ihal/include \
      -I"$BUILD"/gen -Ihal -Icommon -Itests -Ihost_sim -Ihost_sim/walklab -I"$BUILD"/gen/lcm \
      "${host[@]}" 2>"$out/host.txt"
fi
cat "$out"/*.txt 2>/dev/null | grep -E '^[^ ]+:[0-9]+: cppcheck' | sort -u >"$out/found.txt"
# Anything else cppcheck said (a syntax error it could not parse past is a file unchecked).
if cat "$out"/*.txt 2>/dev/null | grep -vE '^[^ ]+:[0-9]+: cppcheck' | grep -q .; then
  echo "cppcheck.sh: cppcheck also said:"; cat "$out"/*.txt | grep -vE '^[^ ]+:[0-9]+: cppcheck' | head -20
  extra=1
else
  extra=0
fi

cat "$out/found.txt"
n=$(wc -l <"$out/found.txt")
echo "cppcheck: $n findings ($((SECONDS - t0)) s)"
[ "$n" -eq 0 ] && [ "$extra" -eq 0 ]
