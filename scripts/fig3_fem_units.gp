# Fig. 3 from our FEM contact units (thermal chi-table): `data` is TABLE.units.tsv; the fits are
# read from TABLE.fit.tsv beside it.
# (a)/(b) H_FEM (points) and H_BOB (lines) against r_cont / r_c and h / r_c for several alpha;
# (c)/(d) chi (eq. 2-4) per unit; (e) chi against alpha: per-alpha means of both scenarios
# (rule "conditioned"), our fit, the paper-rule fit, eq. 2-5 and the literature values;
# (f) the modified model with our fit (eq. 2-3 in series with BOB) against H_FEM.
set terminal pngcairo size 1800,1100 font ",11" noenhanced
set output out
set datafile separator "\t"
set datafile columnheaders
set datafile missing "nan"
set grid
# What was run (plot.sh passes PLOT_RUN), at the foot, with room kept for it (as common.gp does).
if (exists("run") && strlen(run) > 0) set label 999 run at screen 0.005, 0.012 left font ",9" front; set bmargin 5
units = data
fits = data[1:strlen(data) - strlen('.units.tsv')].'.fit.tsv'
alphas = "4 10 100 1000 10000 1000000"
is(sc, a) = (strcol('scenario') eq sc && abs(column('alpha') - a) <= 1e-9 * a)
stats fits using (strcol('rule') eq 'conditioned' ? column('a') : NaN) nooutput name "A"
stats fits using (strcol('rule') eq 'conditioned' ? column('b') : NaN) nooutput name "B"
stats fits using (strcol('rule') eq 'paper' ? column('a') : NaN) nooutput name "AP"
stats fits using (strcol('rule') eq 'paper' ? column('b') : NaN) nooutput name "BP"
ours(x) = A_mean * x**B_mean
paper_rule(x) = AP_mean * x**BP_mean
eq25(x) = 1.3121 * x**(-0.19)
# eq. 2-3, two cylinders of r_eff = chi r_c in series with BOB (all / (Delta T k_s r_c))
modified(hbob, chi) = 1 / (1 / hbob + 2 / (pi * chi**2))

set multiplot layout 2,3
set logscale xy
set format y "%.0e"
set key left top font ",9"
set title "(a) contacting: H_FEM (points), H_BOB (lines)"
set xlabel "r_cont / r_c"; set ylabel "H / (dT k_s r_c)"
plot for [i=1:words(alphas)] units using (is('contact', word(alphas,i)+0) ? column('geometry') : NaN):(column('H_FEM')) w p pt 7 lc i t "alpha=".word(alphas,i), \
     for [i=1:words(alphas)] units using (is('contact', word(alphas,i)+0) ? column('geometry') : NaN):(column('H_BOB')) w l lc i notitle
set title "(b) separated: H_FEM (points), H_BOB (lines)"
set xlabel "h / r_c"
set format x "%.0e"
set key left bottom maxrows 3 font ",9"  # below the lowest curve, in two columns
plot for [i=1:words(alphas)] units using (is('gap', word(alphas,i)+0) ? column('geometry') : NaN):(column('H_FEM')) w p pt 7 lc i t "alpha=".word(alphas,i), \
     for [i=1:words(alphas)] units using (is('gap', word(alphas,i)+0) ? column('geometry') : NaN):(column('H_BOB')) w l lc i notitle
unset logscale y
set format y "%g"
set format x "%g"
set title "(c) contacting: chi by eq. 2-4"
set xlabel "r_cont / r_c"; set ylabel "chi"
set yrange [0:1.6]
set key left top
fitalphas = "4 10 20 50 100 200 500 1000"
plot for [i=1:words(fitalphas)] units using (is('contact', word(fitalphas,i)+0) ? column('geometry') : NaN):(column('chi')) w lp pt 7 lc i t "alpha=".word(fitalphas,i)
set title "(d) separated: chi by eq. 2-4 (open: |1 - H_FEM/H_BOB| < 5 %, left out)"
set xlabel "h / r_c"
set format x "%.0e"
set yrange [-1.5:2.5]
plot for [i=1:words(fitalphas)] units using (is('gap', word(fitalphas,i)+0) && column('chi_sensitivity') <= 10 ? column('geometry') : NaN):(column('chi')) w lp pt 7 lc i t "alpha=".word(fitalphas,i), \
     for [i=1:words(fitalphas)] units using (is('gap', word(fitalphas,i)+0) && column('chi_sensitivity') > 10 ? column('geometry') : NaN):(column('chi')) w p pt 6 lc i notitle
set format x "%g"
set title sprintf("(e) chi against alpha; ours: %.4f alpha^%.4f", A_mean, B_mean)
set xlabel "alpha = k_s / k_g"
set yrange [0:1.3]
set xrange [3:1.5e3]
set key right top
plot fits using (strcol('rule') eq 'conditioned' ? column('alpha') : NaN):(column('chi_contact_mean')) w p pt 7 ps 1.5 t "contacting (mean)", \
     fits using (strcol('rule') eq 'conditioned' ? column('alpha') : NaN):(column('chi_gap_mean')) w p pt 5 ps 1.5 t "separated (mean, conditioned)", \
     fits using (strcol('rule') eq 'paper' ? column('alpha') : NaN):(column('chi_gap_mean')) w p pt 4 ps 1.5 t "separated (mean, every positive chi)", \
     ours(x) w l lw 2 t "our fit (conditioned)", paper_rule(x) w l dt 3 t "our fit (paper rule)", eq25(x) w l dt 2 lw 2 t "eq. 2-5 (paper)", \
     '-' w p pt 9 ps 2 t "literature (10: 0.71, 120: 0.5)"
alpha	chi
10	0.71
120	0.5
e
set title "(f) modified BOB with our fit against H_FEM (alpha <= 1000)"
set logscale xy
set xrange [*:*]; set yrange [*:*]
set format x "%.0e"; set format y "%.0e"
set xlabel "H_FEM / (dT k_s r_c)"; set ylabel "H_modified / (dT k_s r_c)"
set key left top
plot units using (strcol('scenario') eq 'contact' && column('alpha') <= 1000 ? column('H_FEM') : NaN):(modified(column('H_BOB'), ours(column('alpha')))) w p pt 7 t "contacting", \
     units using (strcol('scenario') eq 'gap' && column('alpha') <= 1000 ? column('H_FEM') : NaN):(modified(column('H_BOB'), ours(column('alpha')))) w p pt 5 t "separated", \
     x w l dt 2 t "equal"
unset multiplot
