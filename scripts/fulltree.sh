#!/bin/sh
# fulltree.sh: set up full/, the tree that ./run_all.sh --full and --nightly run in.
#
#   scripts/fulltree.sh [DIR]      (default DIR: full)
#
# DIR gets links to this tree's sources (scripts, cases, binaries, Makefile, ...) and its own
# results/, plots/, meshes/ and REPORT.md. So the default run's outputs (results/, plots/,
# REPORT.md: what `./run_all.sh` writes) and the full sweep's (full/results/, full/plots/,
# full/REPORT.md: what `--full` writes) are both committed and never overwrite each other; a
# rerun of either command leaves the other's files alone. The links are relative (the tree can
# move) and ignored by full/.gitignore; results/baseline.tsv is the top-level gate baseline.
set -eu
cd "$(dirname "$0")/.."
D=${1:-full}
mkdir -p "$D/results" "$D/plots" "$D/meshes"
# every tracked top-level entry except the outputs and the tree itself
for e in $(git ls-files 2>/dev/null | sed 's,/.*,,' | sort -u); do
    case $e in results|plots|REPORT.md|full|.gitignore|.ci|meshes) continue ;; esac
    [ -e "$D/$e" ] || [ -L "$D/$e" ] || ln -s "../$e" "$D/$e"
done
# without git (a tarball): the entries run_all.sh and its scripts need
for e in run_all.sh scripts cases build Makefile meshgen core harness apps tools refine peer fuzz docs; do
    [ -e "$e" ] || continue
    [ -e "$D/$e" ] || [ -L "$D/$e" ] || ln -s "../$e" "$D/$e"
done
for g in plots/*.gp; do
    [ -e "$D/$g" ] || [ -L "$D/$g" ] || ln -s "../../$g" "$D/$g"
done
[ -e "$D/results/baseline.tsv" ] || [ -L "$D/results/baseline.tsv" ] || ln -s ../../results/baseline.tsv "$D/results/baseline.tsv"
exit 0
