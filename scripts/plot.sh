#!/usr/bin/env bash
# plot.sh SCRIPT.gp OUT.png DATA: runs gnuplot with `out` and `data` set, writes the PNG
# atomically and its provenance (OUT.png.prov).
set -euo pipefail
gp=${1:?gnuplot script}; out=${2:?output png}; data=${3:?data file or directory}
command -v gnuplot > /dev/null || { echo "plot.sh: gnuplot not found (make deps installs gnuplot-nox)" >&2; exit 2; }
mkdir -p "$(dirname "$out")"
tmp="$out.tmp.$$.png"
trap 'rm -f "$tmp"' EXIT
# k_s of SiO2 (the paper's medium) from the materials database, for the k/k_s axes.
ks=$(awk '/^\[SiO2\]/{f=1;next} /^\[/{f=0} f&&$1=="k_s"{print $3}' configs/materials.toml)
# PLOT_RUN (optional): what was run, printed at the foot of every figure (common.gp).
run=${PLOT_RUN:-}
# PLOT_VARS (optional): more gnuplot definitions from the Makefile, e.g. "d40='...'; snaps='1 2 3'".
vars=${PLOT_VARS:-}
gnuplot -e "out='$tmp'; data='$data'; scriptdir='$(dirname "$0")'; ks=$ks; run='${run//\'/}'; $vars" "$gp"
[ -s "$tmp" ] || { echo "plot.sh: gnuplot wrote nothing for $out" >&2; exit 1; }
mv "$tmp" "$out"
inputs=("$gp")
if [ -d "$data" ]; then mapfile -t more < <(find "$data/tables" -name '*.tsv' 2>/dev/null | sort); inputs+=("${more[@]}"); else inputs+=("$data"); fi
"$(dirname "$0")/provenance.sh" "$out" "${inputs[@]}"
echo "wrote $out"
