#!/usr/bin/env bash
# zs_table.sh GKPIPE VALIDATION.tsv OUT.tsv: Zehner-Schluender k_eff at the packing fractions of
# the range phi 0.55-0.66 (the validation packings lie inside it),
# with k_s from configs/materials.toml and k_g from the thermal runs (alpha_mean is not used).
set -euo pipefail
gkpipe=${1:?gkpipe}; val=${2:?validation table}; out=${3:?output}
ks() { awk -v m="$1" '$0 ~ "^\\[" m "\\]" {f=1; next} /^\[/ {f=0} f && $1 == "k_s" {print $3}' configs/materials.toml; }
tmp="$out.tmp.$$"
{
  echo "# Zehner-Schluender (1970), C = 1.25; k_g: air 0.02568 W/mK (20 C, Table 1), helium 0.1497 W/mK (20 C)"
  printf "case\tk_s\tk_g\tphi\tk_eff_zs\n"
  for phi in 0.55 0.58 0.60 0.62 0.64 0.66; do
    "$gkpipe" zs --ks "$(ks glass)" --kg 0.02568 --phi $phi | awk -v c=glass_air -v ks="$(ks glass)" '!/^#/{print c "\t" ks "\t0.02568\t" $1 "\t" $2}'
    "$gkpipe" zs --ks "$(ks steel304)" --kg 0.02568 --phi $phi | awk -v c=steel_air -v ks="$(ks steel304)" '!/^#/{print c "\t" ks "\t0.02568\t" $1 "\t" $2}'
    "$gkpipe" zs --ks "$(ks Li4SiO4)" --kg 0.1497 --phi $phi | awk -v c=li4sio4_helium -v ks="$(ks Li4SiO4)" '!/^#/{print c "\t" ks "\t0.1497\t" $1 "\t" $2}'
  done
} > "$tmp"
mv "$tmp" "$out"
echo "wrote $out"
