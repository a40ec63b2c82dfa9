#!/bin/bash
# format_check.sh - the one format (.clang-format, clang-format-14): `make format-check` (part of
# make test) lists every C source and header that clang-format would change and exits 1 if
# any; `tools/check/format_check.sh --fix` (make format) rewrites them in place.
# The files: every tracked *.c and *.h, and new ones not ignored (git ls-files), so nothing
# under build/ (generated code: lcm-gen's, the compiled-in scenario). Left as their writer
# makes them: the decision trees tools/c45 generates (firmware/state/st_tree_*.c, "GENERATED
# ... do not edit"), which make state-tables rewrites whole.
set -u
cd "$(dirname "$0")/../.."
CLANG_FORMAT=${CLANG_FORMAT:-clang-format-14}
command -v "$CLANG_FORMAT" >/dev/null || { echo "format_check: $CLANG_FORMAT not found (tools/bootstrap/bootstrap.sh quality)" >&2; exit 2; }
mapfile -t files < <(git ls-files -c -o --exclude-standard '*.c' '*.h' | grep -v '^build/' |
                     grep -vE '^firmware/state/st_tree_[a-z]+\.c$' | sort -u)
if [ "${1:-}" = --fix ]; then
  "$CLANG_FORMAT" -i --style=file "${files[@]}"
  echo "format: ${#files[@]} files formatted"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  if ! "$CLANG_FORMAT" --dry-run --Werror --style=file "$f" >/dev/null 2>&1; then
    n=$("$CLANG_FORMAT" --style=file "$f" | diff "$f" - | grep -c '^>')
    echo "$f: $n lines differ from make format's"
    bad=$((bad + 1))
  fi
done
echo "format: $bad of ${#files[@]} files need make format"
[ "$bad" -eq 0 ]
