# figures_style.gp: shared style of the vector-field figures; scripts/figures.py writes the
# per-figure scripts that load this and call `eval set_term(width, height)`.
# Variables given on the command line: term ('png' or 'svg'), out (output file name).
set_term(w, h) = (term eq 'svg') ? \
    sprintf("set term svg size %d,%d font 'Helvetica,11'; set output '%s'", w, h, out) : \
    sprintf("set term pngcairo size %d,%d font 'Helvetica,10'; set output '%s'", w, h, out)
rgb(g) = int(255 * g) * 65536 + int(255 * g) * 256 + int(255 * g)
set size ratio -1
unset key
unset xtics
unset ytics
unset border
set palette defined (0 '#2c7bb6', 0.35 '#abd9e9', 0.5 '#ffffbf', 0.7 '#fdae61', 1 '#d7191c')
set cbtics font ',8'
# Faces: in PNG a border in the face's own colour hides the antialiasing seams between
# neighbours; SVG polygons are drawn with crisp edges (no seams), so no border: half the size.
fill_border = (term eq 'svg') ? 'noborder' : "border lc rgb '#a8a8a8'"
