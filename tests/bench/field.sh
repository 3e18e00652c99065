#!/bin/sh
# tests/bench/field.sh -- the direction-field benchmark (issue 9 §5), called
# by run.sh: bench_field times smoothing (soft on a full noisy field, hard on
# a sparse one) and every generator on bumpy patches, against the
# parameterization solve of the same mesh in the same run, and prints
# medians. Writes nothing.
#
# Environment: BUILD (build), BENCH_FIELD_SIZES (faces, "100000 1000000"),
# BENCH_FIELD_RUNS (3; always 1 at 500k faces and more).
BUILD=${BUILD:-build}
FIELD_BENCH=$BUILD/bench/bench_field
echo
echo "== fields: smoothing and generators (medians, ms; /solve = ratio to the" \
    "parameterization solve of the same mesh)"
if [ ! -x "$FIELD_BENCH" ]; then
    echo "bench: $FIELD_BENCH is missing (run it through 'make bench')" >&2
    failed=1
else
    # shellcheck disable=SC2086 # a list of sizes, split on purpose
    OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} \
        "$FIELD_BENCH" ${BENCH_FIELD_SIZES:-100000 1000000} || failed=1
fi
