# regularity.gp: per mesh family, the median full slope and the median mean/full - 1 (Fig. 7
# cases) against par_dev (parallelogram defect) of the family's finest mesh.
#
#   gnuplot plots/regularity.gp          # results/regularity.tsv (scripts/report.py) -> plots/regularity.png
#
# Variables (-e): resdir (default "results"), out (default "plots/regularity").
if (!exists("resdir")) resdir = "results"
if (!exists("out"))    out    = "plots/regularity"
f = resdir."/regularity.tsv"
pngterm = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
set terminal @pngterm size 900,420 enhanced font "Sans,10"
set output out.".png"
set datafile separator "\t"
set multiplot layout 1,2 title "rate and effect of the Dirac residuals against mesh regularity" noenhanced
set key off
set grid lc rgb "#dddddd"
set xlabel "par_dev: parallelogram defect of the finest mesh" noenhanced
set offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1
set ylabel "median LS slope, full"
plot f using "par_dev":"slope_full_median" with points pt 7 ps 1.2 lc rgb "#1f5fbf", \
     f using "par_dev":"slope_full_median":"family" with labels offset 0,1 font ",8" noenhanced
set ylabel "median mean/full - 1 (%)"
plot f using "par_dev":(100*column("mean_over_full_minus_1_median")) with points pt 7 ps 1.2 lc rgb "#e0509a", \
     f using "par_dev":(100*column("mean_over_full_minus_1_median")):"family" with labels offset 0,1 font ",8" noenhanced, \
     0 with lines dt 2 lc rgb "#808080"
unset multiplot
unset output
