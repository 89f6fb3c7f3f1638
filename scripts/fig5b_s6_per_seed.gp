# Fig. 5b: mean interior S6 of every seed against vibration duration, one panel per geometry,
# each curve to the snapshot where its run stopped (the quasi-equilibrium rule or the cap,
# X.run.json vibration.stop).
load scriptdir.'/common.gp'
set multiplot layout 1,3
set xlabel "vibration duration / s"
set ylabel "mean interior S6"
set logscale x 2
set xrange [0.6:*]
set yrange [0:12]
set offsets graph 0, graph 0.05, 0, 0  # the last snapshot off the frame
f = data.'/tables/vibration.tsv'
tx(t) = (t > 0) ? t : 0.75  # the compressed state (0 s) at 0.75 s on the log axis
# the cases of one geometry in the table, e.g. "D40_H60_seed1 D40_H60_seed2"
cases_of(g) = system(sprintf("awk -F'\\t' '/^#/ { next } !h { h = 1; for (i = 1; i <= NF; i++) k[$i] = i; next } index($k[\"case\"], \"%s_seed\") == 1 && !seen[$k[\"case\"]]++ { printf \"%%s \", $k[\"case\"] }' '%s'", g, f))
do for [g in geoms] {
  set title g." (0.75 s: compressed; dashed: S6 = 6, ordered)"
  set arrow 1 from graph 0, first 6 to graph 1, first 6 nohead dt 2 lc rgb "gray40"
  cs = cases_of(g)
  plot for [c in cs] rows(f, c, 1e5) using (tx(column('vibration_s'))):(column('mean_S6')) w lp pt 7 t c
}
unset multiplot
