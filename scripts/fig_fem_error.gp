# Network against the continuum FEM of periodic lattices and random DEM cells (issue 19): `data` is error_table.tsv
# of scripts/fem_error_table.py. One panel per network model (paper, chi = fem, partitioned-bob): K_network / K_FEM - 1 against
# alpha for each lattice and contact and each random cell (by its DEM friction; vacuum drawn at alpha = 1e5); the HS upper bound of each
# row as K_HS / K_FEM - 1 (crosses): a network above it exceeds every arrangement of the phases.
load scriptdir.'/common.gp'
set terminal pngcairo size 2200,700 font ",11" noenhanced
set output out
set multiplot layout 1,3
set logscale x
set xrange [2:3e5]
set xtics ("4" 4, "10" 10, "100" 100, "1000" 1000, "vacuum" 1e5)
set xlabel "alpha = k_s / k_g"
set ylabel "K_network / K_FEM - 1  (%)"
set key outside right top font ",9"
set bmargin 5
sel(l, c, r, s) = (strcol('lattice') eq l && strcol('contact') eq c && abs(column('ratio') - r) <= 1e-9 * r && column('seed') == s)
cases = "sc:neck:0.02:0 sc:neck:0.05:0 sc:neck:0.1:0 sc:gap:0.001:0 sc:gap:0.01:0 sc:gap:0.1:0 bcc:neck:0.02:0 bcc:neck:0.05:0 bcc:neck:0.1:0 bcc:gap:0.001:0 bcc:gap:0.01:0 bcc:gap:0.1:0 fcc:neck:0.02:0 fcc:neck:0.05:0 fcc:neck:0.1:0 fcc:gap:0.001:0 fcc:gap:0.01:0 fcc:gap:0.1:0 random:friction:0:1 random:friction:0.05:1 random:friction:0.1:1 random:friction:0.3:1 random:friction:1:1 random:friction:0.05:3 random:friction:0.1:3 random:friction:0.15:3"
part(s, i) = word(system(sprintf("echo '%s' | tr ':' ' '", s)), i)
lt(l) = (l eq 'sc' ? 1 : (l eq 'bcc' ? 2 : (l eq 'fcc' ? 3 : 4)))
pt(c, r) = (c eq 'friction' ? (r < 0.01 ? 10 : (r < 0.07 ? 11 : (r < 0.12 ? 12 : (r < 0.2 ? 15 : (r < 0.5 ? 13 : 14))))) : c eq 'neck' ? (r < 0.03 ? 4 : (r < 0.07 ? 6 : 8)) : (r < 0.005 ? 5 : (r < 0.05 ? 7 : 9)))
do for [model in "paper chi_fem partitioned"] {
  set title sprintf("network %s against the FEM (lines); HS upper bound (crosses)", model)
  if (model eq "partitioned") { set yrange [-25:25] } else { set autoscale y }
  set arrow 1 from 2, 10 to 3e5, 10 nohead dt 2 lc rgb "gray40"
  set arrow 2 from 2, -10 to 3e5, -10 nohead dt 2 lc rgb "gray40"
  plot for [k=1:words(cases)] data using (sel(part(word(cases,k),1), part(word(cases,k),2), part(word(cases,k),3)+0, part(word(cases,k),4)+0) ? column('alpha_plot') : NaN):(column(model.'_error_pct')) \
         w lp lc lt(part(word(cases,k),1)) + (part(word(cases,k),4) + 0 > 1 ? 1 : 0) pt pt(part(word(cases,k),2), part(word(cases,k),3)+0) ps 1.2 t word(cases,k), \
       data using (column('alpha_plot')):(100 * (column('hs_upper_over_ks') / column('fem_K_over_ks') - 1) < 200 ? 100 * (column('hs_upper_over_ks') / column('fem_K_over_ks') - 1) : NaN) \
         w p pt 2 lc rgb "gray50" t "HS upper / FEM - 1"
}
unset multiplot
