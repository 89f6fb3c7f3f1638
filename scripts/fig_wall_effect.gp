# The wall effect (make paper-periodic): D40 cylinders against laterally periodic beds of the
# same grains and cross-section, against vibration time. Top: k_eff (eq. 2-14) of both beds and
# the periodic bed's bulk K_xx, K_yy, K_zz at 10 Pa and 1e5 Pa (means over seeds, error bars
# their sd). Bottom: the wall effect k_cyl / k_per - 1 with its 95 % interval, and mean S6.
load scriptdir.'/common.gp'
# margins leave the foot line (common.gp) below the bottom row's x labels
set multiplot layout 2,2 margins 0.07, 0.98, 0.11, 0.95 spacing 0.08, 0.12
f = data.'/tables/wall_effect.tsv'
sd(c) = (column(c) == column(c)) ? column(c) : 0
tx(t) = (t > 0) ? t : 0.75
# rows of one pressure (the header kept), as a data source
prow(f, p) = sprintf("< awk -F'\\t' -v p=%.10g 'NR == 1 { for (i = 1; i <= NF; i++) k[$i] = i; print; next } $k[\"pressure_Pa\"] + 0 == p' '%s'", p, f)
set xlabel "vibration duration / s (0.75: compressed)"
set logscale x 2
set xrange [0.6:20]
do for [p in "10 100000"] {
  pp = real(p)
  set ylabel "k / (W/mK)"; set title sprintf("helium %g Pa: cylinder k_eff vs periodic bed k_eff and bulk K", pp)
  set key left top
  plot prow(f, pp) using (tx(column('vibration_s'))):(column('k_eff_gradient_cylinder')):(sd('k_eff_gradient_cylinder_sd')) w yerrorlines pt 7 lw 2 t "cylinder k_eff (2-14)", \
       prow(f, pp) using (tx(column('vibration_s'))):(column('k_eff_gradient_periodic')):(sd('k_eff_gradient_periodic_sd')) w yerrorlines pt 5 lw 2 t "periodic k_eff (2-14)", \
       prow(f, pp) using (tx(column('vibration_s'))):(column('K_xx')):(sd('K_xx_sd')) w yerrorlines pt 4 dt 2 t "periodic K_xx", \
       prow(f, pp) using (tx(column('vibration_s'))):(column('K_yy')):(sd('K_yy_sd')) w yerrorlines pt 6 dt 2 t "periodic K_yy", \
       prow(f, pp) using (tx(column('vibration_s'))):(column('K_zz')):(sd('K_zz_sd')) w yerrorlines pt 8 dt 2 t "periodic K_zz"
}
set ylabel "k_cyl / k_per - 1 / %"; set title "wall effect on k_eff (2-14), 95 % interval"
set key left bottom
# the effect as points and lines (one seed has no interval), the interval as bars where there is one
plot prow(f, 10) using (tx(column('vibration_s'))):(column('wall_effect_pct')) w lp pt 7 lc 1 t "10 Pa", \
     prow(f, 10) using (tx(column('vibration_s'))):(column('wall_effect_pct')):(column('wall_effect_lo')):(column('wall_effect_hi')) w yerrorbars pt 7 lc 1 notitle, \
     prow(f, 100000) using (tx(column('vibration_s'))):(column('wall_effect_pct')) w lp pt 5 lc 2 t "1e5 Pa", \
     prow(f, 100000) using (tx(column('vibration_s'))):(column('wall_effect_pct')):(column('wall_effect_lo')):(column('wall_effect_hi')) w yerrorbars pt 5 lc 2 notitle, \
     0 w l lc rgb "black" notitle
set ylabel "mean interior S6"; set title "ordering: mean S6 (sd over seeds)"
set key left top
plot prow(f, 100000) using (tx(column('vibration_s'))):(column('mean_S6_cylinder')):(sd('mean_S6_cylinder_sd')) w yerrorlines pt 7 t "cylinder", \
     prow(f, 100000) using (tx(column('vibration_s'))):(column('mean_S6_periodic')):(sd('mean_S6_periodic_sd')) w yerrorlines pt 5 t "periodic"
unset multiplot
