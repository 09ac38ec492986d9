#!/bin/sh
# hodge_real.test.sh: genus counts on real closed meshes (libcgal-demo's eight.off, genus 2, and
# elephant.off, genus 3): dt2-eigen finds 2g zero eigenvalues; dt2-refine's Loop levels keep the
# vertex numbering scripts/selfconv.py relies on and the Cauchy differences shrink; bad inputs
# of dt2-eigen / dt2-refine fail with one line.
set -u
cd "$(dirname "$0")/.." || exit 1
B=${BUILD:-build}/bin
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT INT TERM
fail() { echo "hodge_real.test.sh: FAIL: $*"; exit 1; }
./scripts/realmeshes.sh "$T" eight elephant || fail "realmeshes.sh (libcgal-demo installed?)"
for mg in eight:2 elephant:3; do
    m=${mg%:*} g=${mg#*:}
    row=$("$B/dt2-eigen" --mesh "$T/$m.off" --nev 10 --no-header 2>/dev/null) || fail "dt2-eigen $m"
    genus=$(printf '%s\n' "$row" | cut -f6) nzero=$(printf '%s\n' "$row" | cut -f7)
    [ "$genus" = "$g" ] || fail "$m: genus $genus from the Euler characteristic, expected $g"
    [ "$nzero" = $((2 * g)) ] || fail "$m: $nzero zero eigenvalues, expected $((2 * g)): $row"
    # the next eigenvalue is well away from zero (a clear gap, not a threshold accident)
    nxt=$(printf '%s\n' "$row" | cut -f11 | cut -d, -f$((2 * g + 1)))
    awk -v x="$nxt" 'BEGIN { exit !(x > 1e-3) }' || fail "$m: first nonzero eigenvalue $nxt"
done
# the eigenbasis is canonical: ARPACK's basis of the twisted torus's harmonic pair changes with
# --nev (another Krylov process; across machines, with the BLAS kernels), and with it omega and
# |omega|_M in the 6th digit; dt2-eigen's canonical basis of each eigen-cluster must not.  Also
# elephant.off's 6 harmonic forms (alpha, beta: two of them).
"$B/param-mesh" torus --nu 64 --nv 22 --R 1 --r 0.35 --twist 1 -o "$T/tt.off" > /dev/null || fail "param-mesh"
for m in tt elephant; do
    w=""
    for n in 8 9 12; do
        x=$("$B/dt2-eigen" --mesh "$T/$m.off" --nev $n --no-header 2>/dev/null | cut -f10) || fail "dt2-eigen $m --nev $n"
        [ -z "$w" ] || [ "$x" = "$w" ] || fail "$m: |omega|_M $x with --nev $n, $w with --nev 8: the eigenbasis is not canonical"
        w=$x
    done
done
# Loop levels and the self-convergence script (2 levels of eight.off)
"$B/dt2-refine" loop --levels 2 "$T/eight.off" "$T/L" || fail "dt2-refine loop"
[ -s "$T/L1.off" ] && [ -s "$T/L2.off" ] || fail "no Loop levels"
PY=""
for p in ${PYTHON:-} python3 /usr/bin/python3; do "$p" -c 'import numpy' 2>/dev/null && { PY=$p; break; }; done
[ -n "$PY" ] || fail "no python3 with numpy"
"$PY" scripts/selfconv.py --levels "$T/eight.off" "$T/L1.off" "$T/L2.off" --eigen "$B/dt2-eigen" --nev 8 \
    --tmp "$T/sc" --out "$T/sc.tsv" || fail "selfconv.py"
awk -F'\t' 'NR == 2 { a = $5; w = $7 } NR == 3 { exit !($5 < 0.7 * a && $7 < 0.7 * w && $4 == 4) }' "$T/sc.tsv" ||
    fail "Cauchy differences do not shrink: $(cat "$T/sc.tsv")"
# a mesh that is not a Loop level of the previous one is refused
"$PY" scripts/selfconv.py --levels "$T/eight.off" "$T/L2.off" "$T/L1.off" --eigen "$B/dt2-eigen" --tmp "$T/sc" \
    --out "$T/bad.tsv" 2> "$T/err" && fail "wrong level order accepted"
grep -q "not a Loop level" "$T/err" || fail "level order message: $(cat "$T/err")"
# dt2-refine remesh: well-shaped triangles (Lindstrom-Turk simplify may leave slivers), about
# the asked face count, the genus kept (eight.off stays genus 2 with 4 harmonic forms)
"$B/dt2-refine" remesh --faces 400 "$T/eight.off" "$T/r.off" 2> "$T/err" || fail "dt2-refine remesh: $(cat "$T/err")"
ang=$(sed -n 's/.*min angle \([0-9.]*\) deg/\1/p' "$T/err")
awk -v a="$ang" 'BEGIN { exit !(a > 15) }' || fail "remeshed eight.off: min angle '$ang' deg: $(cat "$T/err")"
nf=$(sed -n 2p "$T/r.off" | cut -d' ' -f2)
[ "$nf" -gt 300 ] && [ "$nf" -lt 560 ] || fail "remesh --faces 400 gave $nf faces"
row=$("$B/dt2-eigen" --mesh "$T/r.off" --nev 8 --no-header 2>/dev/null) || fail "dt2-eigen on the remeshed eight.off"
[ "$(printf '%s\n' "$row" | cut -f6,7)" = "$(printf '2\t4')" ] || fail "remeshed eight.off: genus / zero eigenvalues: $row"
ls "$T" | grep -q '\.tmp$' && fail "dt2-refine left a temp file"
"$B/dt2-refine" remesh --faces 400 "$T/nosuch.off" "$T/x.off" 2> "$T/err"; [ $? -eq 1 ] && [ "$(wc -l < "$T/err")" -eq 1 ] &&
    grep -q nosuch "$T/err" || fail "dt2-refine remesh missing input: $(cat "$T/err")"
"$B/dt2-refine" remesh --faces 2 "$T/eight.off" "$T/x.off" 2> /dev/null; [ $? -eq 2 ] || fail "dt2-refine remesh --faces 2 accepted"
# dt2-refine triangulate: libcgal-demo's double torus (quads, pentagons, ...) becomes a
# triangle mesh dt2 reads, of genus 2 with 4 harmonic forms
./scripts/realmeshes.sh "$T" double-torus-example || fail "realmeshes.sh double-torus-example"
"$B/dt2-eigen" --mesh "$T/double-torus-example.off" > /dev/null 2>&1 && fail "the quad mesh was read as triangles"
"$B/dt2-refine" triangulate "$T/double-torus-example.off" "$T/dt.off" 2> "$T/err" || fail "dt2-refine triangulate: $(cat "$T/err")"
row=$("$B/dt2-eigen" --mesh "$T/dt.off" --nev 8 --no-header 2>/dev/null) || fail "dt2-eigen on the triangulated double torus"
[ "$(printf '%s\n' "$row" | cut -f6,7)" = "$(printf '2\t4')" ] || fail "triangulated double torus: genus / zero eigenvalues: $row"
"$B/dt2-refine" triangulate "$T/nosuch.off" "$T/x.off" 2> "$T/err"; [ $? -eq 1 ] && grep -q nosuch "$T/err" || fail "triangulate missing input"
# bad inputs
"$B/param-mesh" torus --nu 12 --nv 6 -o "$T/t.off" || fail param-mesh
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$T/tri.off"
"$B/dt2-eigen" --mesh "$T/tri.off" > /dev/null 2> "$T/err"; [ $? -eq 1 ] || fail "open mesh: exit status"
[ "$(wc -l < "$T/err")" -eq 1 ] && grep -q "boundary" "$T/err" || fail "open mesh message: $(cat "$T/err")"
"$B/dt2-eigen" --mesh "$T/t.off" --nev 1 > /dev/null 2>&1; [ $? -eq 2 ] || fail "--nev 1 accepted"
"$B/dt2-eigen" --mesh "$T/nosuch.off" > /dev/null 2> "$T/err"; [ $? -eq 1 ] && grep -q nosuch "$T/err" || fail "missing mesh"
printf '5 0.3 0.3 0.4\n99999 0.3 0.3 0.4\n' > "$T/s.in"
"$B/dt2-eigen" --mesh "$T/t.off" --nev 4 --samples "$T/s.in" "$T/s.out" > /dev/null 2> "$T/err"; [ $? -eq 1 ] || fail "bad sample accepted"
grep -q "s.in:2" "$T/err" && [ ! -e "$T/s.out" ] || fail "bad sample message / output left: $(cat "$T/err")"
"$B/dt2-refine" loop --levels 1 "$T/nosuch.off" "$T/x" 2> "$T/err"; [ $? -eq 1 ] && grep -q nosuch "$T/err" || fail "dt2-refine missing input"
"$B/dt2-refine" loop --levels 0 "$T/t.off" "$T/x" 2> /dev/null; [ $? -eq 2 ] || fail "dt2-refine --levels 0 accepted"
exit 0
