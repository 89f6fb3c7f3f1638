#!/usr/bin/env bash
# provenance.sh OUT [INPUT...]: writes OUT.prov (atomically) with the time, git revision, host,
# tool versions and the sha256 of OUT and of every input.
set -euo pipefail
out=${1:?output file}; shift
[ -f "$out" ] || { echo "provenance.sh: $out does not exist" >&2; exit 2; }
tmp="$out.prov.tmp.$$"
{
  echo "file: $out"
  echo "created: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "git_revision: $(git rev-parse HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (dirty)')"
  echo "host: $(uname -srm)"
  echo "gnuplot: $(gnuplot --version 2>/dev/null || echo none)"
  echo "make_target_cwd: $PWD"
  echo "sha256:"
  sha256sum "$out" "$@" | sed 's/^/  /'
} > "$tmp"
mv "$tmp" "$out.prov"
