#!/bin/sh
# sanitize_run.test.sh: the harness built with ASan + UBSan ($BUILD/asan/bin/harness, `make
# sanitize`) runs a planar, a concave and a spherical case with all three variants on small
# meshgen meshes: zero sanitizer reports (any report aborts the run) and a sane TSV.
BUILD=${BUILD:-build}
H=$BUILD/asan/bin/harness MG=$BUILD/bin/meshgen
[ -x "$H" ] || { echo "missing $H (make sanitize)"; exit 1; }
[ -x "$MG" ] || { echo "missing $MG"; exit 1; }
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
"$MG" disk --h 0.15 -o "$T/disk.off" > /dev/null || exit 1
"$MG" concave --h 0.15 -o "$T/concave.off" > /dev/null || exit 1
"$MG" sphere --h 0.3 -o "$T/sphere.off" > /dev/null || exit 1
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
bad=0
for c in disk-green concave-pink sphere-yellow fig2-sphere; do
    dom=$(sed -n 's/^domain *= *//p' "cases/$c.ini")
    if ! "$H" run --case "cases/$c.ini" --mesh "$T/$dom.off" --variant all --format tsv --header > "$T/out" 2> "$T/err"; then
        echo "FAIL: $c: $(head -5 "$T/err")"; bad=1; continue
    fi
    if [ -s "$T/err" ]; then echo "FAIL: $c: sanitizer or error output: $(head -5 "$T/err")"; bad=1; continue; fi
    n=$(tail -n +2 "$T/out" | wc -l)
    [ "$n" -eq 3 ] || { echo "FAIL: $c: $n rows, want 3"; bad=1; continue; }
    echo "ok: $c under ASan/UBSan: $(tail -n +2 "$T/out" | cut -f4,9 | tr '\t\n' '= ' )"
done
exit $bad
