#!/usr/bin/env bash
# cmake --install puts the program, the library, its headers and feedcov.pc in a prefix, and
# a program using only pkg-config builds and runs against it.
# Usage: install.sh BUILD_DIR WORK_DIR CC
set -eu
source "$(dirname "$0")/ci.sh"
B=$1
W=$2
CC=${3:-cc}
rm -rf "$W" && mkdir -p "$W"
cmake --install "$B" --prefix "$W/inst" >/dev/null
export PKG_CONFIG_PATH="$W/inst/lib/pkgconfig"
cat >"$W/ex.c" <<'C'
#include <stdio.h>
#include <feedcov/predict.h>
int main(void)
{
    fc_feed *f;
    fc_error e;
    fc_prediction p;
    if (fc_feed_identical(1.0, &f, &e) != FC_OK || fc_predict(f, NULL, &p, &e) != FC_OK)
        return 1;
    printf("%.6f %.6f\n", p.omega_opt, p.rho_free_max);
    fc_feed_free(f);
    return 0;
}
C
# shellcheck disable=SC2046
"$CC" -std=c11 -Wall -Werror "$W/ex.c" $(pkg-config --cflags --libs feedcov) -Wl,-rpath,"$W/inst/lib" -o "$W/ex"
out=$("$W/ex")
[[ "$out" == "0.250000 0.091970" ]] || { echo "FAIL: example printed '$out'"; exit 1; }
"$W/inst/bin/feedcov" --version | grep -q '^feedcov ' || { echo "FAIL: installed feedcov"; exit 1; }
for h in status.h feed.h predict.h io.h version.h; do
  [[ -f "$W/inst/include/feedcov/$h" ]] || { echo "FAIL: $h not installed"; exit 1; }
done
n=4
# the image front end's shared library exports its C API and nothing else
for so in "$W"/inst/lib*/libfeedcov_image.so.*.*; do
  [[ -f $so ]] || continue
  if command -v nm >/dev/null; then
    others=$(nm -D --defined-only "$so" | awk '{print $3}' | grep -v '^fc_image_' || true)
    [[ -z $others ]] || { echo "FAIL: $so exports $(echo "$others" | head -3 | tr '\n' ' ')"; exit 1; }
    [[ $(nm -D --defined-only "$so" | grep -c ' fc_image_') -ge 9 ]] || { echo "FAIL: $so lacks the C API"; exit 1; }
    n=$((n + 1))
  else
    fc_missing "nm (the exported symbols check)" || exit 1
  fi
done
echo "cli_install: $n passed, 0 failed"
