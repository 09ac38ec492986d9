#!/bin/sh
# run_tests.sh: run every cmocka binary and every tests/*.test.sh; print one summary line
# (`tests: N passed, M failed, K skipped`) and write JUnit XML to $JUNIT_XML (default
# $BUILD/junit.xml): the cmocka binaries' own XML (CMOCKA_MESSAGE_OUTPUT=xml), one testcase per
# cmocka test, and one testcase per shell test.  A shell test passes with exit 0, is skipped with
# exit 77 (automake's convention; it prints a line with SKIP saying why, and exits 77 when any
# part of it was skipped) and fails with any other status.
BUILD=${BUILD:-build}
JUNIT_XML=${JUNIT_XML:-$BUILD/junit.xml}
pass=0; fail=0; skip=0; failed=""
R=$(mktemp -d "${TMPDIR:-/tmp}/dt2_tests.XXXXXX") || exit 2
trap 'rm -rf "$R"' EXIT
export BUILD R
# python3 resolved once: when it is a launcher (a pyenv shim: a shell script that finds the
# interpreter again on every call, ~0.1 s of CPU each, hundreds of calls), the tests call the
# interpreter it resolves to directly. The same interpreter runs; only the launcher is skipped.
py=$(python3 -c 'import sys; print(sys.executable)' 2>/dev/null)
if [ -x "$py" ] && [ "$py" != "$(command -v python3)" ]; then
    mkdir -p "$R/bin" && ln -s "$py" "$R/bin/python3" && PATH="$R/bin:$PATH" && export PATH
fi
# every cmocka binary and shell test, TEST_JOBS at a time (default: nproc; each shell test works
# in its own temp dir or tree copy), reported in name order; the longest ones first (by their CPU
# time alone, measured: $BUILD/test_times.tsv has each one's start, wall and CPU seconds) so that
# the pool drains evenly
{ ls tests/*.test.sh 2>/dev/null; for t in "$BUILD"/tests/test_*; do [ -x "$t" ] && echo "$t"; done; } |
    awk -v first="stable lock gate figures interrupt bad_inputs unit_sanitize fuzz families verdict_runs meshgen gate_input test_sparse hodge_real report progress test_covariant test_threads install" '
        BEGIN { n = split(first, f, " "); for (i = 1; i <= n; i++) w[f[i]] = i }
        { b = $0; sub(/.*\//, "", b); sub(/\.test\.sh$/, "", b); print ((b in w) ? w[b] : n + 1) "\t" $0 }' |
    sort -k1,1n -k2 | cut -f2 |
    xargs -P "${TEST_JOBS:-$(nproc 2>/dev/null || echo 2)}" -I{} sh -c 'n=$(basename "$1")
        t0=$(date +%s.%N)
        case $1 in *.test.sh) sh "$1" ;;
            *) CMOCKA_MESSAGE_OUTPUT=xml CMOCKA_XML_FILE="$R/$n.%g.xml" "$1" ;; esac > "$R/$n.out" 2>&1; echo $? > "$R/$n.rc"
        times > "$R/$n.times"   # not in a pipe: a subshell would count no children
        echo "$n $t0 $(date +%s.%N) $(tail -n 1 "$R/$n.times")" > "$R/$n.time"' _ {}
# per-test times: name, start (s after the first start), wall, CPU (user + system of the test's processes)
cat "$R"/*.time 2>/dev/null | awk -v OFS='\t' '{ gsub(/[ms]/, " ", $4); gsub(/[ms]/, " ", $5)
        split($4, u, " "); split($5, y, " "); t[NR] = $1; a[NR] = $2; w[NR] = $3 - $2
        c[NR] = u[1] * 60 + u[2] + y[1] * 60 + y[2]; if (NR == 1 || $2 < m) m = $2 }
    END { print "test", "start_s", "wall_s", "cpu_s"
          for (i = 1; i <= NR; i++) printf "%s\t%.1f\t%.1f\t%.1f\n", t[i], a[i] - m, w[i], c[i] }' |
    { read -r h; echo "$h"; sort -t "$(printf '\t')" -k4,4nr; } > "$BUILD/test_times.tsv.tmp" &&
    mv "$BUILD/test_times.tsv.tmp" "$BUILD/test_times.tsv"
# XML helpers: attribute values escaped; free text in CDATA (control characters dropped, "]]>" split)
xattr() { printf '%s' "$1" | tr -d '\000-\010\013\014\016-\037' | sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g; s/"/\&quot;/g' | tr '\n' ' '; }
xtext() { printf '<![CDATA['; tr -d '\000-\010\013\014\016-\037' | sed 's/]]>/]]]]><![CDATA[>/g'; printf ']]>'; }
wall() { awk '{ printf "%.3f", $3 - $2 }' "$R/$1.time" 2>/dev/null || printf 0; }
X=$R/junit.body
: > "$X"
for t in "$BUILD"/tests/test_*; do
    [ -x "$t" ] || continue
    n=$(basename "$t")
    rc=$(cat "$R/$n.rc" 2>/dev/null || echo 1)
    # the counts of every group of the binary, from its XML (tests, failures + errors, skipped)
    # shellcheck disable=SC2046
    set -- $(cat "$R/$n".*.xml 2>/dev/null | sed -n 's/.*<testsuite .*tests="\([0-9]*\)" failures="\([0-9]*\)" errors="\([0-9]*\)" skipped="\([0-9]*\)".*/\1 \2 \3 \4/p' |
        awk '{ t += $1; f += $2 + $3; k += $4 } END { print t + 0, f + 0, k + 0 }')
    nt=$1; f=$2; k=$3; np=$((nt - f - k))
    cat "$R/$n".*.xml 2>/dev/null | sed -e '/^<?xml/d' -e '/<\/*testsuites>/d' -e "s|<testcase name=|<testcase classname=\"$n\" name=|" >> "$X"
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        # crashed or failed outside a test (no XML, or XML without the failure): one failed testcase
        f=1
        { printf '  <testsuite name="%s" tests="1" failures="1" errors="0" skipped="0">\n' "$n"
          printf '    <testcase classname="%s" name="%s" time="%s"><failure message="exit status %s">' "$n" "$n" "$(wall "$n")" "$rc"
          tail -50 "$R/$n.out" 2>/dev/null | xtext; printf '</failure></testcase>\n  </testsuite>\n'; } >> "$X"
    fi
    echo "$n: $np passed, $f failed, $k skipped"
    if [ "$f" -gt 0 ]; then
        # each failed test's name and message (from the XML), then the end of the binary's output
        cat "$R/$n".*.xml 2>/dev/null | awk -v n="$n" '/<testcase / { t = $0; sub(/.* name="/, "", t); sub(/".*/, "", t) }
            /<failure/ { f = 1 } f { l = $0; gsub(/<\/?failure>|<!\[CDATA\[|\]\]>/, "", l); gsub(/^ +/, "", l); if (l != "") print n ": " t ": " l }
            /<\/failure>/ { f = 0 }' | head -20
        tail -5 "$R/$n.out" 2>/dev/null
        failed="$failed $n"
    fi
    pass=$((pass + np)); fail=$((fail + f)); skip=$((skip + k))
done
ns=0; nsf=0; nss=0
SX=$R/junit.shell
: > "$SX"
for s in tests/*.test.sh; do
    [ -f "$s" ] || continue
    n=$(basename "$s")
    rc=$(cat "$R/$n.rc" 2>/dev/null || echo 1)
    ns=$((ns + 1))
    printf '    <testcase classname="shell" name="%s" time="%s">' "$n" "$(wall "$n")" >> "$SX"
    if [ "$rc" = 0 ]; then
        pass=$((pass + 1)); echo "$n: ok"
    elif [ "$rc" = 77 ]; then
        skip=$((skip + 1)); nss=$((nss + 1))
        why=$(grep SKIP "$R/$n.out" 2>/dev/null | head -3)
        echo "$n: skipped${why:+ ($(echo "$why" | tr '\n' ' '))}"
        printf '<skipped message="%s"/>' "$(xattr "${why:-exit status 77}")" >> "$SX"
    else
        fail=$((fail + 1)); nsf=$((nsf + 1)); failed="$failed $n"
        tail -20 "$R/$n.out" 2>/dev/null
        echo "$n: FAILED"
        { printf '<failure message="exit status %s">' "$rc"; tail -50 "$R/$n.out" 2>/dev/null | xtext; printf '</failure>'; } >> "$SX"
    fi
    printf '<system-out>' >> "$SX"; tail -c 20000 "$R/$n.out" 2>/dev/null | xtext >> "$SX"; printf '</system-out></testcase>\n' >> "$SX"
done
{ printf '  <testsuite name="shell" tests="%d" failures="%d" errors="0" skipped="%d">\n' "$ns" "$nsf" "$nss"; cat "$SX"; printf '  </testsuite>\n'; } >> "$X"
mkdir -p "$(dirname "$JUNIT_XML")" &&
    { printf '<?xml version="1.0" encoding="UTF-8" ?>\n<testsuites>\n'; cat "$X"; printf '</testsuites>\n'; } > "$JUNIT_XML.tmp" &&
    mv "$JUNIT_XML.tmp" "$JUNIT_XML" || echo "run_tests.sh: cannot write $JUNIT_XML" >&2
[ -n "$failed" ] && echo "failed:$failed"
echo "tests: $pass passed, $fail failed, $skip skipped"
[ "$fail" -eq 0 ]
