#!/bin/sh
# tests/bench/approx.sh -- the approximation figures' cost (issue 10 §1)
# next to the solve, on generated bumpy disks: ~1k vertices at 32x32, ~10k
# at 64x64 and 256x256, ~100k at 256x256, and ~1M at 256x256 when
# BENCH_APPROX_1M=1 (about 30 s and 3 GB). CPU milliseconds, medians, one
# run of bench_approx per row. Writes nothing into the tree. Environment:
# BUILD (build), BENCH_RUNS (5; 3 at 100k, 1 at 1M).
BUILD=${BUILD:-build}
BENCH=$BUILD/bench/bench_approx
GEN=$BUILD/bench/gen_mesh
for tool in "$BENCH" "$GEN"; do
    [ -x "$tool" ] || { echo "approx.sh: $tool is missing (run 'make bench')" >&2; exit 1; }
done
RUNS=${BENCH_RUNS:-5}
tmp=$(mktemp -d /tmp/anisoparam-approx.XXXXXX) || exit 1
trap 'rm -rf "$tmp"' EXIT
echo "== approximation cost: reference build + one full measurement vs the solve (CPU ms)"
echo "| vertices | faces | grid | solve | reference | measure | (ref + measure) / solve | rms | rms_back |"
echo "|---|---|---|---|---|---|---|---|---|"
row() { # N GRID RUNS
    "$GEN" disk "$1" "$tmp/d$1.obj" "$tmp/d$1.txt" >/dev/null || exit 1
    "$BENCH" cost "$tmp/d$1.obj" "$2" "$3" || exit 1
}
row 1000 32 "$RUNS"
row 10000 64 "$RUNS"
row 10000 256 "$RUNS"
row 100000 256 3
if [ "${BENCH_APPROX_1M:-0}" = 1 ]; then
    row 1000000 256 1
fi
