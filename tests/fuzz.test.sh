#!/bin/sh
# fuzz.test.sh: the short deterministic fuzz pass of make test: every libFuzzer target (OFF, OBJ, MSH, PLY,
# case INI, polygon readers) 20000 runs with seed 1 from its seeds, after replaying the kept
# crash inputs in fuzz/regress/ (fuzz/run.sh; `make fuzz` and the nightly run more).
BUILD=${BUILD:-build}
out=$(BUILD="$BUILD" ./fuzz/run.sh --runs 20000 --seed 1 2>&1); rc=$?
printf '%s\n' "$out"
exit $rc
