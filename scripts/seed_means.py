#!/usr/bin/python3
"""seed_means.py VIBRATION.tsv OUT.tsv: means and sample standard deviations over seeds.

One row per (geometry, snapshot label, pressure) of the vibration study, from the rows of its
cases GEOM_seedN (claims.geometry_of). Column `case` holds the geometry, so the figure scripts
select rows as they do in vibration.tsv; `seeds` is how many seeds have that snapshot (a run
that reached quasi-equilibrium early has fewer snapshots than the others); X_sd is the sample
standard deviation (n - 1) of X, nan for one seed. Statistics: claims.mean_sd (tested).
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from claims import geometry_of, mean_sd, num, read_tsv  # noqa: E402

QUANTITIES = ["mean_phi_V", "mean_S6", "ordered_fraction", "alpha_mean", "k_eff_flux", "k_eff_gradient",
              "kzz_volume_mean", "mean_theta_z"]


def seed_means(rows):
    """Rows of vibration.tsv -> list of output rows (dicts), in first-appearance order."""
    groups, order = {}, []
    for r in rows:
        key = (geometry_of(r["case"]), r["label"], num(r["pressure_Pa"]))
        if key not in groups:
            groups[key] = []
            order.append(key)
        groups[key].append(r)
    out = []
    for key in order:
        g, label, p = key
        rs = groups[key]
        row = {"case": g, "label": label, "vibration_s": rs[0].get("vibration_s", "nan"),
               "pressure_Pa": rs[0]["pressure_Pa"], "seeds": str(len(rs))}
        for q in QUANTITIES:
            m, sd = mean_sd([num(r.get(q)) for r in rs])
            row[q], row[q + "_sd"] = m, sd
        out.append(row)
    return out


def cell(v):
    if isinstance(v, str):
        return v
    return "nan" if not math.isfinite(v) else repr(v)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: seed_means.py VIBRATION.tsv OUT.tsv\n")
        return 2
    rows = read_tsv(argv[1])
    need = {"case", "label", "pressure_Pa"} | set(QUANTITIES)
    if not rows or not need <= set(rows[0]):
        sys.stderr.write(f"{argv[1]}: header: missing columns {sorted(need - set(rows[0] if rows else []))} "
                         "(fix: regenerate with gkpipe table)\n")
        return 2
    out = seed_means(rows)
    cols = ["case", "label", "vibration_s", "pressure_Pa", "seeds"] + [c for q in QUANTITIES for c in (q, q + "_sd")]
    tmp = argv[2] + ".tmp"
    with open(tmp, "w") as f:
        f.write("\t".join(cols) + "\n")
        for r in out:
            f.write("\t".join(cell(r[c]) for c in cols) + "\n")
    os.replace(tmp, argv[2])
    print(f"{argv[2]}: {len(out)} rows")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
