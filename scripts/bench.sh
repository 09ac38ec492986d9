#!/bin/sh
# bench.sh: `make bench`: each stage of the covariant-derivative pipeline next to the bare-library
# floor measured in the same run (build/bin/bench-floor), on meshgen disks of ~30k, 300k and 600k
# edges (cached in $BUILD/bench/, built once).  Writes results/timings/bench_floor.{tsv,md} (timings:
# not committed) and prints the table, with the fit kernel's fraction of the AVX-512 peak (rows
# 'fit kernel ... vs the AVX-512 peak': the clock measured in the run; the target on the kernel as
# the pass runs it, with sampled patches and in-cache groups as the bounds); then each method's cost per omega
# (docs/methods.md) on the largest mesh next to the paper's prepared path, same process:
# results/timings/bench_methods.{tsv,md}; block PCG's memory bandwidth against a triad of the same
# run: results/timings/bench_pcg.{tsv,md}.  Timings, not a test.
#   scripts/bench.sh [--quick] [--all-variants] [--runs N] [--out DIR] [mesh.off ...]
#   --quick: the 30k and 300k disks only; --all-variants: the simplicial CHOLMOD variants at 600k too
#   (3x slower than supernodal, skipped by default); --runs N: repetitions, min reported (default 3);
#   --out DIR: where the two tables go (default results/timings); meshes given: those instead.
BUILD=${BUILD:-build}
# glibc's huge pages for malloc's own big blocks, as run_all.sh sets them for every stage (a tunable
# the caller set is kept): the table then measures the environment of the project's runs.  Without
# it the first 1-form at 600k was 0.19-0.20 s against 0.16-0.17 s (docs/performance.md, eighth pass).
export GLIBC_TUNABLES=${GLIBC_TUNABLES:-glibc.malloc.hugetlb=1}
RUNS=3; OUT=results/timings; QUICK=0; ALL=""; MESHES=""
while [ $# -gt 0 ]; do
    case "$1" in
        --quick) QUICK=1 ;;
        --all-variants) ALL=--all-variants ;;
        --runs) [ $# -ge 2 ] || { echo "bench.sh: --runs needs a value" >&2; exit 2; }; RUNS=$2; shift ;;
        --out) [ $# -ge 2 ] || { echo "bench.sh: --out needs a directory" >&2; exit 2; }; OUT=$2; shift ;;
        -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        -*) echo "bench.sh: unknown option '$1'" >&2; exit 2 ;;
        *) [ -r "$1" ] || { echo "bench.sh: $1: cannot read mesh" >&2; exit 2; }; MESHES="$MESHES $1" ;;
    esac
    shift
done
for b in bench-floor meshgen; do
    [ -x "$BUILD/bin/$b" ] || { echo "bench.sh: $BUILD/bin/$b not built (make all)" >&2; exit 1; }
done
if [ -z "$MESHES" ]; then
    # meshgen disk --h H: about 30k, 300k and 600k edges (|E| ~ 23.6 / H^2 on the unit disk)
    mkdir -p "$BUILD/bench"
    for spec in 30k:0.028 300k:0.0089 600k:0.0063; do
        name=${spec%%:*}; h=${spec#*:}
        [ "$QUICK" = 1 ] && [ "$name" = 600k ] && continue
        f="$BUILD/bench/disk-$name.off"
        if [ ! -s "$f" ]; then
            echo "bench.sh: meshing $f (meshgen disk --h $h, once)" >&2
            "$BUILD/bin/meshgen" disk --h "$h" -o "$f.tmp.off" > /dev/null && mv "$f.tmp.off" "$f" ||
                { rm -f "$f.tmp.off"; echo "bench.sh: meshgen failed for $f" >&2; exit 1; }
        fi
        MESHES="$MESHES $f"
    done
fi
mkdir -p "$OUT" || { echo "bench.sh: cannot create $OUT" >&2; exit 1; }
# OpenMP threads as the caller has them (default: all cores); the library fixes CHOLMOD's BLAS threads
# shellcheck disable=SC2086
"$BUILD/bin/bench-floor" --runs "$RUNS" $ALL --tsv "$OUT/bench_floor.tsv" --md "$OUT/bench_floor.md" $MESHES || exit 1
# Block PCG (dt2_pcg_block, the PCG path's solves) on the largest mesh: GB/s of the bytes an iteration
# moves against a STREAM triad of the same run (bench-pcg --bandwidth): results/timings/bench_pcg.{tsv,md}.
[ -x "$BUILD/bin/bench-pcg" ] || { echo "bench.sh: $BUILD/bin/bench-pcg not built (make all)" >&2; exit 1; }
bigp=$(for f in $MESHES; do printf '%s\t%s\n' "$(sed -n 2p "$f" | awk '{print $1}')" "$f"; done | sort -n | tail -1 | cut -f2)
"$BUILD/bin/bench-pcg" --bandwidth --runs "$RUNS" "$bigp" > "$OUT/bench_pcg.tsv.tmp" ||
    { rm -f "$OUT/bench_pcg.tsv.tmp"; echo "bench.sh: bench-pcg --bandwidth on $bigp failed" >&2; exit 1; }
awk -F'\t' -v mesh="${bigp##*/}" 'NR == 1 { next }
    NR == 2 { printf "\nBlock PCG on M^Id of %s (|E| = %d, %d nonzeros; best of the runs, wall; the triad alternated with it):\n\n", mesh, $2, $3
              print "| row | iterations | s | GB/s | triad GB/s | fraction of the measured bandwidth | s per rhs / k = 1 |"
              print "|---|---:|---:|---:|---:|---:|---:|" }
    { printf "| block PCG, k = %d | %d | %.4g | %.2f | %.2f | %.3f | %.3f |\n", $4, $5, $6, $8, $9, $10, $11 }' \
    "$OUT/bench_pcg.tsv.tmp" > "$OUT/bench_pcg.md.tmp" || { rm -f "$OUT"/bench_pcg.*.tmp; exit 1; }
mv "$OUT/bench_pcg.tsv.tmp" "$OUT/bench_pcg.tsv" && mv "$OUT/bench_pcg.md.tmp" "$OUT/bench_pcg.md" || exit 1
cat "$OUT/bench_pcg.md"
# The methods (docs/methods.md) on the largest mesh, one harness process (the same M^Id factor, the same
# run): each method's cost per omega (what one more 1-form costs: reconstruction + operator or right-hand
# side + solve; the paper's prepared path without its once-per-mesh prepare, listed on its own) next to
# the paper's, min of the runs; disk-green (a planar Fig. 7 case) from its 1-forms and natively.
[ -x "$BUILD/bin/harness" ] || { echo "bench.sh: $BUILD/bin/harness not built (make all)" >&2; exit 1; }
big=$(for f in $MESHES; do printf '%s\t%s\n' "$(sed -n 2p "$f" | awk '{print $1}')" "$f"; done | sort -n | tail -1 | cut -f2)
tmp=$OUT/bench_methods.tmp
: > "$tmp"
r=0
while [ "$r" -lt "$RUNS" ]; do
    for s in 1form native; do
        m=full,mean,projection,whitney,azencot15,cr20; [ "$s" = native ] && m=azencot15,cr20
        "$BUILD/bin/harness" run --case cases/disk-green.ini --mesh "$big" --method "$m" --sampling "$s" --header >> "$tmp" ||
            { rm -f "$tmp"; echo "bench.sh: harness run on $big failed" >&2; exit 1; }
    done
    r=$((r + 1))
done
awk -F'\t' -v mesh="${big##*/}" -v tsv="$OUT/bench_methods.tsv.tmp" -v runs="$RUNS" '
    $1 == "case" { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { v = $c["variant"]; paper = (v == "full" || v == "mean")
      # per omega: the paper prepared path is R(alpha) + solve (its prepare is per mesh);
      # a competing method: its reconstruction (t_patches) + right-hand side + solve
      t = (paper ? 0 : $c["t_patches"]) + $c["t_assembly"] + $c["t_solve"]
      if (!(v in best) || t < best[v]) best[v] = t
      if (paper && (!(v in prep) || $c["t_patches"] < prep[v])) prep[v] = $c["t_patches"]
      if (!(v in seen)) { order[++n] = v; seen[v] = 1; err[v] = $c["err_mass"]; ne = $c["ne"] } }
    END {
      print "mesh\tne\tmethod\tper_omega_s\tratio_to_full\terr_mass\truns" > tsv
      printf "Cost per omega on %s (|E| = %d; min of %d runs, one harness process per run: the same M^Id factor; disk-green):\n\n", mesh, ne, runs
      print "| method | s per omega | / full | err_mass |"
      print "|---|---:|---:|---:|"
      for (k = 1; k <= n; k++) { v = order[k]
        printf "%s\t%d\t%s\t%.5g\t%.4g\t%s\t%d\n", mesh, ne, v, best[v], best[v] / best["full"], err[v], runs > tsv
        printf "| %s | %.4g | %.3g | %s |\n", v, best[v], best[v] / best["full"], err[v] }
      printf "\nThe prepared operator of the paper itself (once per mesh, shared by every 1-form): %.4g s.\n", prep["full"]
    }' "$tmp" > "$OUT/bench_methods.md.tmp" || { rm -f "$tmp" "$OUT"/bench_methods.*.tmp; exit 1; }
rm -f "$tmp"
mv "$OUT/bench_methods.tsv.tmp" "$OUT/bench_methods.tsv" && mv "$OUT/bench_methods.md.tmp" "$OUT/bench_methods.md" || exit 1
echo
cat "$OUT/bench_methods.md"
