#!/usr/bin/env bash
# figures.sh: the paper's vector-field figures as pictures (Figs. 1, 2, 3, 5), PNG + SVG.
#
#   scripts/figures.sh [--full] [--no-build] [--vtk-only]
#
# Fig. 1  harness run --vtk on the concave meshes at |V| = 173 and 609 (meshes/fig1/, made by
#         run_all.sh's Fig. 1 step; remade here from results/fig1_meshes.tsv's h if missing)
# Fig. 2  harness run --vtk on an irregular and a uniform sphere mesh (meshgen, ~650 vertices)
# Fig. 5  dt2-apps bracket --vtk on the torus (param-mesh, 48 x 19)
# Fig. 3  dt2-eigen (smoothest eigenfields alpha, beta of the Hodge Laplacian, omega = nabla_beta
#         alpha, integral curves) on the bunny (libcgal-demo's bunny00.off, simplified by dt2-refine
#         to 6000 faces; --full: the 37.7k-vertex original too) and a twisted torus (param-mesh
#         --twist 1); --full adds knot1 (genus 1) and elephant (genus 3).
# Self-convergence: Fig. 3's fields under Loop subdivision (dt2-refine loop; 2 levels, --full 3) of
#         eight.off (genus 2, harmonic alpha, beta) and of the bunny simplified to 1000 faces
#         (genus 0), scripts/selfconv.py -> results/figures/selfconv_{eight,bunny}.tsv.
# Real meshes are extracted at run time into meshes/real/ by scripts/realmeshes.sh (never committed).
# Each: VTK files in results/figures/vtk/ (gitignored; open them in ParaView), one numbers row
# per run in results/figures/figures.tsv (errors only: byte-stable), the pictures
# plots/figures/figN.{png,svg} (scripts/figures.py + plots/figures_style.gp) and the REPORT.md
# section results/figures/section.md.  --vtk-only: stop after the VTK files.
# Environment: BUILD (default build), PYTHON (a python3 with numpy; default: the first of
# python3, /usr/bin/python3 that imports numpy).
set -u
cd "$(dirname "$0")/.." || exit 2
FULL=0 NO_BUILD=0 VTK_ONLY=0
while [ $# -gt 0 ]; do
    case "$1" in
        --full) FULL=1 ;;
        --no-build) NO_BUILD=1 ;;
        --vtk-only) VTK_ONLY=1 ;;
        -h|--help) sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "figures.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
    shift
done
BUILD=${BUILD:-build}
B=$BUILD/bin
M=meshes/figures R=results/figures V=results/figures/vtk P=plots/figures T=results/tmp/figures
die() { echo "figures.sh: $*" >&2; exit 1; }
PY=""
for p in ${PYTHON:-} python3 /usr/bin/python3; do
    "$p" -c 'import numpy' 2>/dev/null && { PY=$p; break; }
done
[ -n "$PY" ] || die "no python3 with numpy (Debian: python3-numpy, scripts/deps.sh base)"
if [ "$NO_BUILD" = 0 ]; then
    make --no-print-directory -s BUILD="$BUILD" "$B/harness" "$B/dt2-apps" "$B/param-mesh" "$B/meshgen" "$B/dt2-eigen" "$B/dt2-refine" >&2 || die "build failed"
fi
for x in harness dt2-apps param-mesh meshgen dt2-eigen dt2-refine; do [ -x "$B/$x" ] || die "missing $B/$x (make all)"; done
rm -rf "$T"
mkdir -p "$M" "$R" "$V" "$P" "$T"

# ---- meshes ---------------------------------------------------------------
for n in 173 609; do
    f=meshes/fig1/v$n.off
    if [ ! -s "$f" ]; then
        h=$(awk -F'\t' -v n="$n" 'NR > 1 && $2 == n { print $3 }' results/fig1_meshes.tsv 2>/dev/null)
        [ -n "$h" ] || die "$f missing and no h for |V| = $n in results/fig1_meshes.tsv"
        mkdir -p meshes/fig1
        "$B/meshgen" concave --h "$h" -o "$f" >/dev/null || die "meshgen concave --h $h"
    fi
done
if [ ! -s "$M/sphere_uniform.off" ]; then
    "$B/meshgen" sphere --style irregular --levels 2 --h0 0.4 -o "$M/sph-irr" >/dev/null || die "meshgen sphere"
    "$B/meshgen" sphere --style regular --levels 2 --h0 0.3 -o "$M/sph-reg" >/dev/null || die "meshgen sphere"
    cp "$M/sph-irr/level1.off" "$M/sphere_irregular.off" && cp "$M/sph-reg/level1.off" "$M/sphere_uniform.off" || die "cp"
fi
REAL=meshes/real
./scripts/realmeshes.sh "$REAL" bunny00 eight $([ "$FULL" = 1 ] && echo knot1 elephant) || die "real meshes"
[ -s "$M/bunny6k.off" ] || "$B/dt2-refine" simplify --faces 6000 "$REAL/bunny00.off" "$M/bunny6k.off" || die "dt2-refine simplify"
[ -s "$M/twisted_torus.off" ] || "$B/param-mesh" torus --nu 96 --nv 32 --R 1 --r 0.35 --twist 1 -o "$M/twisted_torus.off" || die "param-mesh twisted torus"
NLOOP=2; [ "$FULL" = 1 ] && NLOOP=3
[ -s "$M/bunny1k.off" ] || "$B/dt2-refine" simplify --faces 1000 "$REAL/bunny00.off" "$M/bunny1k.off" || die "dt2-refine simplify"
cp "$REAL/eight.off" "$M/eight_loop0.off" && cp "$M/bunny1k.off" "$M/bunny_loop0.off" || die "cp"
for sc in eight bunny; do
    [ -s "$M/${sc}_loop$NLOOP.off" ] || "$B/dt2-refine" loop --levels "$NLOOP" "$M/${sc}_loop0.off" "$M/${sc}_loop" || die "dt2-refine loop"
done
[ -s "$M/torus48.off" ] || "$B/param-mesh" torus --nu 48 --nv 19 --R 1 --r 0.4 -o "$M/torus48.off" || die "param-mesh torus"

# ---- runs: VTK files and numbers ------------------------------------------
rows=$T/rows.tsv
printf 'figure\tmesh\tnv\tvariant\terr_mass\terr_l2\n' > "$rows"
harness_vtk() {  # figure case mesh
    local out
    out=$("$B/harness" run --case "$2" --mesh "$3" --variant full --header --vtk "$V") || die "harness on $3 failed"
    # columns by name (the harness's table may gain columns)
    printf '%s\n' "$out" | awk -F'\t' -v fig="$1" -v mesh="${3##*/}" '
        NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { print fig "\t" mesh "\t" $c["nv"] "\t" $c["variant"] "\t" $c["err_mass"] "\t" $c["err_l2"] }' >> "$rows"
}
harness_vtk fig1 cases/fig1-pink.ini meshes/fig1/v173.off
harness_vtk fig1 cases/fig1-pink.ini meshes/fig1/v609.off
harness_vtk fig2 cases/fig2-sphere.ini "$M/sphere_irregular.off"
harness_vtk fig2 cases/fig2-sphere.ini "$M/sphere_uniform.off"
out=$("$B/dt2-apps" bracket --mesh "$M/torus48.off" --vtk "$V/bracket_torus48.vtk") || die "dt2-apps bracket failed"
printf '%s\n' "$out" | awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { print "fig5\t" $c["mesh"] "\t" $c["nv"] "\t" $c["variant"] "\t" $c["rel_err_M"] "\t" $c["rel_err_vec"] }' >> "$rows"
mv "$rows" "$R/figures.tsv"
# Fig. 3: eigenfields, omega and integral curves
F3="$M/bunny6k.off $M/twisted_torus.off"
[ "$FULL" = 1 ] && F3="$F3 $REAL/bunny00.off $REAL/knot1.off $REAL/elephant.off"
f3=$T/fig3.tsv hdr=--header
: > "$f3"
for f in $F3; do
    n=$(basename "$f" .off)
    "$B/dt2-eigen" --mesh "$f" --nev 8 --seeds 160 --vtk "$V/fig3_$n.vtk" --curves "$T/fig3_$n.curves" $([ -n "$hdr" ] || echo --no-header) \
        >> "$f3" 2> "$T/fig3_$n.log" || { cat "$T/fig3_$n.log" >&2; die "dt2-eigen on $f failed"; }
    hdr=""
done
mv "$f3" "$R/fig3.tsv"
# self-convergence under Loop subdivision
rm -f "$R/selfconv.tsv"
for sc in eight bunny; do
    lv=""
    for l in $(seq 0 "$NLOOP"); do lv="$lv $M/${sc}_loop$l.off"; done
    # shellcheck disable=SC2086
    "$PY" scripts/selfconv.py --levels $lv --eigen "$B/dt2-eigen" --nev 8 --tmp "$T/selfconv_$sc" --out "$R/selfconv_$sc.tsv" ||
        die "self-convergence ($sc) failed"
done
[ "$VTK_ONLY" = 1 ] && exit 0

# ---- pictures -------------------------------------------------------------
"$PY" scripts/figures.py planar --vtk "$V/fig1-pink_v173.vtk" --vtk "$V/fig1-pink_v609.vtk" \
    --fields alpha,beta,omega_full,omega_analytic,%err_full --titles "α;β = dx;ω_h = ∇_β α;ω exact;|ω_h - ω| / max|ω|" \
    --row-titles "|V| = 173;|V| = 609" --spacing 1.0 --out "$P/fig1" --tmp "$T" || die "Fig. 1 failed"
"$PY" scripts/figures.py surface --vtk "$V/fig2-sphere_sphere_irregular.vtk" --vtk "$V/fig2-sphere_sphere_uniform.vtk" \
    --fields alpha,beta,omega_full,omega_analytic,%err_full --titles "α = sin θ dθ;β = sin θ dφ;ω_h;ω exact;|ω_h - ω| / max|ω|" \
    --row-titles "irregular;uniform" --spacing 1.6 --out "$P/fig2" --tmp "$T" || die "Fig. 2 failed"
"$PY" scripts/figures.py surface --vtk "$V/bracket_torus48.vtk" --fields alpha,z_beta,bracket,bracket_exact \
    --titles "α = (∂_u)^♭;z β, z = 1 + sin(u)/2;[α, z β]_h;[α, z β] exact" --view=-60,40 --spacing 1.5 --aspect 0.7 \
    --out "$P/fig5" --tmp "$T" || die "Fig. 5 failed"
for f in $F3; do
    n=$(basename "$f" .off)
    view=-60,25; [ "$n" = twisted_torus ] && view=-60,50
    up=z; case $n in bunny*) view=0,15; up=y ;; elephant) view=30,15; up=y ;; esac
    "$PY" scripts/figures.py curves --vtk "$V/fig3_$n.vtk" --curves "$T/fig3_$n.curves" --fields alpha,beta,omega \
        --titles "α (smoothest);β (next);ω = ∇_β α" --view="$view" --up "$up" --out "$P/fig3_$n" --tmp "$T" || die "Fig. 3 ($n) failed"
done
"$PY" scripts/figures.py section --rows "$R/figures.tsv" --fig3 "$R/fig3.tsv" --selfconv "$R/selfconv_eight.tsv" --selfconv "$R/selfconv_bunny.tsv" --out "$R/section.md" || die "section failed"
