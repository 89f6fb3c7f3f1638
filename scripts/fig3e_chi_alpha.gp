# Fig. 3e: chi(alpha) = 1.3121 alpha^-0.19 (eq. 2-5) and the unit means of our solves.
load scriptdir.'/common.gp'
set logscale x
set xlabel "alpha = k_s / k'_g"; set ylabel "chi"
set xrange [3:2e4]
set title "chi against alpha: eq. 2-5 and the mean over units of every paper solve"
chi(a) = 1.3121 * a**(-0.19)
plot chi(x) w l lw 2 t "eq. 2-5", \
     data.'/tables/vibration.tsv' using (column('alpha_mean')):(column('chi_mean')) w p pt 7 t "solves (unit means, cylinders=auto)"
