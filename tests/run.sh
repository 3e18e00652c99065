#!/bin/sh
# Runs every test program and script, sums their 'N passed, M failed' lines
# and prints the total. Exit status 1 if anything failed or did not report.
BUILD=${BUILD:-build}
export BUILD
# The HTTP tests record every answer they get here; tests/scripts/openapi.sh
# then checks each one against the OpenAPI document (AP_HTTP_RECORD= turns
# the recording off).
AP_HTTP_RECORD=${AP_HTTP_RECORD-$BUILD/http-responses}
export AP_HTTP_RECORD
if [ -n "$AP_HTTP_RECORD" ]; then
    rm -rf "$AP_HTTP_RECORD" && mkdir -p "$AP_HTTP_RECORD"
fi
total_pass=0
total_fail=0
log=$(mktemp)
trap 'rm -f "$log"' EXIT

run_one() {
    name=$1; shift
    echo "== $name"
    "$@" >"$log" 2>&1
    rc=$?
    cat "$log"
    line=$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$log" | tail -1)
    if [ -z "$line" ]; then
        echo "not ok - $name reported no result (exit $rc)"
        total_fail=$((total_fail + 1))
        return
    fi
    p=$(echo "$line" | sed -E 's/^([0-9]+) passed.*/\1/')
    f=$(echo "$line" | sed -E 's/^[0-9]+ passed, ([0-9]+) failed.*/\1/')
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; echo "not ok - $name exited $rc"; fi
    total_pass=$((total_pass + p))
    total_fail=$((total_fail + f))
}

for t in "$BUILD"/tests/test_*; do
    [ -x "$t" ] && run_one "$(basename "$t")" "$t"
done
for t in "$BUILD"/tests/http_*; do
    [ -x "$t" ] && run_one "$(basename "$t")" "$t"
done
for t in tests/scripts/*.sh; do
    [ -f "$t" ] && run_one "$(basename "$t")" sh "$t"
done

echo
echo "$total_pass passed, $total_fail failed"
[ "$total_fail" -eq 0 ]
