#!/bin/sh
# tests/bench/auto.sh -- issue 10's benchmark, called by run.sh: the `auto`
# table (isotropic vs auto forward RMS on every shared mesh and the generated
# feature patches, grids 32x32 and 64x64) and the cost of the approximation
# figures next to the solve (tests/bench/approx.sh). Writes nothing into the
# tree. Environment: BUILD (build), AP_MESHES, BENCH_GRIDS ("32 64").
BUILD=${BUILD:-build}
root=$(cd "$(dirname "$0")/../.." && pwd)
export AP_MESHES=${AP_MESHES:-$root/tests/data/meshes}
AUTO=$BUILD/bench/bench_auto_product
GEN=$BUILD/bench/gen_mesh
for tool in "$AUTO" "$GEN"; do
    [ -x "$tool" ] || { echo "auto.sh: $tool is missing (run 'make bench')" >&2; exit 1; }
done
tmp=$(mktemp -d /tmp/anisoparam-auto.XXXXXX) || exit 1
trap 'rm -rf "$tmp"' EXIT
echo "== auto through the product (api_solve, beta=0 vs beta=auto; CPU time, one thread)"
"$BUILD/bench/bench_auto_product" || exit 1
"$root/tests/bench/approx.sh"
