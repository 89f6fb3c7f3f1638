#!/usr/bin/env bash
# report.sh PAPER_DIR REPORT_DIR SCALE [CHI_FIT_TSV]: writes REPORT_DIR/REPORT.md from the study tables: the
# tables, the figures, and one line per claim of the paper's sections 4.2-4.3, the conclusion
# and the issue's list, saying whether our numbers reproduce it. Every number is computed here
# from runs/.../tables/*.tsv; nothing is typed in.
set -euo pipefail
paper=${1:?paper dir}; outdir=${2:?report dir}; scale=${3:?scale}; chi_fit=${4:-}
t=$paper/tables
[ -z "$chi_fit" ] || [ -f "$chi_fit" ] || { echo "report.sh: $chi_fit missing (make chi)" >&2; exit 2; }
for f in vibration alpha artificial validation zehner_schlunder; do
  [ -f "$t/$f.tsv" ] || { echo "report.sh: $t/$f.tsv missing (make paper PAPER_SCALE=$scale)" >&2; exit 2; }
done
mkdir -p "$outdir"
tmp="$outdir/REPORT.md.tmp.$$"
trap 'rm -f "$tmp" "$tmp.vtable" "$tmp.vclaims" "$tmp.chi"' EXIT
rel=$(realpath --relative-to="$outdir" "$paper")

# awk prelude: read a pipeline TSV into arrays by column name.
read_tsv='
function load(file, pre,   line, n, i, f, row) {
  row = 0
  while ((getline line < file) > 0) {
    if (line ~ /^#/) continue
    n = split(line, f, "\t")
    if (!hdr[pre]) { for (i = 1; i <= n; i++) col[pre, f[i]] = i; hdr[pre] = 1; continue }
    row++
    for (i = 1; i <= n; i++) cell[pre, row, i] = f[i]
  }
  nrows[pre] = row
}
function v(pre, r, name) { if (!((pre, name) in col)) { print "report.sh: no column " name > "/dev/stderr"; exit 2 } return cell[pre, r, col[pre, name]] }
function pct(a, b) { return (b - a) / a * 100 }
function yn(c) { return c ? "**yes**" : "**no**" }
'

{
echo "# granular-keff: reproduction report ($scale scale)"
echo
echo "Generated $(date -u +%Y-%m-%dT%H:%M:%SZ) by \`make report PAPER_SCALE=$scale\` at git $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (dirty tree)')."
echo "Inputs: \`$t/*.tsv\` (each with a \`.prov\` file: command, revision, sha256 of inputs); every"
echo "HDF5 output under \`$paper\` carries the stage provenance (config text, git revision, tool versions)."
if [ "$scale" = small ]; then
  echo
  echo "> **Scale: small.** 500 SiO2 grains per geometry (containers scaled by 0.464, same aspect"
  echo "> ratios and protocol), not the paper's 5000. Trends in small beds are dominated by wall"
  echo "> layers; a \"no\" below may be a size effect. Run \`make report\` (full) for the real test."
fi
echo
# Statistics and verdicts of the vibration study: scripts/claims.py (tested, intervals, NaN = not computed).
/usr/bin/python3 "$(dirname "$0")/claims.py" "$t/vibration.tsv" "$tmp.vtable" "$tmp.vclaims" || exit 2
awk -F'\t' -v vtable="$tmp.vtable" -v vclaims="$tmp.vclaims" "$read_tsv"'
BEGIN {
  load(ARGV[1], "V"); load(ARGV[2], "A"); load(ARGV[3], "R"); load(ARGV[4], "L"); ARGV[1] = ""; ARGV[2] = ""; ARGV[3] = ""; ARGV[4] = ""
  ng = split("D30_H75 D40_H60 D50_H25", G, " ")
  np = split("10 100 1000 10000 100000", P, " ")

  while ((getline line < vtable) > 0) print line
  print "\n## Claims\n"
  # alpha(P)
  for (r = 1; r <= nrows["A"]; r++) { ap[v("A", r, "pressure_Pa") + 0] = v("A", r, "alpha_mean") + 0 }
  ok = (ap[1] > 3e3 && ap[1] < 3e4 && ap[100000] > 5 && ap[100000] < 20)
  printf "- **α(P) from about 10⁴ at 1 Pa to about 10 at 10⁵ Pa (Fig. 7a):** %s — α = %.3g at 1 Pa, %.3g at 10 Pa, %.3g at 10⁵ Pa (2.3 mm SiO2, SC lattice unit mean; criterion 3·10³–3·10⁴ and 5–20).\n", yn(ok), ap[1], ap[10], ap[100000]
  # the claims of the vibration study, with intervals (scripts/claims.py)
  while ((getline line < vclaims) > 0) print line

  # artificial media
  for (r = 1; r <= nrows["R"]; r++) { c = v("R", r, "case"); na[c]++; ax[c, na[c]] = v("R", r, "phi_container") + 0; ay[c, na[c]] = v("R", r, "k_eff_gradient") + 0 }
  sshape = 1; flat = 1; line = ""
  for (g = 1; g <= ng; g++) for (st = 1; st <= 2; st++) {
    s = (st == 1) ? "disorder" : "order"
    for (q = 1; q <= 2; q++) {
      a = (q == 1) ? 1000 : 10; c = G[g] "_" s "_a" a; n = na[c]
      if (n < 4) continue
      # steepest d ln k / d phi inside vs at both ends
      best = 0; bi = 0
      for (i = 1; i < n; i++) { sl[i] = (log(ay[c, i+1]) - log(ay[c, i])) / (ax[c, i+1] - ax[c, i]); if (sl[i] > best) { best = sl[i]; bi = i } }
      ends = (sl[1] > sl[n-1]) ? sl[1] : sl[n-1]
      isS = (bi > 1 && bi < n - 1 && best > 2 * ends)
      ratio[q] = ay[c, n] / ay[c, 1]
      if (q == 1) sshape = sshape && isS
      line = line sprintf("%s: k(φ=%.3f)/k(φ=%.3f) = %.3g, steepest step at φ = %.3f (%s); ", c, ax[c, n], ax[c, 1], ratio[q], (ax[c, bi] + ax[c, bi+1]) / 2, isS ? "S" : "not S")
    }
    if (ratio[2] >= ratio[1]) flat = 0
  }
  printf "- **S-shaped k_eff(φ) of the artificial media at α = 1000 (Fig. 11):** %s; **flattened at α = 10:** %s — %s(S: the steepest step of ln k_eff lies inside the φ range and is > 2× the slope at the ends).\n", yn(sshape), yn(flat), line
  # ordered vs disordered at high phi, alpha = 1000
  hi = 1; line = ""
  for (g = 1; g <= ng; g++) { co = G[g] "_order_a1000"; cd = G[g] "_disorder_a1000"; if (!(ay[co, na[co]] > ay[cd, na[cd]])) hi = 0
    line = line sprintf("%s %.4g vs %.4g; ", G[g], ay[co, na[co]], ay[cd, na[cd]]) }
  printf "- **At α = 1000 the ordered structure has the higher k_eff at the largest φ (Fig. 11):** %s — k_eff ordered vs disordered at the largest radius factor: %s\n", yn(hi), line

  # validation
  for (r = 1; r <= nrows["L"]; r++) { c = v("L", r, "case"); nl[c]++; lx[c, nl[c]] = v("L", r, "load_Pa") + 0; lp[c, nl[c]] = v("L", r, "pressure_Pa") + 0; ly[c, nl[c]] = v("L", r, "k_eff_flux") + 0; lphi[c, nl[c]] = v("L", r, "mean_phi_V") + 0 }
  for (q = 1; q <= 2; q++) {
    c = (q == 1) ? "glass_air" : "steel_air"; lo = 1e9; hi = 0; kl = 0; kh = 0; xl = 1e99; xh = 0
    for (i = 1; i <= nl[c]; i++) { if (ly[c, i] < lo) lo = ly[c, i]; if (ly[c, i] > hi) hi = ly[c, i]; if (lx[c, i] < xl) { xl = lx[c, i]; kl = ly[c, i] } if (lx[c, i] > xh) { xh = lx[c, i]; kh = ly[c, i] } }
    rng[c] = pct(kl, kh); vlo[c] = lo; vhi[c] = hi
  }
  printf "- **Glass is insensitive to load, steel rises with load (sec. 3, Fig. 4):** %s / %s — k_eff (2-13) from the smallest to the largest load: glass %+.1f %%, steel %+.1f %%.\n", yn(rng["glass_air"] < rng["steel_air"] && rng["glass_air"] < 15), yn(rng["steel_air"] > 0), rng["glass_air"], rng["steel_air"]
  while ((getline line < ARGV[5]) > 0) { if (line ~ /^#/ || line ~ /^case/) continue; split(line, f, "\t"); if (!(f[1] in blo) || f[4] < blo[f[1]]) blo[f[1]] = f[4]; if (!(f[1] in bhi) || f[5] > bhi[f[1]]) bhi[f[1]] = f[5] }
  ARGV[5] = ""
  printf "- **Glass and steel in the measured range:** glass %s, steel %s — ours glass %.3f–%.3f, steel %.3f–%.3f W/mK against the bands %.2f–%.2f and %.2f–%.2f of data/validation/measured.tsv, **which are unverified** (see that file): no verified measured data, so this claim is not tested.\n", yn(vlo["glass_air"] >= blo["glass_air"] && vhi["glass_air"] <= bhi["glass_air"]), yn(vlo["steel_air"] >= blo["steel_air"] && vhi["steel_air"] <= bhi["steel_air"]), vlo["glass_air"], vhi["glass_air"], vlo["steel_air"], vhi["steel_air"], blo["glass_air"], bhi["glass_air"], blo["steel_air"], bhi["steel_air"]
  c = "li4sio4_helium"; line = ""; mono = 1
  for (i = 1; i <= nl[c]; i++) { line = line sprintf("%g Pa %.3f; ", lp[c, i], ly[c, i]); if (i > 1 && ly[c, i] < ly[c, i-1]) mono = 0 }
  printf "- **Li4SiO4 in helium matches the measurements including the pressure dependence (sec. 3):** pressure dependence %s (k_eff rises with pressure: %s); level against the unverified band %.2f–%.2f W/mK: not tested.\n", yn(mono), line, blo[c], bhi[c]
}' "$t/vibration.tsv" "$t/alpha.tsv" "$t/artificial.tsv" "$t/validation.tsv" data/validation/measured.tsv
echo
echo "### Zehner–Schlünder (second reference)"
echo
echo "| case | φ | k_eff ZS / (W/mK) |"
echo "|---|---|---|"
awk -F'\t' '!/^#/ && $1 != "case" && ($4 == 0.60 || $4 == 0.64) {printf "| %s | %s | %.4f |\n", $1, $4, $5}' "$t/zehner_schlunder.tsv"
if [ -f "$t/chi_d40.tsv" ]; then
  echo
  /usr/bin/python3 "$(dirname "$0")/chi_compare.py" "$t/chi_d40.tsv" "$tmp.chi" || exit 2
  cat "$tmp.chi"
fi
if [ -f "$t/models_d40.md" ]; then
  # the D40 study again with partitioned-bob (make paper-models), one heading level down
  echo
  sed -e 's/^#/##/' "$t/models_d40.md"
fi
if [ -n "$chi_fit" ]; then
echo
echo "## χ(α) from FEM contact units (sec. 2.2, Fig. 3)"
echo
echo "From \`$chi_fit\` (\`make chi\`: \`thermal chi-table\` over the paper's grid). χ = a α^b fitted to the"
echo "per-α means (α ≤ 1000) under each rule for which units are kept; the paper's eq. 2-5 is"
echo "χ = 1.3121 α^-0.19 (0.847 at α = 10, 0.528 at α = 120), the literature uses 0.71 and 0.5."
echo
echo "| rule | a | b | χ(10) | vs paper | vs 0.71 | χ(120) | vs paper | vs 0.5 | max \|residual\| (ln χ) |"
echo "|---|---|---|---|---|---|---|---|---|---|"
awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { r = $c["rule"]; if (!(r in a)) { order[++n] = r; a[r] = $c["a"]; ae[r] = $c["a_err"]; b[r] = $c["b"]; be[r] = $c["b_err"] }
    x = $c["residual"]; if (x < 0) x = -x; if (x > res[r]) res[r] = x }
  END { for (k = 1; k <= n; k++) { r = order[k]; c10 = a[r] * 10 ^ b[r]; c120 = a[r] * 120 ^ b[r]
          printf "| %s | %.3f ± %.3f | %.3f ± %.3f | %.3f | %+.1f %% | %+.1f %% | %.3f | %+.1f %% | %+.1f %% | %.3f |\n", r, a[r], ae[r], b[r], be[r],
                 c10, (c10 / 0.847 - 1) * 100, (c10 / 0.71 - 1) * 100, c120, (c120 / 0.528 - 1) * 100, (c120 / 0.5 - 1) * 100, res[r] } }' "$chi_fit"
echo
echo "Rule \"conditioned\" (ours) leaves out units where |1 − H_FEM/H_BOB| < 5 %: there eq. 2-4 amplifies"
echo "the 0.1 % mesh tolerance of H_FEM more than tenfold. \"paper\" keeps every positive χ, as the"
echo "paper's text says; the difference between the two rows is those wide-gap units alone."
fi
echo
echo "## Figures"
echo
shopt -s nullglob
for f in "$paper"/figures/*.png; do
  n=$(basename "$f" .png)
  echo "![$n]($rel/figures/$n.png)"
  echo
done
if [ -n "$chi_fit" ] && [ -f "$(dirname "$chi_fit")/fig3_fem_units.png" ]; then
  echo "![fig3_fem_units]($(realpath --relative-to="$outdir" "$(dirname "$chi_fit")")/fig3_fem_units.png)"
  echo
fi
} > "$tmp"
mv "$tmp" "$outdir/REPORT.md"
rm -f "$tmp.vtable" "$tmp.vclaims" "$tmp.chi"
trap - EXIT
echo "wrote $outdir/REPORT.md"
