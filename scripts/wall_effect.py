#!/usr/bin/python3
"""wall_effect.py BEDS.tsv OUT.tsv OUT.md PERIODIC_SNAPSHOT_DIR...

The wall effect of the D40 study: cylinders (D40_H60_seedN) against laterally periodic beds of
the same grains and cross-section (P40_H60_seedN), snapshot by snapshot and pressure by pressure.

BEDS.tsv is the gkpipe table of both bed kinds' snapshots (k_eff by eqs. 2-13 and 2-14, S6,
phi_V). Each PERIODIC_SNAPSHOT_DIR holds snapshot.json and conductivity.json (thermal tensor: the
tensor at every pressure: K_bulk over the interior slab, K over the whole bed). Rows of OUT.tsv: one per (snapshot label, pressure) with means
and sample sd over seeds of both beds, the wall effect on k_eff (2-14)

    wall_effect_pct = 100 (k_cylinder / k_periodic - 1)

with its 95 % interval (below), and the bulk tensor K_bulk of the periodic beds: diagonal,
lateral mean K_lat = (K_xx + K_yy) / 2, K_zz / K_lat, eigenvalue ratio and asymmetry, and what
the plate layers cost the whole-bed tensor, 100 (K_aa / K_bulk,aa - 1) for a = x and z. OUT.md holds the tables
of the report and the verdicts.

Interval of the wall effect: the ratio of two means over independent seeds; its relative
standard error is sqrt(s_c^2 / (n_c m_c^2) + s_p^2 / (n_p m_p^2)), scaled by t(0.975) with
min(n_c, n_p) - 1 degrees of freedom (conservative Welch). With one seed on either side there is
no interval (nan).
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from claims import T975, finite, geometry_of, mean_sd, num, read_tsv  # noqa: E402

CYLINDER, PERIODIC = "D40_H60", "P40_H60"
BED_QUANTITIES = ["mean_S6", "mean_phi_V", "ordered_fraction", "k_eff_flux", "k_eff_gradient"]
K_QUANTITIES = ["K_xx", "K_yy", "K_zz", "K_lat", "K_zz_over_lat", "eigen_ratio", "asymmetry",
                "K_xx_whole_vs_bulk_pct", "K_zz_whole_vs_bulk_pct"]
REPORT_PRESSURES = [10.0, 100000.0]


def t975(dof):
    return T975[dof - 1] if 1 <= dof <= len(T975) else math.nan


def ratio_interval(mc, sc, nc, mp, sp, np_):
    """(effect %, lo %, hi %) of 100 (mc / mp - 1) for means over nc and np_ seeds."""
    if not finite(mc, mp) or mp == 0:
        return (math.nan, math.nan, math.nan)
    r = mc / mp
    if nc < 2 or np_ < 2 or not finite(sc, sp) or mc == 0:
        return (100 * (r - 1), math.nan, math.nan)
    rel = math.sqrt(sc ** 2 / (nc * mc ** 2) + sp ** 2 / (np_ * mp ** 2))
    h = t975(min(nc, np_) - 1) * rel * r
    return (100 * (r - 1), 100 * (r - h - 1), 100 * (r + h - 1))


def solves_of(conductivity):
    """The per-pressure entries of a thermal tensor JSON (one per pressure of the sweep)."""
    return conductivity["tensors"]


def k_facts(solve):
    """Derived quantities of one pressure's bulk tensor K_bulk: diagonal, lateral mean, anisotropy,
    eigen ratio, and the whole-bed K against it. A bed too thin for a bulk slab has no K_bulk: nan."""
    if "K_bulk" not in solve:
        return {q: math.nan for q in K_QUANTITIES}
    k, whole = solve["K_bulk"], solve["K"]
    kxx, kyy, kzz = k[0][0], k[1][1], k[2][2]
    lat = 0.5 * (kxx + kyy)
    ev = sorted(solve.get("bulk_eigenvalues", [math.nan] * 3))
    return {"K_xx": kxx, "K_yy": kyy, "K_zz": kzz, "K_lat": lat, "K_zz_over_lat": kzz / lat if lat else math.nan,
            "eigen_ratio": ev[2] / ev[0] if finite(*ev) and ev[0] > 0 else math.nan,
            "asymmetry": num(solve.get("bulk_asymmetry")),
            "K_xx_whole_vs_bulk_pct": 100 * (whole[0][0] / kxx - 1) if kxx else math.nan,
            "K_zz_whole_vs_bulk_pct": 100 * (whole[2][2] / kzz - 1) if kzz else math.nan}


def read_tensors(dirs):
    """{(case, label, pressure): k_facts} from periodic snapshot directories."""
    out = {}
    for d in dirs:
        with open(os.path.join(d, "snapshot.json")) as f:
            snap = json.load(f)
        with open(os.path.join(d, "conductivity.json")) as f:
            cond = json.load(f)
        case = os.path.basename(os.path.dirname(os.path.normpath(d)))
        for s in solves_of(cond):
            out[(case, snap["label"], float(s["pressure"]))] = k_facts(s)
    return out


def group(rows, tensors):
    """{(geometry, label, pressure): {"seeds": n, "vibration_s": t, q: (mean, sd)}} and label order."""
    cells, labels = {}, []
    for r in rows:
        g = geometry_of(r["case"])
        key = (g, r["label"], num(r["pressure_Pa"]))
        if r["label"] not in labels:
            labels.append(r["label"])
        c = cells.setdefault(key, {"vibration_s": num(r.get("vibration_s")), "rows": []})
        facts = {q: num(r.get(q)) for q in BED_QUANTITIES}
        facts.update(tensors.get((r["case"], r["label"], key[2]), {q: math.nan for q in K_QUANTITIES}))
        c["rows"].append(facts)
    for c in cells.values():
        c["seeds"] = len(c["rows"])
        for q in BED_QUANTITIES + K_QUANTITIES:
            c[q] = mean_sd([f[q] for f in c["rows"]])
    return cells, labels


def table_rows(cells, labels):
    pressures = sorted({k[2] for k in cells})
    out = []
    for lab in labels:
        for p in pressures:
            cyl, per = cells.get((CYLINDER, lab, p)), cells.get((PERIODIC, lab, p))
            if not cyl or not per:
                continue
            row = {"label": lab, "vibration_s": per["vibration_s"], "pressure_Pa": p,
                   "seeds_cylinder": cyl["seeds"], "seeds_periodic": per["seeds"]}
            for q in BED_QUANTITIES:
                for bed, c in (("cylinder", cyl), ("periodic", per)):
                    row[f"{q}_{bed}"], row[f"{q}_{bed}_sd"] = c[q]
            row["wall_effect_pct"], row["wall_effect_lo"], row["wall_effect_hi"] = ratio_interval(
                cyl["k_eff_gradient"][0], cyl["k_eff_gradient"][1], cyl["seeds"],
                per["k_eff_gradient"][0], per["k_eff_gradient"][1], per["seeds"])
            for q in K_QUANTITIES:
                row[q], row[q + "_sd"] = per[q]
            out.append(row)
    return out


def columns():
    cols = ["label", "vibration_s", "pressure_Pa", "seeds_cylinder", "seeds_periodic"]
    for q in BED_QUANTITIES:
        cols += [f"{q}_cylinder", f"{q}_cylinder_sd", f"{q}_periodic", f"{q}_periodic_sd"]
    cols += ["wall_effect_pct", "wall_effect_lo", "wall_effect_hi"]
    for q in K_QUANTITIES:
        cols += [q, q + "_sd"]
    return cols


def cell(v):
    if isinstance(v, str):
        return v
    if isinstance(v, int):
        return str(v)
    return "nan" if not math.isfinite(v) else repr(v)


def pm(m, sd, spec):
    if not finite(m):
        return "nan"
    return format(m, spec) + (" ± " + format(sd, spec) if finite(sd) else "")


def interval(r):
    e, lo, hi = r["wall_effect_pct"], r["wall_effect_lo"], r["wall_effect_hi"]
    if not finite(e):
        return "nan"
    return f"{e:+.1f} %" + (f" [{lo:+.1f}, {hi:+.1f}]" if finite(lo, hi) else " (one seed: no interval)")


def markdown(rows):
    out = ["Cylinder D40/H60 against the laterally periodic bed of the same 5000 grains and cross-section "
           "(P40/H60), mean ± sd over seeds. Wall effect = k_eff (2-14) of the cylinder over that of the "
           "periodic bed, minus 1, with its 95 % interval. K: the periodic bed's bulk tensor over the "
           "interior slab of eq. 2-14 (thermal tensor K_bulk, plate layers left out), K_lat = (K_xx + K_yy) / 2; "
           "'whole/bulk' is what the plate layers cost the whole-bed K_xx.", ""]
    for p in REPORT_PRESSURES:
        rs = [r for r in rows if abs(r["pressure_Pa"] - p) <= 1e-6 * p]
        if not rs:
            continue
        out += [f"**{p:g} Pa**", "",
                "| snapshot | seeds cyl/per | S6 cyl | S6 per | k_eff 2-14 cyl W/mK | k_eff 2-14 per W/mK | wall effect | "
                "K_xx | K_yy | K_zz | K_zz / K_lat | K asym. | K_xx whole/bulk |",
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in rs:
            out.append(f"| {r['label']} | {r['seeds_cylinder']}/{r['seeds_periodic']} | "
                       f"{pm(r['mean_S6_cylinder'], r['mean_S6_cylinder_sd'], '.2f')} | "
                       f"{pm(r['mean_S6_periodic'], r['mean_S6_periodic_sd'], '.2f')} | "
                       f"{pm(r['k_eff_gradient_cylinder'], r['k_eff_gradient_cylinder_sd'], '.4f')} | "
                       f"{pm(r['k_eff_gradient_periodic'], r['k_eff_gradient_periodic_sd'], '.4f')} | {interval(r)} | "
                       f"{pm(r['K_xx'], r['K_xx_sd'], '.4f')} | {pm(r['K_yy'], r['K_yy_sd'], '.4f')} | "
                       f"{pm(r['K_zz'], r['K_zz_sd'], '.4f')} | {pm(r['K_zz_over_lat'], r['K_zz_over_lat_sd'], '.3f')} | "
                       f"{format(r['asymmetry'], '.1e') if finite(r['asymmetry']) else 'nan'} | "
                       f"{pm(r['K_xx_whole_vs_bulk_pct'], r['K_xx_whole_vs_bulk_pct_sd'], '+.1f')} % |")
        out.append("")
    out += verdicts(rows)
    return "\n".join(out) + "\n"


def verdicts(rows):
    """One line per question: the measured size, never only a sign."""
    lines = ["**Verdicts**", ""]
    labels = []
    for r in rows:
        if r["label"] not in labels:
            labels.append(r["label"])
    if not labels:
        return lines + ["- no snapshot common to both bed kinds: nothing to compare", ""]
    first, last = labels[0], labels[-1]
    for p in REPORT_PRESSURES:
        for lab in (first, last):
            r = next((r for r in rows if r["label"] == lab and abs(r["pressure_Pa"] - p) <= 1e-6 * p), None)
            if r is None:
                continue
            lo, hi = r["wall_effect_lo"], r["wall_effect_hi"]
            sig = ("the interval excludes 0" if finite(lo, hi) and (lo > 0 or hi < 0)
                   else "the interval holds 0" if finite(lo, hi) else "no interval")
            lines.append(f"- wall effect on k_eff (2-14) at {p:g} Pa, {lab}: {interval(r)} ({sig})")
    for p in REPORT_PRESSURES:
        a = next((r for r in rows if r["label"] == first and abs(r["pressure_Pa"] - p) <= 1e-6 * p), None)
        b = next((r for r in rows if r["label"] == last and abs(r["pressure_Pa"] - p) <= 1e-6 * p), None)
        if a and b and finite(a["K_zz_over_lat"], b["K_zz_over_lat"]):
            lines.append(f"- bulk anisotropy K_zz / K_lat at {p:g} Pa: {pm(a['K_zz_over_lat'], a['K_zz_over_lat_sd'], '.3f')} "
                         f"({first}) → {pm(b['K_zz_over_lat'], b['K_zz_over_lat_sd'], '.3f')} ({last})")
    lines.append("")
    return lines


def main(argv):
    if len(argv) < 4:
        sys.stderr.write("usage: wall_effect.py BEDS.tsv OUT.tsv OUT.md PERIODIC_SNAPSHOT_DIR...\n")
        return 2
    rows = read_tsv(argv[1])
    need = {"case", "label", "pressure_Pa", "vibration_s"} | set(BED_QUANTITIES)
    if not rows or not need <= set(rows[0]):
        sys.stderr.write(f"{argv[1]}: header: missing columns {sorted(need - set(rows[0] if rows else []))} "
                         "(fix: regenerate with gkpipe table)\n")
        return 2
    kinds = {geometry_of(r["case"]) for r in rows}
    if not {CYLINDER, PERIODIC} <= kinds:
        sys.stderr.write(f"{argv[1]}: case: needs rows of both {CYLINDER}_seedN and {PERIODIC}_seedN, has {sorted(kinds)}\n")
        return 2
    for d in argv[4:]:
        for f in ("snapshot.json", "conductivity.json"):
            if not os.path.isfile(os.path.join(d, f)):
                sys.stderr.write(f"{d}: {f}: missing (fix: make paper-periodic makes it)\n")
                return 2
    cells, labels = group(rows, read_tensors(argv[4:]))
    out = table_rows(cells, labels)
    cols = columns()
    for path, text in ((argv[2], "\t".join(cols) + "\n" + "".join("\t".join(cell(r[c]) for c in cols) + "\n" for r in out)),
                       (argv[3], markdown(out))):
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
    print(f"{argv[2]}: {len(out)} rows; {argv[3]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
