#!/usr/bin/env bash
# print_table.sh TABLE.tsv COLUMN...: prints the named columns of a pipeline table, aligned.
set -euo pipefail
tsv=${1:?table}; shift
[ -f "$tsv" ] || { echo "print_table.sh: $tsv missing" >&2; exit 2; }
awk -F'\t' -v cols="$*" '
  /^#/ { next }
  !hdr { n = split(cols, want, " "); for (i = 1; i <= NF; i++) idx[$i] = i
         for (k = 1; k <= n; k++) if (!(want[k] in idx)) { print "print_table.sh: no column " want[k] > "/dev/stderr"; bad = 1; exit 2 }
         rows = 1; for (k = 1; k <= n; k++) { out[1, k] = want[k]; w[k] = length(want[k]) }
         hdr = 1; next }
  { rows++
    for (k = 1; k <= n; k++) { v = $(idx[want[k]]); if (v ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/) v = sprintf("%.6g", v)
      out[rows, k] = v; if (length(v) > w[k]) w[k] = length(v) } }
  END { if (bad) exit 2
        for (r = 1; r <= rows; r++) { for (k = 1; k <= n; k++) printf "%-*s  ", w[k], out[r, k]; printf "\n" } }' "$tsv"
