#!/bin/sh
# run.sh -- runs every libFuzzer target of BUILD/fuzzers for FUZZ_SECONDS
# each (make fuzz builds them). Seeds are made here from tests/data and a few
# inputs written below (BUILD/seeds, remade each run); what a target finds
# is kept in BUILD/corpus/NAME, so later local runs start from it. A crash,
# leak, sanitizer report or timeout fails the target; its input is kept in
# BUILD/artifacts/NAME-*. Prints 'ok'/'not ok' per target and a final
# 'N passed, M failed'.
#
#   BUILD=build/fuzz FUZZ_SECONDS=60 tests/fuzz/run.sh [TARGET...]
set -u
cd "$(dirname "$0")/../.." || exit 1
BUILD=${BUILD:-build/fuzz}
SECS=${FUZZ_SECONDS:-60}
DATA=tests/data
SEEDS=$BUILD/seeds
pass=0
fail=0

# ------------------------------------------------------------------ seeds
rm -rf "$SEEDS"
mkdir -p "$SEEDS" "$BUILD/corpus" "$BUILD/artifacts"
for t in obj ply gzip field request multipart query; do mkdir -p "$SEEDS/fuzz_$t"; done
cp "$DATA"/*.obj "$DATA"/*.off "$DATA"/*.json "$SEEDS/fuzz_obj/"
cp "$DATA"/ply_*.ply "$SEEDS/fuzz_ply/"
for f in "$DATA"/gzip_*.gz; do # first byte: the coding and piece size (fuzz_gzip.c)
    { printf '\040'; cat "$f"; } >"$SEEDS/fuzz_gzip/$(basename "$f")"
done
i=0
for s in 'radial:0,0,0' 'radial-vertex:3' 'constant:1,0,0' 'curvature-min' 'feature:0.5' \
    "$(printf '1 0 0\n-\n0 1 0\n')"; do
    i=$((i + 1))
    printf '%s' "$s" >"$SEEDS/fuzz_field/seed$i"
done
cp "$DATA"/api_square.json "$SEEDS/fuzz_request/"
printf 'beta=30' >"$SEEDS/fuzz_request/beta"
printf 'grid=8x8' >"$SEEDS/fuzz_request/grid"
printf '{"obj": "v 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 3\\n", "beta": [0, 10], "grid": [4, 4]}' \
    >"$SEEDS/fuzz_request/obj"
# multipart: the Content-Type's parameters on the first line, then the body.
part() { # part NAME [FILENAME] < DATA
    printf -- '--XyZ\r\nContent-Disposition: form-data; name="%s"%s\r\n\r\n' "$1" \
        "${2:+; filename=\"$2\"}"
    cat
    printf '\r\n'
}
for m in http_tiny.obj api_square.off api_square.json; do
    {
        printf '; boundary=XyZ\n'
        part mesh "$m" <"$DATA/$m"
        printf '30' | part beta
        printf '4x4' | part grid
        printf -- '--XyZ--\r\n'
    } >"$SEEDS/fuzz_multipart/$m"
done
{
    printf '; boundary="a b"\n'
    printf -- '--a b\r\nContent-Disposition: form-data; name="params"\r\n\r\n{"beta": 5}\r\n'
    printf -- '--a b\r\nContent-Disposition: form-data; name="mesh"; filename="m.obj"\r\n'
    printf 'Content-Type: model/obj\r\n\r\n'
    cat "$DATA/http_tiny.obj"
    printf '\r\n--a b--\r\n'
} >"$SEEDS/fuzz_multipart/quoted"
# query: the Accept value, the Content-Type value, then NAME=VALUE lines.
printf 'application/json\nmodel/obj\nbeta=30\ngrid=8x8\nscheme=clamped\n' >"$SEEDS/fuzz_query/json"
printf '*/*\napplication/json\noutput=picture\npicture=grid\ngrid=4x4\n' >"$SEEDS/fuzz_query/picture"
printf 'image/png;q=0.9, image/svg+xml\ntext/plain; charset=utf-8\noutput=picture\nsize=64\n' \
    >"$SEEDS/fuzz_query/accept"
printf '\n\nformat=ply\nbeta=auto\nfield=radial:0,0,0\nsmooth=1\n' >"$SEEDS/fuzz_query/auto"
printf 'model/obj\n\noutput=grid\ngrid=3x5\ncorners=0,2,8,6\n' >"$SEEDS/fuzz_query/grid"

# ---------------------------------------------------------------- targets
max_len() {
    case $1 in
    fuzz_field) echo 4096 ;;
    fuzz_query) echo 2048 ;;
    *) echo 65536 ;;
    esac
}
run_target() { # run_target PATH
    name=$(basename "$1")
    corpus=$BUILD/corpus/$name
    log=$BUILD/$name.log
    mkdir -p "$corpus"
    dict=""
    [ "$name" = fuzz_ply ] && dict=-dict=tests/fuzz/ply.dict
    # shellcheck disable=SC2086 # $dict is one word or none
    "$1" -max_total_time="$SECS" -timeout=20 -rss_limit_mb=2048 -max_len="$(max_len "$name")" \
        -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/$name-" $dict \
        "$corpus" "$SEEDS/$name" >"$log" 2>&1
    rc=$?
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -n 1)
    if [ "$rc" -eq 0 ] && [ -n "$runs" ]; then
        echo "ok - $name: ${runs} runs in ${SECS} s, ${cov:-cov: ?}, corpus $(ls "$corpus" | wc -l) inputs"
        pass=$((pass + 1))
    else
        echo "not ok - $name (exit $rc): $(grep -m 1 -E 'ERROR|SUMMARY|deadly|Timeout' "$log")"
        grep -E '^(==|SUMMARY|    #[0-9])' "$log" | head -n 25
        echo "# input kept as $(ls -t "$BUILD/artifacts/$name-"* 2>/dev/null | head -n 1); log $log"
        fail=$((fail + 1))
    fi
}

if [ $# -gt 0 ]; then
    for t in "$@"; do run_target "$BUILD/fuzzers/$t"; done
else
    found=0
    for bin in "$BUILD"/fuzzers/fuzz_*; do
        [ -x "$bin" ] || continue
        found=1
        run_target "$bin"
    done
    [ "$found" -eq 1 ] || { echo "not ok - no fuzz targets in $BUILD/fuzzers (make fuzz builds them)"; fail=1; }
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
