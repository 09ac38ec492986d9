# apps_fig6.gp: Fig. 6: isotropic vs curvature-driven heat distance on a torus and an ellipsoid
# (sigma = (I + 0.1 Lambda^2)^-1 per edge), coloured by distance with iso-bands.
#   gnuplot -e "resdir='results/apps'; outdir='plots/apps'" plots/apps_fig6.gp
if (!exists("resdir")) resdir = "results/apps"
if (!exists("outdir")) outdir = "plots/apps"
pd = resdir."/plotdata/"
pngterm = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
set terminal @pngterm size 1500,900 enhanced font "Sans,10"
set output outdir."/fig6.png"
set multiplot layout 2,3 title "Fig. 6: isotropic (left) vs curvature-driven distance, paper step 2 (middle) and metric step 2 (right)"
unset key; unset border; unset xtics; unset ytics; unset ztics; unset colorbox
set view equal xyz
set pm3d depthorder border lc rgb "#00000000"
set palette defined (0 "#30123b", 0.1 "#4686fb", 0.2 "#1be5b5", 0.3 "#a4fc3c", 0.4 "#fbb938", 0.5 "#e4460a", 0.6 "#30123b", 0.7 "#4686fb", 0.8 "#1be5b5", 0.9 "#a4fc3c", 1 "#fbb938")
do for [shape in "torus ellipsoid"] {
    if (shape eq "torus") { set view 55, 30, 1.5 } else { set view 70, 20, 1.6 }
    do for [v in "iso paper metric"] {
        set title shape." ".v
        splot pd."fig6_".shape."_".v.".tri" using 1:2:3:4 with pm3d
    }
}
unset multiplot
