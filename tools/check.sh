#!/usr/bin/env bash
# The README's second command (and CI's): install what is missing, then build and run the
# whole test suite twice: a warnings-as-errors release build and an ASan+UBSan build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh --test
# under CI (CI set; .ci/run sets it) a missing tool fails the check instead of being skipped
source tests/cli/ci.sh
jobs=$(nproc)
if command -v clang-format >/dev/null; then
  files=$(git ls-files '*.c' '*.h' '*.cpp' '*.hpp' 2>/dev/null || true)
  if [[ -n "$files" ]] && ! clang-format --dry-run --Werror $files 2>/tmp/feedcov-format.log; then
    head -20 /tmp/feedcov-format.log >&2
    echo "feedcov: clang-format check failed (run: clang-format -i \$(git ls-files '*.c' '*.h' '*.cpp'))" >&2
    exit 1
  fi
else
  fc_missing "clang-format (the format check)" || exit 1
fi
cmake -S . -B build-check -DCMAKE_BUILD_TYPE=Release -DFC_WERROR=ON >/dev/null
cmake --build build-check -j"$jobs"
ctest --test-dir build-check --output-on-failure -j"$jobs"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DFC_WERROR=ON -DFC_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" -LE slow

# The main commands under valgrind's memcheck, on the Release build (no error, no leak;
# third-party suppressions in tests/valgrind.supp).
bash tests/valgrind.sh build-check

# Fuzz the parsers, the command line and the image front end for a bounded time
# (FUZZ_SECONDS each, default 30), from the corpora in tests/fuzz/corpus; new inputs go to
# a temporary folder, not into the tree; a crashing input is written to the current
# folder (crash-*, leak-*, timeout-*, oom-*).
# (The status is taken from the fuzzer itself, not from a pipeline: under pipefail,
# "fuzzer | grep || true" leaves PIPESTATUS to "true" exactly when the fuzzer fails.)
fuzz() { # fuzz BUILD_DIR HARNESS CORPUS [libFuzzer flags]
  local dir=$1 bin=$2 corpus=$3 tmp rc=0
  shift 3
  tmp=$(mktemp -d)
  mkdir "$tmp/new"
  "$dir/tests/fuzz/$bin" -max_total_time="${FUZZ_SECONDS:-30}" -max_len=4096 -timeout=60 \
    -print_final_stats=1 -artifact_prefix="$PWD/" "$@" "$tmp/new" "$PWD/tests/fuzz/corpus/$corpus" \
    >"$tmp/log" 2>&1 || rc=$?
  grep -E "stat::number_of_executed_units|ERROR|SUMMARY|Test unit written" "$tmp/log" |
    sed "s/^/$bin: /" || true
  [[ $rc -eq 0 ]] || tail -40 "$tmp/log" >&2
  rm -rf "$tmp"
  [[ $rc -eq 0 ]] || { echo "feedcov: $bin found a crash (exit $rc)" >&2; exit 1; }
}
if command -v clang >/dev/null; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DFC_FUZZ=ON -DFC_WITH_OPENCV=OFF -DFC_BUILD_TESTS=OFF >/dev/null
  cmake --build build-fuzz -j"$jobs" --target fuzz_csv fuzz_feed_json fuzz_shapes fuzz_mixture fuzz_sieves fuzz_edits fuzz_cli
  fuzz build-fuzz fuzz_csv csv
  fuzz build-fuzz fuzz_feed_json json
  fuzz build-fuzz fuzz_shapes shapes
  fuzz build-fuzz fuzz_mixture mixture
  fuzz build-fuzz fuzz_sieves sieves
  fuzz build-fuzz fuzz_edits edits
  fuzz build-fuzz fuzz_cli cli -dict="$PWD/tests/fuzz/cli.dict" -close_fd_mask=2
  # the image front end needs OpenCV: a build of its own
  CC=clang CXX=clang++ cmake -S . -B build-fuzz-image -DFC_FUZZ=ON -DFC_WITH_OPENCV=ON -DFC_BUILD_TESTS=OFF >/dev/null
  cmake --build build-fuzz-image -j"$jobs" --target fuzz_image fuzz_image_file fuzz_kernels fuzz_camera_json fuzz_image_opts
  fuzz build-fuzz-image fuzz_image image -close_fd_mask=2
  fuzz build-fuzz-image fuzz_image_file image_file -close_fd_mask=2
  fuzz build-fuzz-image fuzz_kernels kernels
  fuzz build-fuzz-image fuzz_camera_json camera_json
  fuzz build-fuzz-image fuzz_image_opts image_opts -close_fd_mask=2
else
  fc_missing "clang (the fuzzers)" || exit 1
fi
