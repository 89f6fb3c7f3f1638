# Figs. 9 and 10: (S6, k_zz), (S6, theta_z), (phi_V, k_zz) of the map cells of the last
# snapshot of each geometry (1e5 Pa); Pearson r over interior grains from structure correlate.
# PLOT_VARS gives `cases` (one case per geometry, in the order of geoms) and `lastsnaps`, the
# index of each case's last snapshot.
load scriptdir.'/common.gp'
set terminal pngcairo size 1500,1300 font ",10" noenhanced
set output out
set multiplot layout 3,3
unset key
t = data.'/tables/vibration.tsv'
do for [gi = 1:words(geoms)] {
  g = word(cases, gi)
  set datafile separator "\t"
  # the coefficients of the last (longest vibrated) snapshot, over interior grains
  stats t using (sel(g, 1e5) ? column('vibration_s') : NaN) name "T" nooutput
  last(col) = (sel(g, 1e5) && column('vibration_s') == T_max) ? column(col) : NaN
  stats t using (last('pearson_S6_kzz')) name "A" nooutput
  stats t using (last('pearson_S6_theta_z')) name "B" nooutput
  stats t using (last('pearson_phiV_kzz')) name "C" nooutput
  set datafile separator ","
  m = data.'/'.g.'/s'.word(lastsnaps, gi).'/map.csv'
  set xlabel "S6 (cell mean)"; set ylabel "k_zz / (W/mK)"; set title sprintf("%s: (S6, k_zz), grain r (last snapshot) = %.3f", g, A_mean)
  plot m using (column('S6_mean')):(column('k_zz_mean')) w p pt 7
  set ylabel "theta_z / rad"; set title sprintf("%s: (S6, theta_z), r = %.3f", g, B_mean)
  plot m using (column('S6_mean')):(column('theta_z_mean')) w p pt 7
  set xlabel "phi_V (cell mean)"; set ylabel "k_zz / (W/mK)"; set title sprintf("%s: (phi_V, k_zz), r = %.3f", g, C_mean)
  plot m using (column('phi_V_mean')):(column('k_zz_mean')) w p pt 7
}
unset multiplot
