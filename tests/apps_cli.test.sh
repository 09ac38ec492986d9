#!/bin/sh
# apps_cli.test.sh: dt2-apps exit statuses and one-line messages (usage 2, bad input 1, refusal 1),
# a TSV header + row per subcommand on tiny meshes, param-mesh output accepted by the library.
BUILD=${BUILD:-build}
A=$BUILD/bin/dt2-apps
PM=$BUILD/bin/param-mesh
T=${TMPDIR:-/tmp}/dt2_apps_cli.$$
fail=0
trap 'rm -f "$T".*' EXIT
bad() { echo "FAIL: $*"; fail=1; }
[ -x "$A" ] && [ -x "$PM" ] || { echo "missing $A or $PM (make BUILD=$BUILD all)"; exit 1; }
G=tests/data/good/square2d.off

"$A" >/dev/null 2>&1; [ $? -eq 2 ] || bad "no arguments: want exit 2"
"$A" heat --mesh "$G" --bogus >/dev/null 2>&1; [ $? -eq 2 ] || bad "unknown flag: want exit 2"
"$A" heat --mesh "$G" --ratio x >/dev/null 2>&1; [ $? -eq 2 ] || bad "bad number: want exit 2"
"$A" heat --mesh "$T.none.off" >/dev/null 2>"$T.err"; rc=$?
[ $rc -eq 1 ] && [ "$(wc -l < "$T.err")" -eq 1 ] && grep -q "$T.none.off" "$T.err" || bad "missing mesh: want one line naming it, exit 1 (rc $rc)"
"$A" heat --mesh tests/data/bad/empty.off >/dev/null 2>"$T.err"; rc=$?
[ $rc -eq 1 ] && [ "$(wc -l < "$T.err")" -eq 1 ] && grep -q "empty.off" "$T.err" || bad "bad mesh: want one line, exit 1"

# a non-PSD tensor is refused with one clear line
"$PM" torus --nu 12 --nv 6 -o "$T.torus.off" || bad "param-mesh torus"
"$PM" ellipsoid --level 1 --a 1 --b 0.7 --c 0.5 -o "$T.ell.off" || bad "param-mesh ellipsoid"
"$A" heat --mesh "$T.ell.off" --tensor 1,0,-1 >/dev/null 2>"$T.err"; rc=$?
[ $rc -eq 1 ] && [ "$(wc -l < "$T.err")" -eq 1 ] && grep -q "not positive definite" "$T.err" || bad "indefinite heat: want one line, exit 1"
"$A" poisson --mesh harness/tests/data/disk_h0.3.off --case const --tensor 1,0,-1 >/dev/null 2>"$T.err"; rc=$?
[ $rc -eq 1 ] && grep -q "refusing" "$T.err" || bad "indefinite Poisson: want a refusal, exit 1"

# one header + one row per run (two for heat --variant both)
n=$("$A" heat --mesh "$T.ell.off" --iso --exact none | wc -l); [ "$n" -eq 3 ] || bad "heat rows: $n"
n=$("$A" ellipticity --mesh "$G" --ratio 0.5 | wc -l); [ "$n" -eq 2 ] || bad "ellipticity rows: $n"
n=$("$A" bracket --mesh "$T.torus.off" | wc -l); [ "$n" -eq 2 ] || bad "bracket rows: $n"
"$A" heat --mesh "$T.ell.off" --curvature 0.1 --vtk "$T.vtk" >/dev/null || bad "heat --curvature --vtk"
grep -q "SCALARS distance_metric" "$T.vtk" || bad "vtk without distance field"

# heat --ratio/--tscale lists: the rows of separate runs, byte for byte but for the timings
# (t_setup, t_solve), ratio outer; the factors they share must not change a digit
D=harness/tests/data/disk_h0.3.off
"$A" heat --mesh "$D" --ratio 1,0.3 --tscale 1,4,16 --exact plane > "$T.multi" || bad "heat with lists"
{ for r in 1 0.3; do for t in 1 4 16; do
    if [ "$r$t" = 11 ]; then h=; else h=--no-header; fi
    "$A" heat --mesh "$D" --ratio "$r" --tscale "$t" --exact plane $h
done; done; } > "$T.single" || bad "heat single runs"
[ "$(wc -l < "$T.multi")" -eq 13 ] || bad "heat lists: $(wc -l < "$T.multi") lines, want a header and 12 rows"
cut -f1-17 "$T.multi" > "$T.m17"; cut -f1-17 "$T.single" > "$T.s17"
cmp -s "$T.m17" "$T.s17" || bad "heat lists differ from single runs: $(diff "$T.m17" "$T.s17" | head -3)"
"$A" heat --mesh "$D" --iso --tscale 1,2 --variant metric --bc neumann --exact plane --no-header > "$T.multi" || bad "heat --iso lists"
{ "$A" heat --mesh "$D" --iso --tscale 1 --variant metric --bc neumann --exact plane --no-header
  "$A" heat --mesh "$D" --iso --tscale 2 --variant metric --bc neumann --exact plane --no-header; } > "$T.single"
cut -f1-17 "$T.multi" > "$T.m17"; cut -f1-17 "$T.single" > "$T.s17"
cmp -s "$T.m17" "$T.s17" && [ "$(wc -l < "$T.m17")" -eq 2 ] || bad "heat --iso --tscale list differs from single runs"
# --bc list: the runs of each bc in turn, as single runs print them; --peer with the first only
"$A" heat --mesh "$D" --iso --variant paper --exact plane --dist-out "$T.d" --no-header > /dev/null || bad "heat --dist-out"
awk 'NR > 1 { print $4 * 1.01 }' "$T.d" > "$T.peer"
"$A" heat --mesh "$D" --iso --variant paper --bc robin,neumann --exact plane --peer "$T.peer" --no-header > "$T.multi" || bad "heat --bc list"
{ "$A" heat --mesh "$D" --iso --variant paper --exact plane --peer "$T.peer" --no-header
  "$A" heat --mesh "$D" --iso --variant paper --bc neumann --exact plane --no-header; } > "$T.single"
cut -f1-17 "$T.multi" > "$T.m17"; cut -f1-17 "$T.single" > "$T.s17"
cmp -s "$T.m17" "$T.s17" && [ "$(wc -l < "$T.m17")" -eq 3 ] || bad "heat --bc list differs from single runs"
for x in "heat --ratio 1,0.5 --vtk $T.l.vtk" "heat --iso --bc robin,neumann --vtk $T.l.vtk" "heat --ratio 1,0.5 --bc robin,neumann" \
         "poisson --case const --bc robin,neumann" "heat --iso --bc ," "heat --tscale 1,2 --contour-out $T.l.seg" "heat --ratio 1,0.5 --iso" \
         "ellipticity --ratio 1,0.5" "heat --ratio 1,,2" "heat --ratio 1,x"; do
    "$A" $x --mesh "$D" >/dev/null 2>"$T.err"; rc=$?
    [ $rc -eq 2 ] && [ "$(wc -l < "$T.err")" -eq 1 ] || bad "dt2-apps $x: want one line, exit 2 (rc $rc)"
done
[ -e "$T.l.vtk" ] || [ -e "$T.l.seg" ] && bad "a refused list wrote its file"
[ $fail -eq 0 ] && echo "apps_cli: ok"
exit $fail
