#!/bin/sh
# alloc_fail.test.sh: mesh build, covariant operator (+ Lie bracket), prepared operator, heat setup (+ one
# distance; alone and sharing factors between objects) with the n-th allocation failing, for
# every n up to their allocation count (the library's own and CHOLMOD's): each returns
# DT2_ERR_NOMEM (or succeeds when the failure is harmless, e.g. a shrinking realloc), under
# ASan + UBSan, with no leak (LeakSanitizer after every run) and no crash.  Single-threaded so
# that the count is deterministic.
BUILD=${BUILD:-build}
X=$BUILD/asan/bin/alloc_fail
[ -x "$X" ] || { echo "missing $X (make $X)"; exit 1; }
OMP_NUM_THREADS=1 ASAN_OPTIONS=detect_leaks=1 "$X"
