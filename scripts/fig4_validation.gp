# Fig. 4: validation. Left: glass and 304 steel beads in air against load (ours eq. 2-13, the
# unverified literature bands, Zehner-Schluender at our mean phi_V). Right: Li4SiO4 in helium
# against pressure.
load scriptdir.'/common.gp'
set multiplot layout 1,2
v = data.'/tables/validation.tsv'
ref = 'data/validation/measured.tsv'
zs = data.'/tables/zehner_schlunder.tsv'
zsval(c) = (strcol('case') eq c && abs(column('phi') - 0.60) < 1e-9) ? column('k_eff_zs') : NaN
stats zs using (zsval('glass_air')) name "ZG" nooutput
stats zs using (zsval('steel_air')) name "ZT" nooutput
stats zs using (zsval('li4sio4_helium')) name "ZL" nooutput
set logscale x
set xrange [3e4:3e6]
set yrange [0:*]
set xlabel "load / Pa"; set ylabel "k_eff / (W/mK)"; set title "glass and 304 steel beads in air"
set key left top
plot v using (strcol('case') eq 'glass_air' ? column('load_Pa') : NaN):(column('k_eff_flux')) smooth unique w lp pt 7 t "glass, ours (2-13)", \
     v using (strcol('case') eq 'steel_air' ? column('load_Pa') : NaN):(column('k_eff_flux')) smooth unique w lp pt 5 t "steel, ours (2-13)", \
     ref using (strcol('case') eq 'glass_air' ? column('x') : NaN):((column('k_low') + column('k_high')) / 2):(column('k_low')):(column('k_high')) w yerrorbars pt 6 t "glass band (unverified)", \
     ref using (strcol('case') eq 'steel_air' ? column('x') : NaN):((column('k_low') + column('k_high')) / 2):(column('k_low')):(column('k_high')) w yerrorbars pt 4 t "steel band (unverified)", \
     ZG_mean w l dt 2 t "Zehner-Schluender glass, phi = 0.60", ZT_mean w l dt 3 t "Zehner-Schluender steel, phi = 0.60"
set xrange [*:*]
set xlabel "helium pressure / Pa"; set title "Li4SiO4 pebble bed in helium"
set key right bottom  # k_eff rises with pressure: the lower right is free
plot v using (strcol('case') eq 'li4sio4_helium' ? column('pressure_Pa') : NaN):(column('k_eff_flux')) smooth unique w lp pt 7 t "ours (2-13)", \
     ref using (strcol('case') eq 'li4sio4_helium' ? column('x') : NaN):((column('k_low') + column('k_high')) / 2):(column('k_low')):(column('k_high')) w yerrorbars pt 6 t "band (unverified)", \
     ZL_mean w l dt 2 t "Zehner-Schluender, phi = 0.60, k_g at 1 bar"
unset multiplot
