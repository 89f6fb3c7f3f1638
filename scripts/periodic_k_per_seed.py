#!/usr/bin/python3
"""periodic_k_per_seed.py BEDS.tsv PAPER_DIR SEED... > OUT.md

The bulk tensor of every laterally periodic seed (PAPER_DIR/P40_H60_seedN) at its first
(compressed) and last snapshot, at 10 and 1e5 Pa: structure from BEDS.tsv (gkpipe table) and
K_bulk, its eigenvalue ratio and asymmetry, and the whole-bed K_xx, K_zz from conductivity.json
(thermal tensor). A markdown table on stdout.
"""
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from claims import read_tsv  # noqa: E402
from wall_effect import k_facts  # noqa: E402

PRESSURES = (10.0, 100000.0)


def main(argv):
    if len(argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    if not os.path.isfile(argv[1]):
        sys.stderr.write(f"{argv[1]}: BEDS.tsv: no such file (fix: make paper-periodic writes tables/wall_beds.tsv)\n")
        return 2
    rows = {(r["case"], r["label"], float(r["pressure_Pa"])): r for r in read_tsv(argv[1])}
    out = ["| bed | snapshot | S6 | S6≥8 | φ_V | P / Pa | K_bulk xx | yy | zz (= k_eff 2-14) | K_zz / K_lat | "
          "eigenvalue ratio | bulk asym. | whole-bed K_xx, K_zz |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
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
                if (case, label, p) not in rows:
                    sys.stderr.write(f"{argv[1]}: no row {case} {label} at {p:g} Pa (fix: regenerate it with the same "
                                     "seeds)\n")
                    return 2
                r, k, w = rows[(case, label, p)], k_facts(t), t["K"]
                out.append(f"| seed {seed} | {label} | {float(r['mean_S6']):.2f} | {100 * float(r['ordered_fraction']):.1f} % | "
                           f"{float(r['mean_phi_V']):.4f} | {p:g} | {k['K_xx']:.4f} | {k['K_yy']:.4f} | {k['K_zz']:.4f} | "
                           f"{k['K_zz_over_lat']:.3f} | {k['eigen_ratio']:.3f} | {k['asymmetry']:.1e} | "
                           f"{w[0][0]:.4f}, {w[2][2]:.4f} |")
    print("\n".join(out))  # only once every seed was found: no half table on a refusal
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
