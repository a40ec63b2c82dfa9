#!/bin/bash
# ci_selftest.sh - proves that tests/check/ci_check.sh can fail: in a scratch git repository holding
# this tree's .gitignore and .ci/run, the check must pass, and must fail when .ci/run is untracked,
# ignored (the old `*.ci` rule), not executable, or runs something other than `make test`.
# Prints "ok ..." / "FAIL ..." and exits non-zero on a miss.
set -u
cd "$(dirname "$0")/../.."
top=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
g() { git -C "$d" -c user.name=selftest -c user.email=selftest@localhost "$@" >/dev/null 2>&1; }
fails=0

# make_copy NAME: a scratch repository with .gitignore and .ci/run committed as in this tree
make_copy() {
  d="$work/$1"; mkdir -p "$d/.ci"
  cp "$top/.gitignore" "$d/.gitignore"; cp "$top/.ci/run" "$d/.ci/run"; chmod +x "$d/.ci/run"
  g init -q; g add -f .gitignore .ci/run; g commit -q -m scratch
}

for name in intact untracked ignored not_executable other_target commented; do
  make_copy "$name"
  case "$name" in
    untracked) g rm -q --cached .ci/run ;;
    ignored) echo '*.ci' >>"$d/.gitignore" ;;
    not_executable) g update-index --chmod=-x .ci/run ;;
    other_target) sed -i 's/make test/make all/' "$d/.ci/run" ;;
    commented) sed -i 's/^\(.*make test.*\)$/# \1\ntrue/' "$d/.ci/run" ;;
  esac
  if tests/check/ci_check.sh "$d" >"$d.out" 2>&1; then got=accepted; else got=refused; fi
  want=refused; [ "$name" = intact ] && want=accepted
  if [ "$got" = "$want" ]; then
    echo "ok   ci check: $name copy $got ($(grep -m1 -o 'FAIL ci: .*' "$d.out" || echo 'all rules hold'))"
  else
    echo "FAIL ci check: $name copy $got, expected $want"; sed 's/^/    /' "$d.out"; fails=$((fails + 1))
  fi
done
[ "$fails" -eq 0 ] && echo "PASS: ci check self-test" || echo "FAIL: ci check self-test ($fails)"
exit "$fails"
