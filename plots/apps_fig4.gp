# apps_fig4.gp: Fig. 4 regenerated: iso-distance contours on the unit disk for anisotropy ratios
# 1, 0.5, 0.3, 0.2, 0.1 (sigma = diag(1, ratio)); exact (grey dashed), paper step 2 (red), metric (blue).
#   gnuplot -e "resdir='results/apps'; outdir='plots/apps'" plots/apps_fig4.gp
if (!exists("resdir")) resdir = "results/apps"
if (!exists("outdir")) outdir = "plots/apps"
pngterm = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
set terminal @pngterm size 1500,360 enhanced font "Sans,10"
set output outdir."/fig4.png"
set multiplot layout 1,5 title "Fig. 4: heat-method iso-distances (step 0.1), exact (grey), paper (red), metric (blue)"
set size ratio -1
set xrange [-1:1]; set yrange [-1:1]
unset xtics; unset ytics; unset key
set parametric; set trange [0:2*pi]; set samples 200
do for [r in "1 0.5 0.3 0.2 0.1"] {
    f = resdir."/fig4_".r.".seg"
    set title "ratio ".r
    plot cos(t), sin(t) lc rgb "black" lw 1, \
         f index 0 using 1:2 with lines lc rgb "#999999" dt 2 lw 1.2, \
         f index 1 using 1:2 with lines lc rgb "#d62728" lw 0.9, \
         f index 2 using 1:2 with lines lc rgb "#1f77b4" lw 0.9
}
unset multiplot
