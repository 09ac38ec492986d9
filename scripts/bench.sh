#!/bin/sh
# bench.sh: run the covariant-derivative benchmark (median timings; not a test).  Extra args: OFF meshes.
BUILD=${BUILD:-build}
exec "$BUILD/bin/bench-cov" --drivers "$@"
