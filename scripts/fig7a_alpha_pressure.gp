# Fig. 7a: alpha against helium pressure, 2.3 mm SiO2 at 20 C (unit mean over an SC lattice).
load scriptdir.'/common.gp'
set logscale xy
set xlabel "helium pressure / Pa"; set ylabel "alpha = k_s / k'_g"
set rmargin 5  # the last x tic label inside the figure
set title "alpha(P): SiO2 2.3 mm in helium, 293 K (mean over the units of a 4x4x4 SC lattice)"
plot data.'/tables/alpha.tsv' using (column('pressure_Pa')):(column('alpha_mean')) w lp pt 7 t "alpha_mean"
