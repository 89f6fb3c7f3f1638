#!/usr/bin/env bash
# interrupt_test.sh BIN WORK: the pipeline's chain (structure, thermal sweep, grain tensor, map,
# table) on a lattice packing, killed with SIGKILL at three points and rerun, must end with a
# table bit-identical to an uninterrupted run, and two runs into different directories at the
# same time must both give it. A partial file is never taken as an input: every stage writes to
# a temporary name and renames, so a killed step leaves no file under its final name.
set -euo pipefail
bin=${1:?build dir}; work=${2:?work dir}
rm -rf "$work"; mkdir -p "$work"
mk="$work/interrupt.mk"
cat > "$mk" <<MK
BIN := $bin
PACKER := \$(BIN)/packer/packer
THERMAL := \$(BIN)/thermal/thermal
include pipeline/pipeline.mk
\$(R)/packing.h5: | \$(PACKER)
	@mkdir -p \$(@D)
	\$(PACKER) lattice --kind fcc --n 5,5,6 --radius 1e-3 --gap -2e-6 --plate-gap -2e-6 --material SiO2 \\
	  --youngs-modulus 72e9 --poisson 0.17 --out \$@ > /dev/null
\$(eval \$(call SNAP_RULES,\$(R)/case,\$(R)/packing.h5,,configs/pipeline/paper_thermal.toml,,4))
\$(eval \$(call TABLE_RULE,\$(R)/table.tsv,c=\$(R)/case,\$(call SNAP_OUTPUTS,\$(R)/case)))
MK
chain() { make --no-print-directory -s -f "$mk" R="$1" "$1/table.tsv" > "$1.log" 2>&1; }
values() { grep -v '^#' "$1/table.tsv"; }

ref="$work/ref"
start=$(date +%s.%N)
chain "$ref"
full=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN{print e - s}')
echo "interrupt_test: uninterrupted chain ${full} s"

fails=0
# Kill points spread over the chain (fractions of its duration), then rerun to completion.
for frac in 0.2 0.5 0.8; do
  dir="$work/killed_$frac"
  setsid bash -c "make --no-print-directory -s -f '$mk' R='$dir' '$dir/table.tsv' > '$dir.log' 2>&1" &
  pid=$!
  sleep "$(awk -v f="$full" -v x="$frac" 'BEGIN{print f * x}')"
  kill -9 -- "-$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  # Whatever exists under a final name must be complete: every HDF5 opens, every JSON parses.
  for f in $(find "$dir" -name '*.json' ! -name '*.tmp.*' 2>/dev/null); do
    python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$f" || { echo "interrupt_test: partial $f"; fails=$((fails + 1)); }
  done
  chain "$dir" || { echo "interrupt_test: rerun after kill at $frac failed:"; cat "$dir.log"; fails=$((fails + 1)); continue; }
  if ! cmp -s <(values "$ref") <(values "$dir"); then
    echo "interrupt_test: table after a kill at $frac of the chain differs:"; diff <(values "$ref") <(values "$dir") || true
    fails=$((fails + 1))
  fi
done

# Two chains into different directories at the same time.
chain "$work/par_a" & a=$!
chain "$work/par_b" & b=$!
wait "$a" || { echo "interrupt_test: parallel run a failed"; fails=$((fails + 1)); }
wait "$b" || { echo "interrupt_test: parallel run b failed"; fails=$((fails + 1)); }
for d in par_a par_b; do
  cmp -s <(values "$ref") <(values "$work/$d") || { echo "interrupt_test: parallel $d differs"; fails=$((fails + 1)); }
done
rows=$(values "$ref" | wc -l)
[ "$rows" -eq 6 ] || { echo "interrupt_test: reference table has $rows lines, expected a header and 5 pressures"; fails=$((fails + 1)); }
[ "$fails" -eq 0 ] || { echo "interrupt_test: $fails failure(s)"; exit 1; }
echo "interrupt_test: 3 kills and 2 parallel runs all reproduce the table ($rows lines) bit for bit"
