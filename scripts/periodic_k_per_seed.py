#!/usr/bin/env python3
"""periodic_k_per_seed.py BEDS.tsv PAPER_DIR SEED... > OUT.md

The bulk tensor of every laterally periodic seed (PAPER_DIR/P40_H60_seedN) at its first
(compressed) and last snapshot, at 10 and 1e5 Pa: structure from BEDS.tsv (gkpipe table) and
K_bulk, its eigenvalue ratio and asymmetry, and the whole-bed K_xx, K_zz from conductivity.json
(thermal tensor). A markdown table on stdout.
"""
import csv
import glob
import json
import os
import sys

PRESSURES = (10.0, 100000.0)


def main(argv):
    if len(argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1]) as f:
        rows = {(r["case"], r["label"], float(r["pressure_Pa"])): r
                for r in csv.DictReader((l for l in f if not l.startswith("#")), delimiter="\t")}
    print("| bed | snapshot | S6 | S6≥8 | φ_V | P / Pa | K_bulk xx | yy | zz (= k_eff 2-14) | K_zz / K_lat | "
          "eigenvalue ratio | bulk asym. | whole-bed K_xx, K_zz |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for seed in argv[3:]:
        case = f"P40_H60_seed{seed}"
        snaps = sorted(glob.glob(os.path.join(argv[2], case, "s*", "conductivity.json")),
                       key=lambda p: int(os.path.basename(os.path.dirname(p))[1:]))
        if not snaps:
            sys.stderr.write(f"{argv[2]}/{case}: no s*/conductivity.json (fix: make paper-periodic)\n")
            return 2
        for path in (snaps[0], snaps[-1]):
            with open(os.path.join(os.path.dirname(path), "snapshot.json")) as f:
                label = json.load(f)["label"]
            with open(path) as f:
                tensors = json.load(f)["tensors"]
            for t in tensors:
                p = float(t["pressure"])
                if p not in PRESSURES or "K_bulk" not in t:
                    continue
                r = rows[(case, label, p)]
                k, w, ev = t["K_bulk"], t["K"], t["bulk_eigenvalues"]
                lat = (k[0][0] + k[1][1]) / 2
                print(f"| seed {seed} | {label} | {float(r['mean_S6']):.2f} | {100 * float(r['ordered_fraction']):.1f} % | "
                      f"{float(r['mean_phi_V']):.4f} | {p:g} | {k[0][0]:.4f} | {k[1][1]:.4f} | {k[2][2]:.4f} | "
                      f"{k[2][2] / lat:.3f} | {max(ev) / min(ev):.3f} | {t['bulk_asymmetry']:.1e} | "
                      f"{w[0][0]:.4f}, {w[2][2]:.4f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
