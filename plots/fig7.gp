# fig7.gp: the paper's Fig. 7 from the harness TSVs: three log-log panels (disk, concave,
# sphere), error against the mean edge length h, one colour per case, variants by line style.
#
#   gnuplot plots/fig7.gp                                      # results/ -> plots/fig7.png, .svg
#   gnuplot -e "metric='err_l2'; out='/tmp/f7'" plots/fig7.gp  # another metric, elsewhere
#
# Variables (set with -e): resdir (default "results": reads resdir/cases.tsv and
# resdir/<domain>.tsv), metric (err_mass | err_l2 | err_edge_l2 | err_edge_max; default
# err_mass, the M^Id-norm error: the paper does not say which one its Fig. 7 plots),
# out (output path without extension, default "plots/fig7"), formats (default "png svg").
# Only cases with fig7 = yes in their case file are drawn. Needs awk.

if (!exists("resdir"))  resdir  = "results"
if (!exists("metric"))  metric  = "err_mass"
if (!exists("out"))     out     = "plots/fig7"
if (!exists("formats")) formats = "png svg"

casetab = resdir."/cases.tsv"
cases_of(d) = system(sprintf("awk -F'\t' 'NR>1 && $2==\"%s\" && $6==\"yes\" {print $1}' %s", d, casetab))
field_of(c, k) = system(sprintf("awk -F'\t' 'NR>1 && $1==\"%s\" {print $%d; exit}' %s", c, k, casetab))
rows(c, v, d) = sprintf("< awk -F'\t' 'NR==1 || ($1==\"%s\" && $4==\"%s\")' %s/%s.tsv", c, v, resdir, d)
mname = metric eq "err_mass" ? "relative M^Id-norm error of omega_h" : \
        metric eq "err_l2" ? "relative L2 error of the Whitney reconstruction" : \
        metric eq "err_edge_l2" ? "relative l2 error of the edge values" : "relative max error of the edge values"

domains = "disk concave sphere"
titles  = "disk concave_polygon sphere"

pngterm = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"

do for [fmt in formats] {
    if (fmt eq "png") {
        set terminal @pngterm size 1650,640 enhanced font "Sans,11"
    } else {
        set terminal svg size 1650,640 enhanced font "Sans,11" background "white"
    }
    set output out.".".fmt
    set multiplot layout 1,3 title sprintf("Fig. 7: convergence of the discrete covariant derivative (%s, column %s)", mname, metric) noenhanced
    set logscale xy
    set format x "%g"
    set xtics ("0.001" 0.001, "0.002" 0.002, "0.005" 0.005, "0.01" 0.01, "0.02" 0.02, "0.03" 0.03, "0.05" 0.05, \
               "0.1" 0.1, "0.2" 0.2, "0.5" 0.5, "1" 1)
    set format y "10^{%L}"
    set grid xtics ytics mxtics mytics lc rgb "#dddddd"
    set key inside top left Left reverse font ",8" spacing 1.0 samplen 2.5 noenhanced nobox opaque
    set xlabel "mean edge length h"
    set ylabel mname noenhanced
    do for [i=1:3] {
        d = word(domains, i)
        set title (word(titles, i) eq "concave_polygon" ? "concave polygon" : word(titles, i))
        cl = cases_of(d)
        f = resdir."/".d.".tsv"
        unset object 1
        unset label 1
        unset label 2
        if (words(cl) > 0 && system("test -s ".f." && echo y") eq "y") {
            # extent of the panel's data for the slope-1 triangle
            stats f using "h_mean" nooutput name "X"
            stats f using metric nooutput name "Y"
            lx0 = log(X_min); lx1 = log(X_max); ly0 = log(Y_min)
            xa = exp(lx0 + 0.62*(lx1-lx0)); xb = xa*2.0
            ya = exp(ly0) * 0.8; yb = ya*2.0
            set object 1 polygon from first xa,ya to first xb,ya to first xb,yb to first xa,ya fc rgb "#f0f0f0" fs solid border lc rgb "black" lw 1
            set label 1 "1" at first sqrt(xa*xb), ya*0.86 center font ",10"
            set label 2 "1" at first xb*1.06, sqrt(ya*yb) left font ",10"
            set xrange [X_min/1.25:X_max*1.25]
            set yrange [exp(ly0)*0.55:Y_max*exp(0.55*(log(Y_max)-ly0))]
            plot for [c in cl] rows(c, "full", d) using "h_mean":metric with linespoints lw 2.2 dt 1 pt 7 ps 0.7 lc rgb field_of(c, 5) title field_of(c, 3) noenhanced, \
                 for [c in cl] rows(c, "mean", d) using "h_mean":metric with linespoints lw 2.0 dt 2 pt 6 ps 0.7 lc rgb field_of(c, 5) notitle, \
                 for [c in cl] rows(c, "oracle", d) using "h_mean":metric with linespoints lw 1.0 dt 3 pt 1 ps 0.6 lc rgb field_of(c, 5) notitle, \
                 keyentry with lines lw 2.2 dt 1 lc rgb "black" title (i == 3 ? "full (mean + Dirac residuals)" : ""), \
                 keyentry with lines lw 2.0 dt 2 lc rgb "black" title (i == 3 ? "mean tensor only" : ""), \
                 keyentry with lines lw 1.0 dt 3 lc rgb "black" title (i == 3 ? "oracle (analytic tensor)" : "")
            set xrange [*:*]; set yrange [*:*]
        } else {
            set label 1 sprintf("no results for %s", d) at graph 0.5, 0.5 center
            unset logscale
            set xrange [0:1]; set yrange [0:1]
            plot NaN notitle
            set logscale xy
            set xrange [*:*]; set yrange [*:*]
        }
    }
    unset multiplot
    unset output
}
