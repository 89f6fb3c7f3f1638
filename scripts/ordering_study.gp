# Ordering study (scripts/ordering_study.sh): mean interior S6, the fraction of interior grains
# with S6 >= 8 and mean interior phi_V against vibration time, one curve per variant, from
# ordering.tsv (columns by name).
set terminal pngcairo size 1800,560 font ",11" noenhanced
set output out
set datafile separator "\t"
set multiplot layout 1,3
set logscale x 2
set xlabel "vibration duration / s (0.25 = compressed, not vibrated)"
set key left top font ",9"
vars = system("awk -F'\t' 'NR>1{print $1}' ".data." | awk '!s[$0]++' | tr '\n' ' '")
tx(t) = t > 0 ? t : 0.25
set ylabel "mean interior S6"; set title "bond order S6 (0-12)"
plot for [v in vars] data using (strcol(1) eq v ? tx(column('vibration_s')) : NaN):(column('mean_S6')) w lp pt 7 t v
set ylabel "fraction"; set title "interior grains with S6 >= 8"
plot for [v in vars] data using (strcol(1) eq v ? tx(column('vibration_s')) : NaN):(column('fraction_S6_ge_8')) w lp pt 7 t v
set ylabel "mean interior phi_V"; set title "Voronoi packing fraction phi_V"
plot for [v in vars] data using (strcol(1) eq v ? tx(column('vibration_s')) : NaN):(column('mean_phi_V')) w lp pt 7 t v
unset multiplot
