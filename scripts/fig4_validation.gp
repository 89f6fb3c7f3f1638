# Fig. 4: validation. Left: glass and 304 steel beads in air against load (ours eq. 2-13, the
# unverified literature bands, Zehner-Schluender at our mean phi_V). Right: Li4SiO4 in helium
# against pressure.
load scriptdir.'/common.gp'
set multiplot layout 1,2
v = data.'/tables/validation.tsv'
ref = 'data/validation/measured.tsv'
set logscale x
set xlabel "load / Pa"; set ylabel "k_eff / (W/mK)"; set title "glass and 304 steel beads in air"
set key left top
plot v using (strcol('case') eq 'glass_air' ? column('load_Pa') : NaN):(column('k_eff_flux')) smooth unique w lp pt 7 t "glass, ours (2-13)", \
     v using (strcol('case') eq 'steel_air' ? column('load_Pa') : NaN):(column('k_eff_flux')) smooth unique w lp pt 5 t "steel, ours (2-13)", \
     ref using (strcol('case') eq 'glass_air' ? column('x') : NaN):((column('k_low') + column('k_high')) / 2):(column('k_low')):(column('k_high')) w yerrorbars pt 6 t "glass band (unverified)", \
     ref using (strcol('case') eq 'steel_air' ? column('x') : NaN):((column('k_low') + column('k_high')) / 2):(column('k_low')):(column('k_high')) w yerrorbars pt 4 t "steel band (unverified)"
set xlabel "helium pressure / Pa"; set title "Li4SiO4 pebble bed in helium"
plot v using (strcol('case') eq 'li4sio4_helium' ? column('pressure_Pa') : NaN):(column('k_eff_flux')) smooth unique w lp pt 7 t "ours (2-13)", \
     ref using (strcol('case') eq 'li4sio4_helium' ? column('x') : NaN):((column('k_low') + column('k_high')) / 2):(column('k_low')):(column('k_high')) w yerrorbars pt 6 t "band (unverified)"
unset multiplot
