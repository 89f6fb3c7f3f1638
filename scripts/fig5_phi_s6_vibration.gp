# Fig. 5: mean phi_V and S6 (interior grains) against vibration duration.
load scriptdir.'/common.gp'
set multiplot layout 1,2
set xlabel "vibration duration / s"
f = data.'/tables/vibration.tsv'
set ylabel "mean phi_V"; set title "mean phi_V"
plot for [g in geoms] f using (sel(g, 1e5) ? column('vibration_s') : NaN):(column('mean_phi_V')) smooth unique w lp pt 7 t g
set ylabel "mean S6"; set title "mean S6"
plot for [g in geoms] f using (sel(g, 1e5) ? column('vibration_s') : NaN):(column('mean_S6')) smooth unique w lp pt 7 t g
unset multiplot
