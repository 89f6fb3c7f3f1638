# Fig. 5: mean phi_V, mean S6 and the share of grains with S6 >= 8 (interior grains) against
# vibration duration: mean over seeds with the seeds' standard deviation as error bars. Runs stop
# at different doublings (the quasi-equilibrium rule): a mean over fewer seeds than the
# geometry's compressed state has is ringed.
load scriptdir.'/common.gp'
set multiplot layout 1,3
set xlabel "vibration duration / s"
set logscale x 2
set xrange [0.6:*]  # to the longest vibration (caps up to 64 s)
set offsets graph 0, graph 0.05, 0, 0  # the last snapshot off the frame
f = data.'/tables/vibration_seeds.tsv'
# the compressed state (0 s) sits at 0.75 s on the log axis
tx(t) = (t > 0) ? t : 0.75
sd(c) = (column(c) == column(c)) ? column(c) : 0
# the seeds of the compressed state (its row comes first), and whether a row has fewer
n0 = 0
fewer(t) = (t <= 0) ? (n0 = column('seeds'), 0) : (column('seeds') < n0)
set ylabel "mean phi_V"; set title "mean phi_V (0.75 s: compressed; ringed: a mean of fewer seeds)"
plot for [g in geoms] rows(f, g, 1e5) using (tx(column('vibration_s'))):(column('mean_phi_V')):(sd('mean_phi_V_sd')) w yerrorlines pt 7 t g, \
  for [g in geoms] rows(f, g, 1e5) using (tx(column('vibration_s'))):(fewer(column('vibration_s')) ? column('mean_phi_V') : 1/0) w p pt 6 ps 2.2 lc rgb "black" notitle
set ylabel "mean S6"; set title "mean interior S6 (error bars: sd over seeds)"
plot for [g in geoms] rows(f, g, 1e5) using (tx(column('vibration_s'))):(column('mean_S6')):(sd('mean_S6_sd')) w yerrorlines pt 7 t g, \
  for [g in geoms] rows(f, g, 1e5) using (tx(column('vibration_s'))):(fewer(column('vibration_s')) ? column('mean_S6') : 1/0) w p pt 6 ps 2.2 lc rgb "black" notitle
set ylabel "interior grains with S6 >= 8 / %"; set title "ordered share"
plot for [g in geoms] rows(f, g, 1e5) using (tx(column('vibration_s'))):(100 * column('ordered_fraction')):(100 * sd('ordered_fraction_sd')) w yerrorlines pt 7 t g, \
  for [g in geoms] rows(f, g, 1e5) using (tx(column('vibration_s'))):(fewer(column('vibration_s')) ? 100 * column('ordered_fraction') : 1/0) w p pt 6 ps 2.2 lc rgb "black" notitle
unset multiplot
