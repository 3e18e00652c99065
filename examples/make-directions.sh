#!/bin/sh
# make-directions.sh MESH.obj [LENGTH] > directions.txt
# A radial direction field for an OBJ triangle patch: for every face, in face
# order, the vector from the patch centroid (the mean of its vertices) to the
# face centroid, scaled so that the longest one has length LENGTH (default
# 0.5). One "x y z" line per face, as --directions and the HTTP API expect.
# beta_max scales as 1/|h|^2 (unit-length fields give a median near 3 to 5),
# so LENGTH sets which range of --beta is interesting; see README.md here.
set -eu
[ $# -ge 1 ] || { echo "usage: $0 MESH.obj [LENGTH]" >&2; exit 2; }
awk -v L="${2:-0.5}" '
    $1 == "v" { nv++; x[nv] = $2; y[nv] = $3; z[nv] = $4; sx += $2; sy += $3; sz += $4 }
    $1 == "f" {
        nf++
        for (k = 2; k <= 4; k++) { split($k, p, "/"); i = p[1] + 0; if (i < 0) i += nv + 1; f[nf, k - 1] = i }
    }
    END {
        cx = sx / nv; cy = sy / nv; cz = sz / nv; m = 0
        for (t = 1; t <= nf; t++) {
            a = f[t, 1]; b = f[t, 2]; c = f[t, 3]
            hx[t] = (x[a] + x[b] + x[c]) / 3 - cx
            hy[t] = (y[a] + y[b] + y[c]) / 3 - cy
            hz[t] = (z[a] + z[b] + z[c]) / 3 - cz
            n = sqrt(hx[t] ^ 2 + hy[t] ^ 2 + hz[t] ^ 2); if (n > m) m = n
        }
        s = m > 0 ? L / m : 0
        for (t = 1; t <= nf; t++) printf "%.9g %.9g %.9g\n", s * hx[t], s * hy[t], s * hz[t]
    }' "$1"
