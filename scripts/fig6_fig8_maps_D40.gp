# Figs. 6 and 8: radial-height maps of S6, k_zz/k_s, theta_z and H_flow of D40 (all snapshots,
# left to right), from `structure map` CSVs (solve at 1e5 Pa, alpha ~ 10). PLOT_VARS gives the
# case directory (d40) and its snapshot indices (snaps), which the DEM decided.
load scriptdir.'/common.gp'
set terminal pngcairo size 1800,1400 font ",10" noenhanced
set output out
set datafile separator ","
ns = words(snaps)
# one height for every panel (a vibrated bed is lower), room on the right for the last colour bar
zmax = 0; rmax = 0
do for [s in snaps] {
  stats data.'/'.d40.'/s'.s.'/map.csv' using (column('z_hi') * 1000):(column('r_hi') * 1000) name "Z" nooutput
  zmax = (Z_max_x > zmax) ? Z_max_x : zmax; rmax = (Z_max_y > rmax) ? Z_max_y : rmax
}
set yrange [0:zmax]
set xrange [0:rmax]
set format cb "%.2g"
# a snapshot's label (compressed, vibrated_1.00s, ...) from its snapshot.json
label_of(s) = system(sprintf("sed -n 's/.*\"label\":\"\\([^\"]*\\)\".*/\\1/p' '%s/%s/s%s/snapshot.json'", data, d40, s))
set multiplot layout 4,ns margins 0.03,0.96,0.07,0.97 spacing 0.055,0.07
unset key; set size ratio -1
set xlabel "radial distance (or x) / mm"; set ylabel "z / mm"
set palette rgbformulae 33,13,10
fields = "S6_mean k_zz_mean theta_z_mean H_flow_mean"
names = "S6 k_zz/k_s theta_z H_flow/W"
do for [i = 1:4] {
  fld = word(fields, i)
  # one colour scale per row, so the evolution across snapshots is visible
  lo = 1e30; hi = -1e30
  do for [s in snaps] {
    stats data.'/'.d40.'/s'.s.'/map.csv' using (fld eq 'k_zz_mean' ? column(fld) / ks : column(fld)) name "M" nooutput
    lo = (M_min < lo) ? M_min : lo; hi = (M_max > hi) ? M_max : hi
  }
  set cbrange [lo:hi]
  do for [s in snaps] {
    m = data.'/'.d40.'/s'.s.'/map.csv'
    set title sprintf("%s, %s", word(names, i), label_of(s))
    plot m using (($1 + $2) / 2 * 1000):((column('z_lo') + column('z_hi')) / 2 * 1000):(($1 - $2) / 2 * 1000):((column('z_hi') - column('z_lo')) / 2 * 1000):(fld eq 'k_zz_mean' ? column(fld) / ks : column(fld)) with boxxyerror fs solid 1.0 noborder fc palette
  }
}
unset multiplot
