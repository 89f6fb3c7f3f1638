#!/usr/bin/env bash
# dry_run_test.sh BIN WORK: `make -n GOAL` (a dry run) runs nothing and writes nothing, for every
# public workflow goal (issue 21: `make -n paper` started the full-scale DEM, because GNU make
# remakes an included makefile, the old per-packing snapshots.mk, even under -n).
# Run from the repository root. The stage binaries are fakes (PACKER=..., THERMAL=..., on the
# command line, which overrides the Makefile's :=) that record being called and fail, and the
# tools a recipe could reach through PATH (mpirun, liggghts, cmake, apt-get, gnuplot) are fakes
# too, so a failing test stays fast and never starts a DEM or a build. RUNS and BUILD point into
# WORK. Checks per goal: make exits 0; no fake was called; nothing appeared under WORK's RUNS
# and BUILD, nor anywhere in the source tree (BIN, .git and __pycache__ left out); make's output
# holds the commands it would run (the packer's, for the goals that start with a DEM) and no
# sign that one ran (only the `echo` of a recursive make line is executed under -n).
set -euo pipefail
bin=${1:?build dir}; work=${2:?work dir}
src=$(pwd)
[ -f "$src/pipeline/pipeline.mk" ] || { echo "dry_run_test.sh: run from the repository root" >&2; exit 2; }
rm -rf "$work"; mkdir -p "$work/fake" "$work/runs" "$work/build"
called="$work/called"
for t in packer thermal structure gkpipe gnuplot mpirun mpiexec liggghts lmp cmake apt-get sudo; do
  printf '#!/bin/sh\necho "%s $*" >> "%s"\nexit 1\n' "$t" "$called" > "$work/fake/$t"
  chmod +x "$work/fake/$t"
done
bin_abs=$(cd "$bin" && pwd)
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# goal, extra make arguments, a command the dry run must print ("" = none required)
check() {
  local goal=$1 extra=$2 want=$3 out="$work/$1${2:+_${2//[^a-zA-Z0-9]/_}}.out"
  local marker="$work/marker" before=$fails
  rm -rf "$work/runs" "$work/build" "$called"; mkdir -p "$work/runs" "$work/build"  # each goal on its own
  touch "$marker"; sleep 1  # mtimes of anything written from here on are newer
  local rc=0
  # shellcheck disable=SC2086
  env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL PATH="$work/fake:$PATH" \
    make --no-print-directory -n "$goal" $extra BUILD="$work/build" RUNS="$work/runs" \
    PACKER="$work/fake/packer" THERMAL="$work/fake/thermal" STRUCTURE="$work/fake/structure" \
    GKPIPE="$work/fake/gkpipe" GNUPLOT="$work/fake/gnuplot" > "$out" 2>&1 || rc=$?
  local label="make -n $goal${extra:+ $extra}"
  [ "$rc" = 0 ] || fail "$label exited $rc: $(tail -n 3 "$out")"
  if [ -f "$called" ]; then fail "$label called: $(cat "$called")"; rm -f "$called"; fi
  local written
  written=$(find "$work/runs" "$work/build" -mindepth 1 | head -n 5)
  [ -z "$written" ] || fail "$label wrote under WORK: $written"
  written=$(find "$src" \( -path "$bin_abs" -o -path "$src/.git" -o -name __pycache__ \) -prune -o -newer "$marker" -print | head -n 5)
  [ -z "$written" ] || fail "$label wrote in the source tree: $written"
  [ -z "$want" ] || grep -qF -- "$want" "$out" || fail "$label does not list '$want'"
  # Executed recipes would show their output: the deps check's verdict, the packer rule's own
  # echo (listed, under -n, as `echo "packer run ..."`).
  if grep -q '^deps: \|^packer run \|^installing:' "$out"; then fail "$label ran a recipe: $(grep -m1 '^deps: \|^packer run \|^installing:' "$out")"; fi
  [ "$fails" -gt "$before" ] || echo "$label: $(wc -l < "$out") lines, nothing run or written"
}

check paper "" "$work/fake/packer run configs/packer/D40_H60.toml --seed 1 --out $work/runs/paper/D40_H60_seed1/packing.h5"
check paper PAPER_SCALE=small "$work/fake/packer run configs/pipeline/small/D40_H60.toml --seed 1"
check paper-periodic "" "$work/fake/packer run configs/packer/P40_H60.toml --seed 1"
check paper-models "" "$work/fake/packer run configs/packer/D40_H60.toml --seed 3"
check figures "" "$work/fake/packer run configs/packer/D30_H75.toml --seed 1"
check report "" "$work/fake/packer run configs/packer/D50_H25.toml --seed 1"
check demo "" "$work/fake/packer run configs/packer/small.toml  --out $work/runs/demo/packing.h5"
check chi "" "$work/fake/thermal chi-table --out $work/runs/chi/chi_table.h5"

if [ "$fails" -gt 0 ]; then echo "dry_run_test: $fails failure(s)"; exit 1; fi
echo "dry_run_test: every dry run ran nothing and wrote nothing"
