#!/bin/bash
# ci_check.sh [ROOT] - the CI entry point is real: .ci/run is tracked by git, executable in git's
# index, not matched by any ignore rule, and runs `make test`. CI runs .ci/run on a clean clone, so
# a script that git ignores or that runs something else gates nothing (the `*.ci` rule once hid it).
# Prints "ok ..." or "FAIL ..." per rule; exits with the number of failed rules.
set -u
root=${1:-$(cd "$(dirname "$0")/../.." && pwd)}
fails=0
say() { if [ "$1" -eq 0 ]; then echo "ok   ci: $2"; else echo "FAIL ci: $3"; fails=$((fails + 1)); fi; }

if ! git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "FAIL ci: $root is not a git work tree, so nothing says what CI would see"; exit 1
fi
git -C "$root" ls-files --error-unmatch .ci/run >/dev/null 2>&1
say $? ".ci/run is tracked" ".ci/run is not tracked by git (git add .ci/run)"

mode=$(git -C "$root" ls-files -s .ci/run | cut -d' ' -f1)
[ "$mode" = 100755 ]; say $? ".ci/run is executable in git's index" \
  ".ci/run has mode '${mode:-none}' in git's index, not 100755 (git update-index --chmod=+x .ci/run)"

# --no-index: the rules themselves, even for a tracked file (git skips tracked files otherwise)
rule=$(git -C "$root" check-ignore --no-index -v .ci/run 2>/dev/null)
[ -z "$rule" ]; say $? ".ci/run matches no ignore rule" ".ci/run is ignored by $rule"

# a command line of the script (not a comment) that runs make with the target test
if [ -f "$root/.ci/run" ] && grep -vE '^[[:space:]]*#' "$root/.ci/run" \
     | grep -qE '(^|[[:space:];&|(])make([[:space:]]+-[^[:space:]]+)*[[:space:]]+test([[:space:];&|)<>]|$)'; then
  r=0; else r=1; fi
say $r ".ci/run runs make test" ".ci/run does not run \`make test\`"
exit "$fails"
