# Shared gnuplot settings of the pipeline figures. plot.sh sets `out`, `data`, `scriptdir`.
set terminal pngcairo size 1400,900 font ",11" noenhanced
set output out
set datafile separator "\t"
set datafile columnheaders
set datafile missing "nan"
set grid
# What was run (plot.sh passes PLOT_RUN), at the foot of the figure: every figure says it.
if (exists("run") && strlen(run) > 0) set label 999 run at screen 0.005, 0.012 left font ",9" front
geoms = "D30_H75 D40_H60 D50_H25"
# rows of one case (strcol('case')) at one pressure
sel(c, p) = (strcol('case') eq c && abs(column('pressure_Pa') - p) <= 1e-6 * p)
