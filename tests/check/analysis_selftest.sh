#!/bin/bash
# analysis_selftest.sh - proves the static-analysis gates can fail: in a scratch copy of the
# tree, a defect is planted in a firmware file (firmware/fix/fix.c) and each gate, run as make
# test runs it (tools/check/scan_build.sh, tools/check/cppcheck.sh) on that file, must refuse it
# and name the planted line; the same file without a defect must pass both. Defects: a null
# dereference, an uninitialised read, an out-of-bounds index, each on a path gcc -O2 -Wall
# compiles without a word (the analysers' job, not the compiler's: the pragmas keep gcc's own
# maybe-uninitialized and array-bounds warnings out of the way). Prints one "ok ..." / "FAIL ..."
# line per case.
set -u
cd "$(dirname "$0")/../.."
top=$PWD
work=$(mktemp -d "${TMPDIR:-/tmp}/cmpack-analysis.XXXXXX")
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
# The tree as it is on disk (tracked files, edits included), without build/.
git ls-files -z -c -o --exclude-standard | tar --null -T - -cf - 2>/dev/null | tar -xf - -C "$work"
target=firmware/fix/fix.c

declare -A body
body[clean]='int32_t fix_planted(const int32_t *p, int32_t x)
{
    return x > 3 ? p[0] : x;
}'
body[null]='int32_t fix_planted(const int32_t *p, int32_t x)
{
    if (x > 3) {
        p = NULL;
    }
    return *p; /* PLANTED */
}'
body[uninit]='#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
int32_t fix_planted(const int32_t *p, int32_t x)
{
    int32_t v;
    if (x > 3) {
        v = p[0];
    }
    return v; /* PLANTED */
}
#pragma GCC diagnostic pop'
body[bounds]='#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
int32_t fix_planted(const int32_t *p, int32_t x)
{
    const int32_t t[4] = {p[0], 1, 2, 3};
    const int32_t i = x > 3 ? 4 : (x & 3);
    return t[i]; /* PLANTED */
}
#pragma GCC diagnostic pop'

cp "$work/$target" "$work/$target.orig"
fails=0
for name in clean null uninit bounds; do
  { cat "$work/$target.orig"
    printf '\n/* planted by tests/check/analysis_selftest.sh */\nint32_t fix_planted(const int32_t *p, int32_t x);\n%s\n' "${body[$name]}"
  } >"$work/$target"
  line=$(grep -n 'PLANTED \*/' "$work/$target" | cut -d: -f1)
  for gate in scan-build cppcheck; do
    log="$work/$name.$gate.log"
    if [ "$gate" = scan-build ]; then
      (cd "$work" && tools/check/scan_build.sh --dir build/scan --pass host @B@/host/obj/${target%.c}.o) >"$log" 2>&1
    else
      (cd "$work" && tools/check/cppcheck.sh --robot $target) >"$log" 2>&1
    fi
    rc=$?
    hit=$(grep -m1 -E "^$target:$line:" "$log")
    if [ "$name" = clean ]; then
      if [ $rc -eq 0 ]; then echo "ok   $gate passes the clean file"
      else echo "FAIL $gate refused the clean file (exit $rc):"; tail -n 5 "$log" | sed 's/^/    /'; fails=$((fails + 1)); fi
    elif [ $rc -ne 0 ] && [ -n "$hit" ]; then
      echo "ok   $gate refuses the $name defect: ${hit#"$target:"}"
    else
      echo "FAIL $gate missed the $name defect at $target:$line (exit $rc):"; tail -n 5 "$log" | sed 's/^/    /'
      fails=$((fails + 1))
    fi
  done
done
cd "$top"
[ $fails -eq 0 ]
