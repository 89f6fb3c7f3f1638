#!/usr/bin/env bash
# ordering_study.sh OUTDIR [VARIANT ...]: what drives ordering in our DEM (issue 12). Each
# variant packs a cheap bed (1000 glass grains of 2.3 mm in a 10 x 10 d box, 1 MPa) with
# `packer run`, vibrated for 0.5, 1, 2, 4 and 8 s (a snapshot compressed to 1 MPa after each);
# the packer measures every snapshot with the structure stage's analysis (interior grains: mean
# S6, fractions with S6 >= 8 and >= 10, mean phi_V). Writes OUTDIR/ordering.tsv (one row per
# snapshot) and OUTDIR/ordering.png.
# A variant is base or parameters joined by '+': gammaX (Gamma = A w^2 / g, default 2), fX
# (Hz, 50), muX (friction, 0.3), eX (restitution, 0.9), EX (soft modulus in Pa, 5e6); '@T' ends
# the vibration at T s instead of 8 (e.g. E5e7@4, gamma4+f25). Default list: base gamma3 gamma4
# mu0.1 e0.6 f25 E5e7@4.
# DEM runs go one at a time under `nice -n 10`, 1 rank. A variant whose config is unchanged keeps
# its packing (delete OUTDIR/VARIANT to redo one).
set -euo pipefail
out=${1:?output dir}; shift
BIN=${BIN:-build}
PACKER=$BIN/packer/packer
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
variants=("$@")
[ ${#variants[@]} -gt 0 ] || variants=(base gamma3 gamma4 mu0.1 e0.6 f25 E5e7@4)

# Parameters of a variant: gamma frequency/Hz friction restitution soft-modulus/Pa longest-vibration/s.
params() {
  local g=2 f=50 mu=0.3 e=0.9 E=5e6 T=8 spec=$1 p
  if [[ $spec == *@* ]]; then T=${spec##*@}; spec=${spec%@*}; fi
  local -a parts
  IFS=+ read -ra parts <<< "$spec"
  for p in "${parts[@]}"; do
    case $p in
      base) ;;
      gamma*) g=${p#gamma} ;;
      f*) f=${p#f} ;;
      mu*) mu=${p#mu} ;;
      e*) e=${p#e} ;;
      E*) E=${p#E} ;;
      *) echo "ordering_study.sh: unknown variant part '$p' of '$1' (fix: base or gammaX fX muX eX EX joined by +, optional @T)" >&2
         exit 2 ;;
    esac
  done
  echo "$g $f $mu $e $E $T"
}
# 0.5 s doubled up to T: [0.5, 1, 2, 4, 8] for T = 8.
durations() { awk -v T="$1" 'BEGIN { s = "[0.5"; for (t = 1; t <= T * 1.000001; t *= 2) s = s ", " t; print s "]" }'; }

mkdir -p "$out"
root=$(pwd)
for v in "${variants[@]}"; do
  read -r g f mu e E T < <(params "$v")
  d=$out/$v; mkdir -p "$d"
  # Friction and restitution are per material (one atom type: grain-grain and grain-wall alike,
  # in every stage), so a variant gets its own materials file.
  awk -v mu="$mu" -v e="$e" '/^\[glass\]/{f=1} /^\[/&&!/^\[glass\]/{f=0}
    f&&$1=="friction"{$0="friction = " mu} f&&$1=="restitution"{$0="restitution = " e} {print}' \
    configs/materials.toml > "$d/materials.toml"
  cat > "$d/config.toml.new" <<TOML
# ordering study variant $v (scripts/ordering_study.sh)
[run]
seed = 7
materials = "materials.toml"
material = "glass"
[container]
kind = "box"
size_x = 0.023
size_y = 0.023
height = 0.045
[grains]
count = 1000
radius = 0.00115
[dem]
soft_youngs_modulus = $E
stiff_youngs_modulus = "real"
timestep_safety = 0.2
[settle]
ke_ratio = 1e-6
max_time = 2.0
[compress]
target_pressure = 1e6
tolerance = 0.01
[vibrate]
frequency = $f
gamma = $g
durations = $(durations "$T")
TOML
  # An unchanged config keeps its packing (delete OUTDIR/VARIANT to redo one).
  if cmp -s "$d/config.toml.new" "$d/config.toml"; then rm "$d/config.toml.new"; else mv "$d/config.toml.new" "$d/config.toml"; fi
  if [ ! -f "$d/packing.h5" ] || [ "$d/config.toml" -nt "$d/packing.h5" ]; then
    echo "ordering_study: $v (gamma $g, $f Hz, friction $mu, restitution $e, E_soft $E Pa)"
    nice -n 10 "$PACKER" run "$d/config.toml" --out "$d/packing.h5" > "$d/packer.log" 2>&1 \
      || { tail -n 20 "$d/packer.log"; exit 1; }
    grep '^\[order' "$d/packer.log" || true
  fi
done

tsv=$out/ordering.tsv; tmp=$tsv.tmp.$$
# One row per compressed snapshot from the packer's sidecar X.run.json: its S6 and phi_V are
# the structure stage's analysis (interior grains), computed by the packer itself.
printf 'variant\tgamma\tfrequency_Hz\tfriction\trestitution\tsoft_modulus_Pa\tlabel\tvibration_s\tmean_S6\tfraction_S6_ge_8\tfraction_S6_ge_10\tmean_phi_V\tinterior_grains\tpacker_wall_s\n' > "$tmp"
for v in "${variants[@]}"; do
  read -r g f mu e E T < <(params "$v")
  python3 - "$out/$v/packing.run.json" "$v" "$g" "$f" "$mu" "$e" "$E" >> "$tmp" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
for s in r["snapshots"]:
    lab = s["label"]
    if lab == "settled":
        continue  # soft, unloaded: not comparable with the compressed snapshots
    t = float(lab[len("vibrated_"):-1]) if lab.startswith("vibrated_") else 0.0
    cells = sys.argv[2:8] + [lab, t, s["mean_S6"], s["fraction_S6_ge_8"], s["ordered_fraction"], s["mean_phi_V"],
                             s["interior_grains"], round(r["wall_seconds"], 1)]
    print("\t".join("nan" if c is None else str(c) for c in cells))
PY
done
mv "$tmp" "$tsv"
echo "wrote $tsv"
if command -v gnuplot > /dev/null; then
  scripts/plot.sh scripts/ordering_study.gp "$out/ordering.png" "$tsv"
fi
