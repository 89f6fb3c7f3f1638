#!/usr/bin/env bash
# print_table.sh TABLE.tsv COLUMN...: prints the named columns of a pipeline table, aligned.
set -euo pipefail
tsv=${1:?table}; shift
[ -f "$tsv" ] || { echo "print_table.sh: $tsv missing" >&2; exit 2; }
awk -F'\t' -v cols="$*" '
  /^#/ { next }
  !hdr { n = split(cols, want, " "); for (i = 1; i <= NF; i++) idx[$i] = i
         for (k = 1; k <= n; k++) if (!(want[k] in idx)) { print "print_table.sh: no column " want[k] > "/dev/stderr"; exit 2 }
         for (k = 1; k <= n; k++) { w[k] = length(want[k]) + 2; if (w[k] < 12) w[k] = 12; printf "%-*s", w[k], want[k] }; printf "\n"; hdr = 1; next }
  { for (k = 1; k <= n; k++) { v = $(idx[want[k]]); if (v ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/) printf "%-*.6g", w[k], v; else printf "%-*s", w[k], v }
    printf "\n" }' "$tsv"
