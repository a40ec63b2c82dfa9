#!/bin/bash
# scan_build.sh - clang's static analyzer (Debian's scan-build-14) over the project, `make
# scan-build`; part of make test. Two passes, each a real build in its own folder, from scratch
# (an object that is up to date would not be analysed again):
#   host   everything `make all` compiles (firmware/, hal/host/, host_sim/ with the walk lab,
#          tools/, common/, tests/ref/, the tests/check programs) and hal/target/, with the
#          Makefile's own rules and flags: ccc-analyzer compiles with gcc as make would and
#          analyses the same command line with clang;
#   robot  firmware/ and hal/target/ analysed as for the ERS-7 (--analyzer-target
#          mipsel-linux-gnu: 32-bit long, size_t and pointers, as the robot's o32 ABI has them).
# Checkers: clang's defaults (core, deadcode, unix, security, nullability) and those that fit
# fixed-point embedded C (SCAN_CHECKERS below): implicit conversions that lose sign or precision,
# array and memory-block bounds, pointer arithmetic and subtraction, sizeof of a pointer,
# identical branches, a test for zero after a division, float loop counters, stream and
# allocation-size misuse in the host programs, unreachable code.
# There is no global suppression list: a finding is fixed, or the code says next to the line why
# it is right (an assertion the analyser can see, with a comment).
#
# Output: one line a finding, "file:line:col: scan-build [bug type] description"; the HTML
# reports in DIR/report-host and DIR/report-robot (scan-view can open them). Exit 1 on any
# finding or when a build fails.
#
#   tools/check/scan_build.sh [--dir DIR] [--pass host|robot|both] [MAKE_TARGET...]
# MAKE_TARGET: what to build instead of the default (relative to the pass's BUILD, written
# with @B@ for it, e.g. @B@/host/obj/firmware/fix/fix.o), for tests/check/analysis_selftest.sh.
set -u
cd "$(dirname "$0")/../.."
dir=build/scan
pass=both
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dir) dir=$2; shift 2 ;;
    --pass) pass=$2; shift 2 ;;
    -h|--help) sed -n '2,31p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
SCAN_BUILD=${SCAN_BUILD:-scan-build-14}
JOBS=${JOBS:-2}
command -v "$SCAN_BUILD" >/dev/null || { echo "scan_build: $SCAN_BUILD not found (tools/bootstrap/bootstrap.sh quality)" >&2; exit 2; }

SCAN_CHECKERS="
alpha.core.Conversion alpha.core.BoolAssignment alpha.core.CastSize alpha.core.IdenticalExpr
alpha.core.PointerArithm alpha.core.PointerSub alpha.core.SizeofPtr alpha.core.TestAfterDivZero
alpha.security.ArrayBoundV2 alpha.security.ReturnPtrRange
alpha.unix.cstring.OutOfBounds alpha.unix.cstring.BufferOverlap alpha.unix.cstring.NotNullTerminated
alpha.unix.Stream alpha.unix.StdCLibraryFunctionArgs
security.FloatLoopCounter optin.portability.UnixAPI"
# Left out on purpose: alpha.security.MallocOverflow (flags every malloc(n * size) whose n it
# cannot bound, which the host programs check before they allocate: noise, not findings);
# optin.performance.Padding (struct layout is chosen for reading, not for bytes, on the host
# side, and the firmware's big structs are arrays); alpha.core.FixedAddr (no memory-mapped I/O
# here, hal/target is a stub); alpha.clone.CloneChecker (a style matter);
# alpha.deadcode.UnreachableCode (it calls code "never executed" wherever the analyser gave a
# path up at its loop limit: five false reports in render_init's long table loops; gcc's
# -Wunused-* and cppcheck's knownConditionTrueFalse cover dead code).
checker_args=()
for c in $SCAN_CHECKERS; do checker_args+=(-enable-checker "$c"); done

found="$dir/findings.txt"
rm -rf "$dir"
mkdir -p "$dir"
: >"$found"
status=0

# run_pass NAME SCAN_BUILD_ARGS -- MAKE_ARGS
run_pass() {
  local name=$1; shift
  local sargs=() margs=()
  while [ "$1" != -- ]; do sargs+=("$1"); shift; done
  shift
  margs=("$@")
  local b="$dir/b-$name" out="$dir/report-$name"
  local t=()
  local x
  for x in "${targets[@]}"; do t+=("${x//@B@/$b}"); done
  if [ ${#t[@]} -eq 0 ]; then
    if [ "$name" = host ]; then
      t=(all "$b/host/obj/hal/target/hal_target.o" "$b/host/obj/hal/target/hal_mem.o")
    else
      t=("$b/host/libfirmware.a" "$b/host/obj/hal/target/hal_target.o" "$b/host/obj/hal/target/hal_mem.o")
    fi
  fi
  local t0=$SECONDS
  # --status-bugs not used: the findings are counted below, and make's own status is kept.
  "$SCAN_BUILD" "${sargs[@]}" "${checker_args[@]}" -o "$out" --exclude "$b" \
      make --no-print-directory -j"$JOBS" BUILD="$b" HOST_CC='$(CC)' HOST_CXX='$(CXX)' \
      "${margs[@]}" "${t[@]}" >"$dir/$name.log" 2>&1
  local rc=$?
  if [ $rc -ne 0 ]; then
    echo "scan_build: the $name pass's build failed (exit $rc), see $dir/$name.log" >&2
    tail -n 20 "$dir/$name.log" >&2
    status=1
  fi
  # An analyser that could not parse a file leaves it in failures/: that file went unchecked.
  if ls "$out"/*/failures/* >/dev/null 2>&1; then
    echo "scan_build: the analyser failed on some files ($name pass): $(ls "$out"/*/failures/*.i 2>/dev/null | wc -l)" >&2
    status=1
  fi
  local f file line col type desc n=0
  for f in "$out"/*/report-*.html; do
    [ -e "$f" ] || continue
    file=$(sed -n 's/^<!-- BUGFILE \(.*\) -->$/\1/p' "$f"); file=${file#"$PWD"/}
    line=$(sed -n 's/^<!-- BUGLINE \(.*\) -->$/\1/p' "$f")
    col=$(sed -n 's/^<!-- BUGCOLUMN \(.*\) -->$/\1/p' "$f")
    type=$(sed -n 's/^<!-- BUGTYPE \(.*\) -->$/\1/p' "$f")
    desc=$(sed -n 's/^<!-- BUGDESC \(.*\) -->$/\1/p' "$f")
    echo "$file:$line:$col: scan-build($name) [$type] $desc" >>"$found"
    n=$((n + 1))
  done
  echo "scan_build: $name pass: $n reports in $((SECONDS - t0)) s"
}

case "$pass" in host|both) run_pass host -- ;; esac
case "$pass" in robot|both) run_pass robot --analyzer-target=mipsel-linux-gnu -- ;; esac

sort -u -o "$found" "$found"
cat "$found"
new=$(wc -l <"$found")
echo "scan_build: $new findings"
[ "$new" -eq 0 ] || status=1
exit $status
