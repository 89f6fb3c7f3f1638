# Shared gnuplot settings of the pipeline figures. plot.sh sets `out`, `data`, `scriptdir`.
set terminal pngcairo size 1400,900 font ",11" noenhanced
set output out
set datafile separator "\t"
set datafile columnheaders
set datafile missing "nan"
set grid
# What was run (plot.sh passes PLOT_RUN), at the foot of the figure: every figure says it.
# Room is kept below every x-axis label for it (the label sat on Fig. 5's x-axis labels).
if (exists("run") && strlen(run) > 0) set label 999 run at screen 0.005, 0.012 left font ",9" front; set bmargin 5
geoms = "D30_H75 D40_H60 D50_H25"
# rows of one case (strcol('case')) at one pressure
sel(c, p) = (strcol('case') eq c && abs(column('pressure_Pa') - p) <= 1e-6 * p)
# rows(file, case, pressure): the header and the rows of one case at one pressure, as a data
# source (lines drawn through rows that a NaN-returning `using` skips are broken in gnuplot 5.4)
# (a "#" line before the header, as gkpipe writes its command, is passed through)
rows(f, c, p) = sprintf("< awk -F'\\t' -v g='%s' -v p=%.10g '/^#/ { print; next } !h { h = 1; for (i = 1; i <= NF; i++) k[$i] = i; print; next } $k[\"case\"] == g && $k[\"pressure_Pa\"] + 0 == p' '%s'", c, p, f)
