#!/usr/bin/env bash
# GIVEN covmission
# WHEN --drop-nav / --drop-tiles get a value that is not a fraction in [0, 1)
# THEN it exits 2 with a message naming the option and the value
set -uo pipefail
exe=$1 work=$2
rm -rf "$work"; mkdir -p "$work"
fail=0
for args in "--drop-nav 1.5" "--drop-nav -0.1" "--drop-nav 1" "--drop-tiles abc" "--drop-tiles nan" \
            "--drop-tiles 0.3x" "--drop-nav inf"; do
  set -- $args
  "$exe" "$1" "$2" --out "$work/out" --no-images --quiet > "$work/stdout" 2> "$work/stderr"
  rc=$?
  if [ "$rc" -ne 2 ]; then echo "FAIL: '$args' exited $rc, want 2"; fail=1; fi
  if ! grep -q -- "$1 '$2' must be a fraction in \[0, 1)" "$work/stderr"; then
    echo "FAIL: '$args': message does not name the value:"; cat "$work/stderr"; fail=1
  fi
done
[ "$fail" -eq 0 ] && echo OK
exit $fail
