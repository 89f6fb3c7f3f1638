#!/usr/bin/python3
"""model_compare.py PAPER.tsv PARTITIONED.tsv OUT.md: the D40 study with both network models.

PAPER.tsv and PARTITIONED.tsv are vibration tables (gkpipe table) of the same snapshots, solved
with the paper's model (modified-bob) and with partitioned-bob (issue 19). Writes one markdown
document: k_eff (2-14) of every snapshot at every pressure with both models and their ratio,
alpha(P), the grain-scale correlations of Figs. 9 and 10 with their bootstrap intervals, and
every verdict of claims.py computed on each table, side by side. The statistics are claims.py's
(one implementation).
"""
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import claims as C  # noqa: E402


def study(path):
    rows = C.read_tsv(path)
    need = {"case", "label", "pressure_Pa", "k_eff_gradient", "mean_phi_V", "mean_S6"}
    if not rows or not need <= set(rows[0]):
        sys.exit(f"{path}: header: missing columns {sorted(need - set(rows[0] if rows else []))} "
                 "(fix: regenerate with gkpipe table)")
    return C.Study(rows)


def verdict_lines(st):
    """claims.py's verdict lines (markdown bullets) keyed by their bold claim text, without the
    mean alpha it quotes (the models' alpha differ in the last digits)."""
    out = {}
    for line in C.claims(st).splitlines():
        if line.startswith("- **"):
            key = re.sub(r"α ≈ [0-9.]+; ", "", line[4:line.index("**", 4)])
            out[key] = line
    return out


def verdict_of(line):
    """The first bold word after the claim (yes / no ... / not computed)."""
    rest = line[line.index("**", 4) + 2:]
    i = rest.find("**")
    j = rest.find("**", i + 2)
    return rest[i + 2:j] if i >= 0 and j > i else "-"


def main(argv):
    if len(argv) != 4:
        sys.stderr.write("usage: model_compare.py PAPER.tsv PARTITIONED.tsv OUT.md\n")
        return 2
    a, b = study(argv[1]), study(argv[2])
    cases = [c for g in a.cases for c in a.cases[g]]
    missing = [c for c in cases if c not in [x for g in b.cases for x in b.cases[g]]]
    if missing:
        sys.exit(f"{argv[2]}: no rows for {', '.join(missing)} (fix: make paper-models-outputs)")
    lines = ["# D40 with both network models: the paper's (modified-bob) and partitioned-bob", "",
             f"From {argv[1]} and {argv[2]} (same snapshots and structure; only the conductances differ). "
             "k_eff is eq. 2-14 (gradient) in W/mK; ratio = partitioned-bob / paper.", "",
             "| case | snapshot | S6 | φ_V | " + " | ".join(f"{p:g} Pa: paper, partitioned, ratio" for p in C.PRESSURES) + " |",
             "|---|---|---|---|" + "---|" * len(C.PRESSURES)]
    ratios = {p: [] for p in C.PRESSURES}
    for c in cases:
        for l in a.snaps[c]:
            cells = []
            for p in C.PRESSURES:
                ka, kb = a.get(c, l, p, "k_eff_gradient"), b.get(c, l, p, "k_eff_gradient")
                r = kb / ka if C.finite(ka, kb) and ka > 0 else math.nan
                if C.finite(r):
                    ratios[p].append(r)
                cells.append(f"{C.fmt(ka, '.4f')}, {C.fmt(kb, '.4f')}, {C.fmt(r, '.3f')}")
            lines.append(f"| {c} | {l} | {C.fmt(a.get(c, l, 1e5, 'mean_S6'), '.2f')} | "
                         f"{C.fmt(a.get(c, l, 1e5, 'mean_phi_V'), '.4f')} | " + " | ".join(cells) + " |")
    lines += ["", "Ratio partitioned-bob / paper over every snapshot: " + "; ".join(
        f"{p:g} Pa {C.fmt(min(ratios[p]), '.3f')} … {C.fmt(max(ratios[p]), '.3f')}" if ratios[p] else f"{p:g} Pa -"
        for p in C.PRESSURES) + ".", ""]
    # alpha(P): mean k_s / k_g' over the units of the first case's last snapshot
    c0 = cases[0]
    L0 = a.last(c0)
    lines.append("α(P), mean over the units of " + f"{c0} {L0}: " + "; ".join(
        f"{p:g} Pa {C.fmt(a.get(c0, L0, p, 'alpha_mean'), '.3g')} (partitioned {C.fmt(b.get(c0, L0, p, 'alpha_mean'), '.3g')})"
        for p in C.PRESSURES) + ".")
    lines += ["", "Grain-scale correlations (last snapshot, interior grains, r [95 % bootstrap interval]):", "",
              "| case | P/Pa | r(S6, k_zz) paper | partitioned | r(φ_V, k_zz) paper | partitioned |", "|---|---|---|---|---|---|"]
    for c in cases:
        L = a.last(c)
        for p in (10.0, 100.0, 1e5):
            cells = []
            for col in ("pearson_S6_kzz", "pearson_phiV_kzz"):
                for s in (a, b):
                    cells.append(C.fmt_ci(s.get(c, L, p, col), s.ci(c, L, p, col)))
            lines.append(f"| {c} | {p:g} | {cells[0]} | {cells[1]} | {cells[2]} | {cells[3]} |")
    va, vb = verdict_lines(a), verdict_lines(b)
    lines += ["", "Verdicts of the report's claims on D40 (claims.py on each table; a claim over several geometries "
              "is judged on D40 alone here):", "", "| claim | paper | partitioned-bob |", "|---|---|---|"]
    for key in va:
        lines.append(f"| {key} | {verdict_of(va[key])} | {verdict_of(vb[key]) if key in vb else '-'} |")
    lines += ["", "## The verdict lines in full", "", "### paper's model", ""] + list(va.values()) + [
        "", "### partitioned-bob", ""] + list(vb.values()) + [""]
    tmp = argv[3] + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
