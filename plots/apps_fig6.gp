# apps_fig6.gp: Fig. 6: isotropic vs curvature-driven heat distance on a torus and an ellipsoid
# (sigma = (I + 0.1 Lambda^2)^-1 per edge); one colour scale per shape, 16 bands = iso-distance bands.
#   gnuplot -e "resdir='results/apps'; outdir='plots/apps'" plots/apps_fig6.gp
if (!exists("resdir")) resdir = "results/apps"
if (!exists("outdir")) outdir = "plots/apps"
pd = resdir."/plotdata/"
pngterm = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
set terminal @pngterm size 1500,900 enhanced font "Sans,10"
set output outdir."/fig6.png"
set multiplot layout 2,3 title "Fig. 6: heat distance (16 colour bands over one scale per row) from a source on the outer equator / the x tip: isotropic (left), curvature-driven with the paper's step 2 (middle) and the metric step 2 (right)"
unset key; unset border; unset xtics; unset ytics; unset ztics
set view equal xyz
set pm3d depthorder noborder
set palette rgb 33,13,10 maxcolors 16
unset colorbox
load pd."fig6_ranges.gp"   # dmax_<shape>: the largest distance of its three .tri files
do for [shape in "torus ellipsoid"] {
    set cbrange [0:value("dmax_".shape)]
    if (shape eq "torus") {
        set view 50, 20, 1.5
    } else {
        set view 60, 340, 1.6
    }
    do for [v in "iso paper metric"] {
        set title shape." ".v
        splot pd."fig6_".shape."_".v.".tri" using 1:2:3:4 with pm3d
    }
}
unset multiplot
