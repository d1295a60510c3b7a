#!/usr/bin/env bash
# The README's second command (and CI's): install what is missing, then build and run the
# whole test suite twice: a warnings-as-errors release build and an ASan+UBSan build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh --test
jobs=$(nproc)
if command -v clang-format >/dev/null; then
  files=$(git ls-files '*.c' '*.h' '*.cpp' '*.hpp' 2>/dev/null || true)
  if [[ -n "$files" ]] && ! clang-format --dry-run --Werror $files 2>/tmp/feedcov-format.log; then
    head -20 /tmp/feedcov-format.log >&2
    echo "feedcov: clang-format check failed (run: clang-format -i \$(git ls-files '*.c' '*.h' '*.cpp'))" >&2
    exit 1
  fi
fi
cmake -S . -B build-check -DCMAKE_BUILD_TYPE=Release -DFC_WERROR=ON >/dev/null
cmake --build build-check -j"$jobs"
ctest --test-dir build-check --output-on-failure -j"$jobs"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DFC_WERROR=ON -DFC_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" -LE slow
