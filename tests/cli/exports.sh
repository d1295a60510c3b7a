#!/usr/bin/env bash
# libfeedcov.so exports the functions declared in the public headers, and nothing else.
# Usage: exports.sh LIBFEEDCOV_SO INCLUDE_DIR BUILD_INCLUDE_DIR
set -u
LIB=$1
shift
# the headers of libfeedcov (image.h is libfeedcov_image's)
headers=$(for d in "$@"; do ls "$d"/feedcov/*.h; done | grep -v '/image\.h$')
# functions declared there (outside comments)
decls=$(grep -hv '^ *\(/\*\|\*\)' $headers | grep -Eo '\bfc_[a-z0-9_]+\(' | sed 's/($//' | sort -u)
fail=0
syms=$(nm -D --defined-only "$LIB" | awk '$2 ~ /^[TDBRVW]$/ {print $3}' | sed 's/@.*//' | sort -u)
[[ -n "$syms" ]] || { echo "FAIL: no exported symbols in $LIB"; exit 1; }
for s in $syms; do
  if ! grep -qx "$s" <<<"$decls"; then
    echo "FAIL: $s is exported but not declared in a public header"
    fail=$((fail + 1))
  fi
done
# and every public function is there
for s in $decls; do
  grep -qx "$s" <<<"$syms" || { echo "FAIL: $s is declared but not exported"; fail=$((fail + 1)); }
done
echo "exports: $(wc -w <<<"$syms") symbols, $fail failure(s)"
[[ $fail -eq 0 ]]
