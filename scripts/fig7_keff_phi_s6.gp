# Fig. 7b-e: k_eff (eq. 2-14) against mean phi_V and mean S6 at the largest alpha (10 Pa) and the
# smallest (1e5 Pa): means over seeds, error bars the seeds' standard deviations; the lines join
# the snapshots in order of vibration time.
load scriptdir.'/common.gp'
set multiplot layout 2,2
f = data.'/tables/vibration_seeds.tsv'
sd(c) = (column(c) == column(c)) ? column(c) : 0
set offsets 0, 0, graph 0.05, graph 0.05  # no point or error bar on the frame
do for [p in "10 100000"] {
  pp = real(p)
  # k_eff rises with order at 1e5 Pa (the key then goes where the curves are not)
  if (pp > 1000) { set key bottom right } else { set key top right }
  set ylabel "k_eff eq. 2-14 / (W/mK)"
  set xlabel "mean phi_V"; set title sprintf("k_eff vs phi_V, helium %g Pa", pp)
  plot for [g in geoms] rows(f, g, pp) using (column('mean_phi_V')):(column('k_eff_gradient')):(sd('mean_phi_V_sd')):(sd('k_eff_gradient_sd')) w xyerrorlines pt 7 t g
  set xlabel "mean S6"; set title sprintf("k_eff vs S6, helium %g Pa", pp)
  plot for [g in geoms] rows(f, g, pp) using (column('mean_S6')):(column('k_eff_gradient')):(sd('mean_S6_sd')):(sd('k_eff_gradient_sd')) w xyerrorlines pt 7 t g
}
unset multiplot
