# Fig. 11: k_eff against container packing fraction of the artificial media (radii scaled),
# disorder = first snapshot, order = last; alpha = 1000 (left) and 10 (right), Smoluchowski off.
load scriptdir.'/common.gp'
set multiplot layout 1,2
f = data.'/tables/artificial.tsv'
set xlabel "packing fraction (container)"; set ylabel "k_eff eq. 2-14 / k_s"
set logscale y
set key right bottom  # k_eff rises with phi: the lower right is free
do for [a in "1000 10"] {
  set title "artificial media, alpha = ".a
  plot for [g in geoms] for [st in "disorder order"] f using (strcol('case') eq g.'_'.st.'_a'.a ? column('phi_container') : NaN):(column('k_eff_gradient') / ks) smooth unique w lp pt (st eq 'order' ? 7 : 6) t g.' '.st
}
unset multiplot
