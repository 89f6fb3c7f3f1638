# make demo: k_eff (eqs. 2-13, 2-14) and the volume mean of k_zz against helium pressure, alpha
# on the second axis.
load scriptdir.'/common.gp'
set terminal pngcairo size 1000,650 font ",11" noenhanced
set output out
set logscale x; set logscale y2
set xlabel "helium pressure / Pa"; set ylabel "k / (W/mK)"; set y2label "alpha = k_s / k'_g"
set y2tics; set ytics nomirror
set key left top
# The grain count comes from the table, so the title says what was run.
stats data using (column('grains')) nooutput
set title sprintf("demo: %d glass grains (configs/packer/small.toml), last snapshot, helium 293.15 K", STATS_max)
plot data using (column('pressure_Pa')):(column('k_eff_flux')) w lp pt 7 t "k_eff eq. 2-13", \
     '' using (column('pressure_Pa')):(column('k_eff_gradient')) w lp pt 5 t "k_eff eq. 2-14", \
     '' using (column('pressure_Pa')):(column('kzz_volume_mean')) w lp pt 9 t "<k_zz>_V (eq. 4-2)", \
     '' using (column('pressure_Pa')):(column('alpha_mean')) axes x1y2 w lp dt 2 pt 6 t "alpha (right)"
