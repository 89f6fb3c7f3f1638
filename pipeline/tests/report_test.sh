#!/usr/bin/env bash
# scripts/report.sh on synthetic tables whose claims are known: each verdict must come out as
# constructed, and flip when one number is changed.
set -euo pipefail
work=${1:?work dir}
rm -rf "$work"; mkdir -p "$work/paper/tables"
t=$work/paper/tables
hdr="case	label	vibration_s	load_Pa	grains	phi_container	mean_phi_V	mean_S6	ordered_fraction	mean_coordination	radius_factor	pressure_Pa	alpha_mean	chi_mean	k_eff_flux	k_eff_gradient	heat_balance	pair_contacts	excluded_grains	kzz_volume_mean	kzz_volume_mean_interior	mean_theta_z	pearson_S6_kzz	pearson_S6_theta_z	pearson_phiV_kzz	pearson_S6_Hflow	pearson_S6_kzz_lo	pearson_S6_kzz_hi	pearson_S6_theta_z_lo	pearson_S6_theta_z_hi	pearson_phiV_kzz_lo	pearson_phiV_kzz_hi	pearson_S6_Hflow_lo	pearson_S6_Hflow_hi"
# vibration: phi_V, S6, k_eff rise with the snapshot; r(S6,kzz) > 0 growing D30 -> D50 and with pressure,
# every coefficient with a 95 % interval of +-0.01 (phi_V: +-0.02); r(S6,H_flow) = 0.01 [-0.01, 0.03].
awk -v hdr="$hdr" 'BEGIN { OFS = "\t"; print hdr; split("D30_H75 D40_H60 D50_H25", G, " "); split("10 100 1000 10000 100000", P, " ")
  for (g = 1; g <= 3; g++) for (k = 1; k <= 5; k++) for (i = 1; i <= 5; i++) {
    p = P[i]; keff = 0.1 * (1 + 0.05 * k) * (i + 1); r = 0.1 * g + 0.01 * i
    print G[g], (k == 1 ? "compressed" : "vibrated_" k "s"), k - 1, "nan", 500, 0.55, 0.59 + 0.005 * k, 0.5 + k, 0, 4, 1, p, 9 + 9000 / p, 0.8,
          keff * 0.8, keff, 1e-15, 900, 0, 0.95 * keff, keff, 0.15 - 0.01 * k, r, -r, 0.6, 0.01,
          r - 0.01, r + 0.01, -r - 0.01, -r + 0.01, 0.58, 0.62, -0.01, 0.03 } }' > "$t/vibration.tsv"
awk -v hdr="$hdr" 'BEGIN { OFS = "\t"; print hdr; n = split("1 10 100 1000 10000 100000", P, " ")
  for (i = 1; i <= n; i++) print "alpha", "sc", "nan", "nan", 64, 0.5, "nan", "nan", "nan", "nan", 1, P[i], 9 + 9000 / P[i], 0.5, 0.1, 0.1, 1e-15, 0, 0, "nan", "nan", "nan", "nan", "nan", "nan", "nan", "nan", "nan", "nan", "nan", "nan", "nan", "nan", "nan" }' > "$t/alpha.tsv"
# artificial: logistic step in k(phi) at alpha = 1000, a gentle line at alpha = 10; order above disorder
awk -v hdr="$hdr" 'BEGIN { OFS = "\t"; print hdr; split("D30_H75 D40_H60 D50_H25", G, " ")
  for (g = 1; g <= 3; g++) for (s = 1; s <= 2; s++) for (j = 0; j <= 10; j++) for (a = 1; a <= 2; a++) {
    phi = 0.40 + 0.035 * j; st = (s == 1) ? "disorder" : "order"; boost = (s == 2) ? 1.1 : 1.0
    k = (a == 1) ? boost * (0.01 + 0.1 / (1 + exp(-(phi - 0.55) * 60))) : 0.3 + 0.3 * (phi - 0.4)
    print G[g] "_" st "_a" (a == 1 ? 1000 : 10), "x", "nan", "nan", 500, phi, "nan", "nan", "nan", "nan", 1, 1e5, (a == 1 ? 1000 : 10), 0.5,
          k, k, 1e-15, 0, 0, "nan", "nan", "nan", "nan", "nan", "nan" } }' > "$t/artificial.tsv"
awk -v hdr="$hdr" 'BEGIN { OFS = "\t"; print hdr
  split("100000 300000 1000000", L, " "); split("0.180 0.181 0.182", KG, " "); split("0.37 0.40 0.43", KS, " ")
  for (i = 1; i <= 3; i++) { print "glass_air", "l", "nan", L[i], 400, 0.55, 0.6, 1, 0, 4, 1, 101325, 46, 0.6, KG[i], KG[i], 1e-15, 0, 0, "nan", "nan", "nan", "nan", "nan", "nan"
                             print "steel_air", "l", "nan", L[i], 400, 0.55, 0.6, 1, 0, 4, 1, 101325, 630, 0.4, KS[i], KS[i], 1e-15, 0, 0, "nan", "nan", "nan", "nan", "nan", "nan" }
  split("1000 10000 100000", P, " "); split("0.2 0.5 0.7", KL, " ")
  for (i = 1; i <= 3; i++) print "li4sio4_helium", "compressed", "nan", 1e5, 500, 0.55, 0.6, 1, 0, 4, 1, P[i], 20, 0.7, KL[i], KL[i], 1e-15, 0, 0, "nan", "nan", "nan", "nan", "nan", "nan" }' > "$t/validation.tsv"
printf '# zs\ncase\tk_s\tk_g\tphi\tk_eff_zs\nglass_air\t1.2\t0.02568\t0.60\t0.178\n' > "$t/zehner_schlunder.tsv"

fail=0
expect() {  # pattern that must appear in the report
  if grep -qF -- "$1" "$work/report/REPORT.md"; then echo "ok   $1"; else echo "FAIL missing: $1"; fail=1; fi
}
scripts/report.sh "$work/paper" "$work/report" small > /dev/null
expect "Fig. 7a):** **yes** — α = 9.01e+03 at 1 Pa"
expect "k_eff rises with vibration at every pressure (sec. 4.2):** **yes**"
expect "Mean φ_V rises with vibration (Fig. 5):** first → last **yes**, monotonic in 3 of 3"
expect "(α ≈ 9; Fig. 10):** **yes** / **yes**; **stronger for D50 than D30:** **yes**; **(φ_V, k_zz) the highest:** **yes**"
expect "Lower α enhances the (S6, k_zz) correlation (Fig. 10):** **yes**"
expect "artificial media at α = 1000 (Fig. 11):** **yes**; **flattened at α = 10:** **yes**"
expect "ordered structure has the higher k_eff at the largest φ (Fig. 11):** **yes**"
expect "steel rises with load (sec. 3, Fig. 4):** **yes** / **yes** — k_eff (2-13) from the smallest to the largest load: glass +1.1 %, steel +16.2 %"
expect "Ordering decreases the anisotropy θ_z (sec. 4.3, conclusion):** **yes**"

expect "Lower α enhances the (S6, k_zz) correlation (Fig. 10):** **yes**"
expect "H_flow has no clear relation with the local structure (Fig. 8, conclusion):** **yes**"
# Effect sizes: k_eff = 0.1 (1 + 0.05 k) (i + 1): last (k = 5) vs first (k = 1) is +19.05 % at every pressure.
expect "D30_H75 (1 seed, no spread): 10 Pa +19.0 %, 100 Pa +19.0 %"
expect "D50_H25 r(S6,k_zz) = 0.350 [0.340, 0.360], r(S6,θ_z) = -0.350 [-0.360, -0.340], r(φ_V,k_zz) = 0.600 [0.580, 0.620]"
# Interval rules: D40's interval at 100 Pa reaching below 0 is no; D30's overlapping D50's is not stronger.
V=$t/vibration.tsv
col() { awk -F'\t' -v n="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) print i }' "$V"; }
setcell() {  # case label pressure column value
  awk -F'\t' -v c="$1" -v l="$2" -v p="$3" -v k="$(col "$4")" -v x="$5" 'BEGIN { OFS = "\t" }
    NR > 1 && $1 == c && $2 == l && $12 == p { $k = x } { print }' "$V" > "$V.tmp" && mv "$V.tmp" "$V"
}
cp "$V" "$work/vibration.orig"
setcell D40_H60 vibrated_5s 100 pearson_S6_kzz_lo -0.01
setcell D30_H75 vibrated_5s 100000 pearson_S6_kzz_hi 0.36
scripts/report.sh "$work/paper" "$work/report" small > /dev/null
expect "at 100 Pa (α ≈ 99; Fig. 9, α = 100):** **no** / **yes**"
expect "at 100000 Pa (α ≈ 9; Fig. 10):** **yes** / **yes**; **stronger for D50 than D30:** **no**"
# A NaN is "not computed", never yes (the awk verdicts before claims.py counted both as yes).
cp "$work/vibration.orig" "$V"
setcell D30_H75 vibrated_5s 100000 pearson_S6_kzz nan
setcell D30_H75 vibrated_5s 100000 pearson_S6_kzz_lo nan
setcell D30_H75 vibrated_5s 100000 pearson_S6_kzz_hi nan
setcell D50_H25 vibrated_5s 100000 pearson_S6_Hflow nan
setcell D50_H25 vibrated_5s 100000 pearson_S6_Hflow_lo nan
setcell D50_H25 vibrated_5s 100000 pearson_S6_Hflow_hi nan
scripts/report.sh "$work/paper" "$work/report" small > /dev/null
expect "at 100000 Pa (α ≈ 9; Fig. 10):** **not computed** / **yes**; **stronger for D50 than D30:** **not computed**"
expect "H_flow has no clear relation with the local structure (Fig. 8, conclusion):** **not computed**"
expect "D30_H75 r(S6,k_zz) = n/a"
# Several seeds: GEOM_seedN cases; the k_eff change gets mean ± sd over seeds.
cp "$work/vibration.orig" "$V"
awk -F'\t' 'BEGIN { OFS = "\t" } NR == 1 { print; next } { c = $1; $1 = c "_seed1"; print
  $1 = c "_seed2"; if ($2 == "vibrated_5s") $16 = $16 * 1.1; print }' "$V" > "$V.tmp" && mv "$V.tmp" "$V"
scripts/report.sh "$work/paper" "$work/report" small > /dev/null
# seed 1: +19.05 %, seed 2: 1.25 * 1.1 / 1.05 - 1 = +30.95 %: mean 25.0, sd 8.4
expect "D30_H75 (2 seeds, mean ± sd): 10 Pa +25.0 % ± 8.4"
expect "k_eff rises with vibration at every pressure (sec. 4.2):** **yes**"
cp "$work/vibration.orig" "$V"
# chi section from a fit table: chi = 1.2 alpha^-0.2 exactly under one rule
printf 'rule\tmax_sensitivity\ta\ta_err\tb\tb_err\talpha\tchi_mean\tchi_contact_mean\tkept_contact\tchi_gap_mean\tkept_gap\tfit\tresidual\n' > "$work/chi.fit.tsv"
printf 'conditioned\t10\t1.2\t0.01\t-0.2\t0.001\t10\t0.757\t0.757\t5\t0.757\t6\t0.757\t-0.03\n' >> "$work/chi.fit.tsv"
scripts/report.sh "$work/paper" "$work/report" small "$work/chi.fit.tsv" > /dev/null
# 1.2 * 10^-0.2 = 0.757 (-10.6 % vs 0.847, +6.6 % vs 0.71); 1.2 * 120^-0.2 = 0.461 (-12.8 %, -7.9 %)
expect "| conditioned | 1.200 ± 0.010 | -0.200 ± 0.001 | 0.757 | -10.6 % | +6.6 % | 0.461 | -12.8 % | -7.9 % | 0.030 |"
if scripts/report.sh "$work/paper" "$work/report" small "$work/none.tsv" 2> /dev/null; then echo "FAIL: missing chi fit accepted"; fail=1; else echo "ok   missing chi fit refused"; fi

# The two-model section (make paper-models) comes in one heading level down, when its table exists.
printf '# D40 with both network models: marker\n\n## The verdict lines in full\n' > "$t/models_d40.md"
scripts/report.sh "$work/paper" "$work/report" small > /dev/null
expect "## D40 with both network models: marker"
expect "### The verdict lines in full"
rm "$t/models_d40.md"
scripts/report.sh "$work/paper" "$work/report" small > /dev/null
if grep -q "both network models" "$work/report/REPORT.md"; then echo "FAIL: two-model section without its table"; fail=1; else echo "ok   no two-model section without its table"; fi

# Flip single numbers: D30's last snapshot at 10 Pa below its first; alpha at 1e5 Pa = 40.
awk -F'\t' 'BEGIN { OFS = "\t" } $1 == "D30_H75" && $2 == "vibrated_5s" && $12 == 10 { $16 = 0.01 } { print }' "$t/vibration.tsv" > "$t/v.tmp" && mv "$t/v.tmp" "$t/vibration.tsv"
awk -F'\t' 'BEGIN { OFS = "\t" } $12 == 100000 { $13 = 40 } { print }' "$t/alpha.tsv" > "$t/a.tmp" && mv "$t/a.tmp" "$t/alpha.tsv"
scripts/report.sh "$work/paper" "$work/report" small > /dev/null
expect "k_eff rises with vibration at every pressure (sec. 4.2):** **no**"
expect "Fig. 7a):** **no**"
# A missing table is a clear error.
cp "$work/report/REPORT.md" "$work/REPORT.flipped.md"; rm "$t/alpha.tsv"
if scripts/report.sh "$work/paper" "$work/report" small 2> "$work/err.txt"; then echo "FAIL: report without alpha.tsv succeeded"; fail=1
else grep -q "alpha.tsv missing" "$work/err.txt" && echo "ok   missing table named" || { echo "FAIL: error does not name alpha.tsv"; fail=1; }; fi
exit $fail
