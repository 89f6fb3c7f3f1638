#!/usr/bin/python3
"""chi_compare.py CHI_D40.tsv OUT.md: k_eff of the D40 packings with chi by the paper's fit (eq. 2-5)
and by our FEM table (model.chi = "fem"), per snapshot and pressure, as a markdown section.

Rows of the table come in pairs: case GEOM_seedN (chi = paper) and GEOM_seedN_chifem (chi = fem)
for the same snapshot label. Cells: mean over seeds of k_eff (2-14), and the change fem vs paper
in % as mean ± sd over seeds (claims.mean_sd, pct_change).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from claims import PRESSURES, fmt, mean_sd, num, pct_change, read_tsv  # noqa: E402

FEM_SUFFIX = "_chifem"


def pairs(rows):
    """{(label, pressure): [(k_paper, k_fem), ...] over seeds} and the labels in table order."""
    k = {}
    for r in rows:
        k[(r["case"], r["label"], num(r["pressure_Pa"]))] = num(r["k_eff_gradient"])
    out, labels = {}, []
    for (case, label, p), kp in k.items():
        if case.endswith(FEM_SUFFIX):
            continue
        kf = k.get((case + FEM_SUFFIX, label, p))
        if kf is None:
            continue
        if label not in labels:
            labels.append(label)
        out.setdefault((label, p), []).append((kp, kf))
    return out, labels


def section(rows):
    data, labels = pairs(rows)
    head = ["## k_eff of the D40 packings with χ from the paper's fit and from our FEM table\n",
            "k_eff by eq. 2-14 in W/mK, SiO2 in helium; χ = 1.3121 α^-0.19 (eq. 2-5, `model.chi = \"paper\"`) "
            "against χ interpolated per unit in α and the unit's geometry from `runs/chi/chi_table.h5` "
            "(`model.chi = \"fem\"`). Cells: paper → fem (change in %, mean ± sd over seeds).\n",
            "| snapshot | seeds | " + " | ".join(f"{p:g} Pa" for p in PRESSURES) + " |",
            "|---|---|" + "---|" * len(PRESSURES)]
    pooled = {p: [] for p in PRESSURES}
    for lab in labels:
        cells, n = [], 0
        for p in PRESSURES:
            ks = data.get((lab, p), [])
            n = max(n, len(ks))
            ch = [pct_change(a, b) for a, b in ks]
            pooled[p] += ch
            mp, _ = mean_sd([a for a, _ in ks])
            mf, _ = mean_sd([b for _, b in ks])
            m, sd = mean_sd(ch)
            cells.append(f"{fmt(mp, '.4g')} → {fmt(mf, '.4g')} ({fmt(m, '+.1f')}" + (f" ± {fmt(sd, '.1f')}" if len(ch) > 1 else "") + " %)")
        head.append(f"| {lab} | {n} | " + " | ".join(cells) + " |")
    summary = []
    for p in PRESSURES:
        m, sd = mean_sd(pooled[p])
        summary.append(f"{p:g} Pa {fmt(m, '+.1f')} ± {fmt(sd, '.1f')} %")
    head.append("\nOver every D40 snapshot and seed, the FEM calibration changes k_eff by " + "; ".join(summary) + ".\n")
    return "\n".join(head) + "\n"


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: chi_compare.py CHI_D40.tsv OUT.md\n")
        return 2
    rows = read_tsv(argv[1])
    need = {"case", "label", "pressure_Pa", "k_eff_gradient"}
    if not rows or not need <= set(rows[0]):
        sys.stderr.write(f"{argv[1]}: header: missing columns {sorted(need - set(rows[0] if rows else []))} "
                         "(fix: regenerate with gkpipe table)\n")
        return 2
    text = section(rows)
    with open(argv[2] + ".tmp", "w") as f:
        f.write(text)
    os.replace(argv[2] + ".tmp", argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
