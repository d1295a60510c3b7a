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

# Fuzz the parsers for a bounded time (FUZZ_SECONDS each, default 30), from the corpora in
# tests/fuzz/corpus; new inputs go to a temporary folder, not into the tree.
if command -v clang >/dev/null; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DFC_FUZZ=ON -DFC_WITH_OPENCV=OFF -DFC_BUILD_TESTS=OFF >/dev/null
  cmake --build build-fuzz -j"$jobs" --target fuzz_csv fuzz_feed_json fuzz_shapes
  for f in csv:fuzz_csv json:fuzz_feed_json shapes:fuzz_shapes; do
    corpus=${f%%:*} bin=${f##*:}
    tmp=$(mktemp -d) rc=0
    mkdir "$tmp/new"
    # the status of the fuzzer itself: under pipefail, "fuzzer | grep || true" left
    # PIPESTATUS to "true" exactly when the fuzzer failed, so a crash passed
    ./build-fuzz/tests/fuzz/"$bin" -max_total_time="${FUZZ_SECONDS:-30}" -max_len=4096 -print_final_stats=1 \
      "$tmp/new" tests/fuzz/corpus/"$corpus" >"$tmp/log" 2>&1 || rc=$?
    grep -E "stat::number_of_executed_units|ERROR|SUMMARY" "$tmp/log" || true
    [[ $rc -eq 0 ]] || tail -40 "$tmp/log" >&2
    rm -rf "$tmp"
    [[ $rc -eq 0 ]] || { echo "feedcov: $bin found a crash (exit $rc)" >&2; exit 1; }
  done
fi
