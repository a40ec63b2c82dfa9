#!/bin/bash
# run_tests.sh - everything `make test` runs, in order, ending with one line "N passed, N failed".
#   1. unit tests on the host under valgrind memcheck (any error fails the program)
#   2. the same unit tests built with ASan + UBSan
#   3. the same unit tests cross-built for mipsel, run under qemu-mipsel
#   4. the ERS-7 image with its link-time checks (make cross), and proof that the checks refuse
#      a float, a malloc, a printf, a libc call, a too deep call chain and a recursion
#      (tests/check/selftest.sh); the CI entry point
#      .ci/run is tracked, not ignored and runs make test (tests/check/ci_check.sh, ci_selftest.sh)
#   4c. a new user's way: the set-up as a user without root or sudo (tests/check/bootstrap.sh),
#      cmpack-sim as a program (its data from anywhere, make install, one set of defaults,
#      --out, progress lines: sim_cli.sh), the --view window under Xvfb (view_xvfb.sh), make
#      spy decoding a game (spy.sh), the state data current and readable by other tools
#      (state_data.sh); and hardening: every bad input named (tests/check/bad_inputs.sh), every
#      file written whole or not at all on a full or read-only filesystem (write_whole.sh),
#      the simulator itself under ASan + UBSan on a few scenarios (sim_san.sh), make
#      same-game's verdicts (samegame_selftest.sh); the firmware's include path reaches hal.h
#      and no platform or test header (boundaries.sh)
#   4d. code quality: clang's analyzer and cppcheck with zero findings (tools/check/scan_build.sh,
#      cppcheck.sh), proof that both refuse planted defects (tests/check/analysis_selftest.sh),
#      the one format (tools/check/format_check.sh), the firmware's integer tables against
#      their generator (tools/fixgen/gen_tables.py --check), each firmware module's coverage at
#      or above its floor in tests/coverage_floor.tsv (tools/check/coverage.sh --check)
#   5. the cycle counter's self-test against hand-counted assembly (make test-cycles), the
#      budget check's self-test and make cycles held to the budget table (tests/bench/budget.tsv)
#   6. the simulator's scenario tests (make test-sim), when the simulator is built
#   6b. the kick lab with both hidden truths (make kick-lab-check, tools/kicklab/kicklab.mk)
# A test program counts its cmocka cases; a program that crashes or that valgrind flags counts
# one failure more. Each phase ends with a line giving its time; the build and the long phases
# show a running count (one line rewritten in place on a terminal, whole lines every 20 s in a
# log: tools/bootstrap/progress.sh). Logs: build/test-logs/.
set -u
. "$(dirname "$0")/../tools/bootstrap/progress.sh"
BUILD=${BUILD:-build}
JOBS=${JOBS:-2}
QEMU_MIPS=${QEMU_MIPS:-qemu-mipsel -L /usr/mipsel-linux-gnu -E LD_LIBRARY_PATH=$(pwd)/$BUILD/sysroot-mipsel/usr/lib/mipsel-linux-gnu}
logs="$BUILD/test-logs"
rm -rf "$logs"
mkdir -p "$logs"
passed=0
failed=0

note_fail() { echo "FAIL: $*"; failed=$((failed + 1)); }

# phase KEY TITLE: starts a phase (its header now; its time when the next one starts or at the
# end, and KEY with the time in the closing summary).
t_start=$(progress_now)
phase_key=""
phase_t0=0
phase_times=""
phase_end() {
  [ -n "$phase_key" ] || return 0
  local took=$(($(progress_now) - phase_t0))
  echo "   ($phase_key took $(progress_fmt "$took"))"
  phase_times="$phase_times, $phase_key $(progress_fmt "$took")"
  phase_key=""
}
phase() {
  phase_end
  echo "== $2"
  phase_key=$1
  phase_t0=$(progress_now)
}

# watch_count PID FORMAT COUNT_CMD...: while PID runs, FORMAT (printf, one %s) with what
# COUNT_CMD prints, once a second; and once more when PID is done.
watch_count() {
  local pid=$1 fmt=$2 line; shift 2
  progress_start
  while kill -0 "$pid" 2>/dev/null; do
    printf -v line "$fmt" "$("$@")"
    progress_update "$line"
    sleep 1
  done
  printf -v line "$fmt" "$("$@")"
  progress_done "$line"
}

# The build's steps: every compile, link, archive and code generation make runs (make -n lists
# the same commands for what is out of date, so "N / total" counts the real work).
step_re='^(gcc|g\+\+|clang|mipsel-linux-gnu-gcc|mipsel-linux-gnu-ar|ar|lcm-gen|javac|jar) '
build_steps() { grep -cE "$step_re" "$logs/build.log"; }
phase build "build (host, sanitizers, mipsel), log $logs/build.log"
total=$(make --no-print-directory -n test-build 2>/dev/null | grep -cE "$step_re")
make --no-print-directory -j"$JOBS" test-build >"$logs/build.log" 2>&1 &
build_pid=$!
if [ "$total" -gt 0 ]; then
  watch_count "$build_pid" "   build: %s / $total steps" build_steps
fi
if ! wait "$build_pid"; then
  tail -n 40 "$logs/build.log"
  note_fail "build, see $logs/build.log"
  echo "$passed passed, $failed failed"
  exit 1
fi
[ "$total" -gt 0 ] || echo "   build: up to date"

count_rc() { local n; n=$(ls "$1" | grep -c '\.rc$'); echo "$n"; }

# run_variant NAME RUNNER... : runs every program of build/NAME/tests under RUNNER, JOBS at a time
run_variant() {
  local variant=$1; shift
  local dir="$BUILD/$variant/tests"
  mkdir -p "$logs/$variant"
  [ -d "$dir" ] || return 0
  ls "$dir" | xargs -r -P "$JOBS" -I{} bash -c '
    prog=$1; shift; log=$1; shift
    timeout 900 "$@" "$prog" >"$log" 2>&1
    echo $? >"$log.rc"' _ "$dir/{}" "$logs/$variant/{}.log" "$@" &
  watch_count $! "   $variant: %s / $(ls "$dir" | wc -l) programs done" count_rc "$logs/$variant"
  wait
  local log rc p f name
  for log in "$logs/$variant"/*.log; do
    [ -e "$log" ] || continue
    name=$(basename "$log" .log)
    rc=$(cat "$log.rc")
    p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n1)
    f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n1)
    p=${p:-0}; f=${f:-0}
    passed=$((passed + p)); failed=$((failed + f))
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
      note_fail "$variant/$name exited $rc (crash, timeout or memory error), see $log"
      tail -n 15 "$log" | sed 's/^/    /'
    elif [ "$f" -ne 0 ]; then
      echo "FAIL: $variant/$name: $f failed"
      grep -E '^\[  (FAILED|ERROR)|error:|Failure' "$log" | head -n 10 | sed 's/^/    /'
    fi
  done
  echo "   $variant: $(ls "$dir" | wc -l) programs"
}

phase 1 "1. unit tests on the host under valgrind"
run_variant host valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite --track-origins=yes
echo "   running total: $passed passed, $failed failed"

phase 2 "2. unit tests with AddressSanitizer + UndefinedBehaviorSanitizer"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  run_variant san env
echo "   running total: $passed passed, $failed failed"

phase 3 "3. unit tests cross-built for mipsel under qemu"
# shellcheck disable=SC2086
run_variant mips $QEMU_MIPS
echo "   running total: $passed passed, $failed failed"

phase 4 "4. ERS-7 image and its link-time checks"
if make --no-print-directory cross >"$logs/cross.log" 2>&1; then
  passed=$((passed + 1)); grep -E '^(check|size|stack)' "$logs/cross.log" | sed 's/^/   /'
else
  note_fail "make cross, see $logs/cross.log"; tail -n 30 "$logs/cross.log" | sed 's/^/    /'
fi

if tests/check/selftest.sh >"$logs/check-selftest.log" 2>&1; then
  passed=$((passed + 1)); grep -E '^PASS' "$logs/check-selftest.log" | sed 's/^/   /'
else
  note_fail "image check self-test, see $logs/check-selftest.log"; grep FAIL "$logs/check-selftest.log" | sed 's/^/    /'
fi

phase 4b "4b. the CI entry point (.ci/run tracked, not ignored, runs make test) and its self-test"
for chk in ci_check ci_selftest; do
  if tests/check/$chk.sh >"$logs/$chk.log" 2>&1; then
    passed=$((passed + 1)); grep -E '^(ok|PASS)' "$logs/$chk.log" | tail -n 1 | sed 's/^/   /'
  else
    note_fail "tests/check/$chk.sh, see $logs/$chk.log"; grep FAIL "$logs/$chk.log" | sed 's/^/    /'
  fi
done

phase 4c "4c. a new user's way and hardening: set-up, the simulator as a program, its window, the spy, the state data; bad inputs, whole-or-nothing files, the simulator under sanitizers, same-game, boundaries"
# Each check is one "ok NAME" / "FAIL NAME: why" line; a script that dies counts one failure.
for chk in bootstrap sim_cli view_xvfb spy state_data bad_inputs write_whole sim_san sim_tsan samegame_selftest boundaries; do
  [ -x "tests/check/$chk.sh" ] || continue
  BUILD=$BUILD tests/check/$chk.sh >"$logs/$chk.log" 2>&1
  rc=$?
  p=$(grep -c '^ok ' "$logs/$chk.log"); f=$(grep -c '^FAIL ' "$logs/$chk.log")
  passed=$((passed + p)); failed=$((failed + f))
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    note_fail "tests/check/$chk.sh exited $rc, see $logs/$chk.log"; tail -n 10 "$logs/$chk.log" | sed 's/^/    /'
  fi
  echo "   $chk: $p passed, $f failed"
  grep '^FAIL' "$logs/$chk.log" | sed 's/^/    /'
  grep '^   ' "$logs/$chk.log" | sed 's/^/   /' # a check's figures (the window's redraw rate)
done

phase 4d "4d. code quality: scan-build, cppcheck (and their self-test on planted defects), the one format, coverage floors"
# scan_build.sh / cppcheck.sh: one line per finding and "...: N findings"; a gate counts one
# pass or one failure. coverage.sh --check: one "ok/FAIL coverage MODULE" line per module.
for gate in scan_build cppcheck format_check; do
  [ -x "tools/check/$gate.sh" ] || continue
  if JOBS=$JOBS tools/check/$gate.sh >"$logs/$gate.log" 2>&1; then
    passed=$((passed + 1)); echo "   $(tail -n 1 "$logs/$gate.log")"
  else
    note_fail "tools/check/$gate.sh, see $logs/$gate.log"; grep -vE '^(pending|scan-build:|scan_build: [a-z]+ pass)' "$logs/$gate.log" | tail -n 15 | sed 's/^/    /'
  fi
done
# The firmware's integer tables against their generator (tools/fixgen: the formulas in double
# precision): a table edited by hand, or a generator changed without its table, fails.
if /usr/bin/python3 tools/fixgen/gen_tables.py --check >"$logs/fixgen.log" 2>&1; then
  passed=$((passed + 1)); echo "   $(tail -n 1 "$logs/fixgen.log")"
else
  note_fail "tools/fixgen/gen_tables.py --check, see $logs/fixgen.log"; tail -n 3 "$logs/fixgen.log" | sed 's/^/    /'
fi
if tests/check/analysis_selftest.sh >"$logs/analysis_selftest.log" 2>&1; then :; fi
p=$(grep -c '^ok ' "$logs/analysis_selftest.log"); f=$(grep -c '^FAIL ' "$logs/analysis_selftest.log")
passed=$((passed + p)); failed=$((failed + f))
echo "   analysis_selftest: $p passed, $f failed"; grep '^FAIL' "$logs/analysis_selftest.log" | sed 's/^/    /'
JOBS=$JOBS tools/check/coverage.sh --check tests/coverage_floor.tsv >"$logs/coverage.log" 2>&1
rc=$?
p=$(grep -c '^ok coverage' "$logs/coverage.log"); f=$(grep -c '^FAIL coverage' "$logs/coverage.log")
passed=$((passed + p)); failed=$((failed + f))
[ "$rc" -ne 0 ] && [ "$f" -eq 0 ] && note_fail "tools/check/coverage.sh exited $rc, see $logs/coverage.log"
echo "   coverage floors: $p passed, $f failed ($(grep -E '^all ' "$logs/coverage.log" | awk '{print "lines " $3 " %, branches " $5 " %"}'))"
grep '^FAIL' "$logs/coverage.log" | sed 's/^/    /'

if make -q test-cycles >/dev/null 2>&1 || [ $? -eq 1 ]; then
  phase 5 "5. cycle counter self-test"
  if make --no-print-directory test-cycles >"$logs/cycles.log" 2>&1; then
    passed=$((passed + 1)); grep -E 'PASS|FAIL' "$logs/cycles.log" | sed 's/^/   /'
  else
    note_fail "make test-cycles, see $logs/cycles.log"; tail -n 20 "$logs/cycles.log" | sed 's/^/    /'
  fi
  # The budget table (tests/bench/budget.tsv): its self-test on planted figures, then make
  # cycles' own figures held to it, one check per row.
  make --no-print-directory test-cycles-budget >"$logs/cycles_budget_selftest.log" 2>&1
  p=$(grep -c '^PASS' "$logs/cycles_budget_selftest.log"); f=$(grep -c '^FAIL' "$logs/cycles_budget_selftest.log")
  passed=$((passed + p)); failed=$((failed + f))
  [ "$p" -gt 0 ] || note_fail "make test-cycles-budget ran no check, see $logs/cycles_budget_selftest.log"
  echo "   budget self-test: $p passed, $f failed"; grep '^FAIL' "$logs/cycles_budget_selftest.log" | sed 's/^/    /'
  make --no-print-directory cycles-budget >"$logs/cycles_budget.log" 2>&1
  rc=$?
  p=$(grep -c '^ok budget' "$logs/cycles_budget.log"); f=$(grep -c '^FAIL budget' "$logs/cycles_budget.log")
  passed=$((passed + p)); failed=$((failed + f))
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    note_fail "make cycles-budget exited $rc, see $logs/cycles_budget.log"; tail -n 20 "$logs/cycles_budget.log" | sed 's/^/    /'
  fi
  echo "   cycle budgets: $p within, $f over (build/cycles/cycles.json against tests/bench/budget.tsv)"
  grep '^FAIL' "$logs/cycles_budget.log" | sed 's/^/    /'
fi

if make -q test-sim >/dev/null 2>&1 || [ $? -eq 1 ]; then
  phase 6 "6. simulator scenario tests, log $logs/sim.log"
  make --no-print-directory test-sim >"$logs/sim.log" 2>&1 &
  sim_pid=$!
  watch_count "$sim_pid" "   %s checks done" grep -cE '^(ok|FAIL)' "$logs/sim.log"
  wait "$sim_pid"
  rc=$?
  p=$(sed -n 's/^sim-tests: \([0-9]*\) passed, \([0-9]*\) failed$/\1/p' "$logs/sim.log" | tail -n1)
  f=$(sed -n 's/^sim-tests: \([0-9]*\) passed, \([0-9]*\) failed$/\2/p' "$logs/sim.log" | tail -n1)
  passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))
  if [ "$rc" -ne 0 ] && [ "${f:-0}" -eq 0 ]; then
    note_fail "make test-sim exited $rc, see $logs/sim.log"; tail -n 20 "$logs/sim.log" | sed 's/^/    /'
  fi
  grep -E '^(ok|FAIL|not ok)' "$logs/sim.log" | sed 's/^/   /'
fi

if make -q kick-lab-check >/dev/null 2>&1 || [ $? -eq 1 ]; then
  phase 6b "6b. the kick lab, both hidden truths (make kick-lab-check: 800 trials), log $logs/kicklab.log"
  # kicklab.py --check prints two verdict lines per truth (the issue's bounds, the measurement
  # against its own draws); each counts one pass or one failure.
  make --no-print-directory kick-lab-check JOBS="$JOBS" >"$logs/kicklab.log" 2>&1
  rc=$?
  p=$(grep -cE '^(Measurement check|Check) .*: passed$' "$logs/kicklab.log")
  f=$(grep -cE '^(Measurement check|Check) .*: FAILED' "$logs/kicklab.log")
  passed=$((passed + p)); failed=$((failed + f))
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    note_fail "make kick-lab-check exited $rc, see $logs/kicklab.log"; tail -n 15 "$logs/kicklab.log" | sed 's/^/    /'
  fi
  echo "   kick-lab-check: $p passed, $f failed"
  grep -E '^(Measurement check|Check) ' "$logs/kicklab.log" | cut -c1-200 | sed 's/^/   /'
fi
phase_end

echo "time: $(progress_fmt $(($(progress_now) - t_start))) in all (${phase_times#, })"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
