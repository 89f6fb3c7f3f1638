#!/usr/bin/python3
"""claims.py VIBRATION.tsv TABLE.md CLAIMS.md: the vibration-study table and verdicts of the report.

Statistics of the report live here (tested by pipeline/tests/claims_test.py and
pipeline/tests/report_test.sh), not in awk. Rules:
- A sign claim ("r > 0") is **yes** only when the bootstrap 95 % interval of the coefficient
  (structure correlate: 2000 seeded resamples of the interior grains) lies wholly on the
  claimed side; an interval holding 0 is **no (interval holds 0)**, one wholly on the other side
  **no (opposite sign)**.
- A "stronger" / "higher" claim is **yes** only when the two intervals are disjoint in the
  claimed order.
- A NaN or missing number is **not computed**, never yes. A claim over several geometries is
  no if any part is no, else not computed if any part is, else yes.
- Effects carry their size: the k_eff change with vibration in % (mean and sample standard
  deviation over seeds when a geometry has several: cases named GEOM_seedN).
Pearson coefficients are numpy's and the bootstrap scipy's (Debian python3-numpy, python3-scipy), not
written here.
"""
import math
import os
import re
import sys
import warnings

import numpy as np
from scipy import stats

GEOMS = ["D30_H75", "D40_H60", "D50_H25"]
PRESSURES = [10.0, 100.0, 1000.0, 10000.0, 100000.0]
YES, NO, NC = "yes", "no", "not computed"


def num(s):
    """A table cell as a float; NaN for empty, 'nan', missing or non-numeric cells."""
    try:
        v = float(s)
    except (TypeError, ValueError):
        return math.nan
    return v


def finite(*vs):
    return all(v is not None and math.isfinite(v) for v in vs)


def sign_verdict(lo, hi, sign):
    """Verdict for 'coefficient has sign `sign` (+1/-1)' from its interval [lo, hi]."""
    if not finite(lo, hi):
        return (NC, "no interval")
    a, b = (lo, hi) if sign > 0 else (-hi, -lo)
    if a > 0:
        return (YES, "")
    if b < 0:
        return (NO, "opposite sign")
    return (NO, "interval holds 0")


def stronger_verdict(a, b):
    """'a is larger than b' for intervals a = (lo, hi), b = (lo, hi): yes when disjoint, a above."""
    if not finite(a[0], a[1], b[0], b[1]):
        return (NC, "no interval")
    if a[0] > b[1]:
        return (YES, "")
    if a[1] < b[0]:
        return (NO, "reversed")
    return (NO, "intervals overlap")


def value_verdict(ok, *values):
    """A comparison of plain numbers: not computed when any is NaN."""
    if not finite(*values):
        return (NC, "NaN")
    return (YES, "") if ok else (NO, "")


def combine(verdicts):
    """All parts must be yes; any no makes no; otherwise any not computed makes not computed."""
    vs = [v[0] for v in verdicts]
    if not vs:
        return NC
    if NO in vs:
        return NO
    if NC in vs:
        return NC
    return YES


def pct_change(a, b):
    """Change from a to b in % of a; NaN when a is 0 or either is NaN."""
    if not finite(a, b) or a == 0:
        return math.nan
    return (b - a) / a * 100


def mean_sd(vs):
    """Mean and sample standard deviation (n - 1); sd NaN for one value; (NaN, NaN) if any is NaN."""
    if not vs or not finite(*vs):
        return (math.nan, math.nan)
    m = sum(vs) / len(vs)
    if len(vs) < 2:
        return (m, math.nan)
    return (m, math.sqrt(sum((v - m) ** 2 for v in vs) / (len(vs) - 1)))


def pearson(x, y):
    """Pearson coefficient (numpy.corrcoef) of the finite pairs; NaN for fewer than 3 pairs or a constant list."""
    pairs = np.array([(a, b) for a, b in zip(x, y) if finite(a, b)], dtype=float).reshape(-1, 2)
    if len(pairs) < 3 or np.ptp(pairs[:, 0]) == 0 or np.ptp(pairs[:, 1]) == 0:
        return math.nan
    return float(np.corrcoef(pairs[:, 0], pairs[:, 1])[0, 1])


def bootstrap(stat, n, resamples=2000, seed=20261215, level=0.95):
    """Percentile interval of stat(indices) over resamples of range(n) with replacement
    (scipy.stats.bootstrap, numpy's generator from `seed`). As in gk::bootstrap_pearson, a
    resample whose stat is undefined is dropped, and more than half dropped gives no interval."""
    with warnings.catch_warnings():  # scipy warns of the NaN resamples dropped here
        warnings.simplefilter("ignore")
        res = stats.bootstrap((np.arange(n),), lambda idx: stat(idx.tolist()), n_resamples=resamples,
                              method="percentile", vectorized=False, random_state=np.random.default_rng(seed))
    vals = res.bootstrap_distribution[np.isfinite(res.bootstrap_distribution)]
    if 2 * len(vals) < resamples:
        return (math.nan, math.nan)
    return tuple(float(q) for q in np.quantile(vals, [(1 - level) / 2, (1 + level) / 2]))


def read_tsv(path):
    with open(path) as f:
        lines = [l.rstrip("\n") for l in f if not l.startswith("#")]
    hdr = lines[0].split("\t")
    return [dict(zip(hdr, l.split("\t"))) for l in lines[1:] if l]


def geometry_of(case):
    return re.sub(r"_seed\d+$", "", case)


class Study:
    """Rows of vibration.tsv by case -> ordered snapshots -> pressure."""

    def __init__(self, rows):
        self.snaps = {}  # case -> [label, ...] in table order
        self.cell = {}   # (case, label, pressure) -> row
        for r in rows:
            c, lab, p = r["case"], r["label"], num(r.get("pressure_Pa"))
            self.snaps.setdefault(c, [])
            if lab not in self.snaps[c]:
                self.snaps[c].append(lab)
            self.cell[(c, lab, p)] = r
        self.cases = {g: [c for c in self.snaps if geometry_of(c) == g] for g in GEOMS}

    def get(self, case, label, p, col):
        r = self.cell.get((case, label, p))
        return num(r.get(col)) if r else math.nan

    def first(self, case):
        return self.snaps[case][0]

    def last(self, case):
        return self.snaps[case][-1]

    def ci(self, case, label, p, col):
        return (self.get(case, label, p, col + "_lo"), self.get(case, label, p, col + "_hi"))


def fmt(v, spec=".3f"):
    return format(v, spec) if finite(v) else "n/a"


def fmt_ci(r, ci):
    if not finite(r):
        return "n/a"
    if not finite(*ci):
        return f"{r:.3f} [no interval]"
    return f"{r:.3f} [{ci[0]:.3f}, {ci[1]:.3f}]"


def bold(v, why=""):
    return f"**{v}**" + (f" ({why})" if why else "")


def table(st):
    out = ["## Tables\n", seed_table(st), "### Every run: packings and k_eff (SiO2 in helium; k_eff by eq. 2-14, W/mK)\n",
           "Pearson coefficients over interior grains with their bootstrap 95 % interval.\n",
           "| case | snapshot | vibration / s | mean φ_V | mean S6 | k_eff 10 Pa | 10² Pa | 10³ Pa | 10⁴ Pa | 10⁵ Pa | α at 10 / 10⁵ Pa | r(S6,k_zz) 10⁵ Pa | r(S6,θ_z) 10⁵ Pa | r(φ_V,k_zz) 10⁵ Pa | ⟨k_zz⟩_V / k_eff(2-14) 10⁵ Pa |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for g in GEOMS:
        for c in st.cases[g]:
            for lab in st.snaps[c]:
                P = 1e5
                k = [fmt(st.get(c, lab, p, "k_eff_gradient"), ".4g") for p in PRESSURES]
                ratio = st.get(c, lab, P, "kzz_volume_mean") / st.get(c, lab, P, "k_eff_gradient")
                out.append(f"| {c} | {lab} | {fmt(st.get(c, lab, P, 'vibration_s'), 'g')} | "
                           f"{fmt(st.get(c, lab, P, 'mean_phi_V'), '.4f')} | {fmt(st.get(c, lab, P, 'mean_S6'))} | "
                           + " | ".join(k) + f" | {fmt(st.get(c, lab, 10, 'alpha_mean'), '.0f')} / "
                           f"{fmt(st.get(c, lab, P, 'alpha_mean'), '.1f')} | "
                           + " | ".join(fmt_ci(st.get(c, lab, P, col), st.ci(c, lab, P, col))
                                        for col in ("pearson_S6_kzz", "pearson_S6_theta_z", "pearson_phiV_kzz"))
                           + f" | {fmt(ratio)} |")
    return "\n".join(out) + "\n"


def pm(vs, spec):
    """'mean ± sd' over seeds ('mean' for one seed); n/a when any value is NaN."""
    m, sd = mean_sd(vs)
    if not finite(m):
        return "n/a"
    return format(m, spec) + (f" ± {format(sd, spec)}" if finite(sd) else "")


def seed_table(st):
    out = ["### Means over seeds (± sample standard deviation)\n",
           "S6 ≥ 8: share of interior grains with at least 8 ordered bonds; k_eff by eq. 2-14 in W/mK.\n",
           "| geometry | snapshot | seeds | mean φ_V | mean S6 | S6 ≥ 8 / % | k_eff 10 Pa | k_eff 10⁵ Pa |",
           "|---|---|---|---|---|---|---|---|"]
    for g in GEOMS:
        labels = []
        for c in st.cases[g]:
            labels += [l for l in st.snaps[c] if l not in labels]
        for lab in labels:
            cs = [c for c in st.cases[g] if lab in st.snaps[c]]
            col = lambda name, p=1e5, f=1.0: [f * st.get(c, lab, p, name) for c in cs]
            out.append(f"| {g} | {lab} | {len(cs)} | {pm(col('mean_phi_V'), '.4f')} | {pm(col('mean_S6'), '.2f')} | "
                       f"{pm(col('ordered_fraction', f=100.0), '.1f')} | {pm(col('k_eff_gradient', 10.0), '.4g')} | "
                       f"{pm(col('k_eff_gradient'), '.4g')} |")
    return "\n".join(out) + "\n\n"


S6_TARGET, ORDERED_TARGET, STEADY_TOLERANCE = 6.0, 0.5, 0.05


def coefficient_interval(st, cases, p, col, sign=1):
    """95 % interval of a last-snapshot coefficient of a geometry, times sign: one seed -> its
    bootstrap interval over grains; several -> the seeds' t interval of the mean."""
    if len(cases) == 1:
        c = cases[0]
        lo, hi = st.ci(c, st.last(c), p, col)
        return (sign * lo, sign * hi) if sign > 0 else (sign * hi, sign * lo)
    return seed_interval([st.get(c, st.last(c), p, col) * sign for c in cases])


def value_interval(vs):
    """The seeds' t interval of the mean; a single value is its own (degenerate) interval."""
    return (vs[0], vs[0]) if len(vs) == 1 else seed_interval(vs)


def last_doubling_change(st, c):
    """|S6(T) - S6(T/2)| / S6(T/2) for the last snapshot (T its vibration time); NaN without a T/2 snapshot."""
    labs = st.snaps[c]
    t = {l: st.get(c, l, 1e5, "vibration_s") for l in labs}
    T = t[labs[-1]]
    if not finite(T) or T <= 0:
        return math.nan
    half = [l for l in labs if finite(t[l]) and abs(2 * t[l] - T) <= 1e-6 * T]
    if not half:
        return math.nan
    a, b = st.get(c, half[0], 1e5, "mean_S6"), st.get(c, labs[-1], 1e5, "mean_S6")
    return abs(b - a) / a if finite(a, b) and a > 0 else math.nan


def ordering_claims(st):
    """The ordering targets: S6 >= 6 with half the interior grains at S6 >= 8 (D40, D50), D50 not
    below D30, and whether each run reached quasi-equilibrium (S6 within 5 % over the last doubling)."""
    lines, parts = [], []
    for g in ("D40_H60", "D50_H25"):
        s6 = [st.get(c, st.last(c), 1e5, "mean_S6") for c in st.cases[g]]
        fr = [st.get(c, st.last(c), 1e5, "ordered_fraction") for c in st.cases[g]]
        for a, b in zip(s6, fr):
            parts.append(value_verdict(a >= S6_TARGET and b >= ORDERED_TARGET, a, b))
        lines.append(f"{g} S6 {pm(s6, '.2f')}, S6 ≥ 8 {pm([100 * f for f in fr], '.1f')} %")
    if not st.cases["D40_H60"] or not st.cases["D50_H25"]:
        parts.append((NC, ""))
    out = [f"- **Ordered packings (last snapshot of D40 and D50: mean interior S6 ≥ {S6_TARGET:g} and at least "
           f"{100 * ORDERED_TARGET:.0f} % of the interior grains with S6 ≥ 8; every seed):** {bold(combine(parts))} — "
           + "; ".join(lines)]
    d50 = [st.get(c, st.last(c), 1e5, "mean_S6") for c in st.cases["D50_H25"]]
    d30 = [st.get(c, st.last(c), 1e5, "mean_S6") for c in st.cases["D30_H75"]]
    if d50 and d30:
        # "at least as well": no only when D30's interval lies wholly above D50's (one seed: its value)
        v = stronger_verdict(value_interval(d30), value_interval(d50))
        verdict = (NC, "") if v[0] == NC else ((NO, "D30 higher, intervals disjoint") if v[0] == YES else (YES, ""))
    else:
        verdict = (NC, "")
    out.append(f"- **D50 orders at least as well as D30 (sec. 4.2):** {bold(*verdict)} — last snapshot mean S6: D50 "
               f"{pm(d50, '.2f')}, D30 {pm(d30, '.2f')} (seeds: mean ± sd; no only when the 95 % seed intervals "
               "(one seed: its value) are disjoint with D30 above)")
    text, steady, per_geom = [], [], []
    for g in GEOMS:
        mine = []
        for c in st.cases[g]:
            ch = last_doubling_change(st, c)
            T = st.get(c, st.last(c), 1e5, "vibration_s")
            ok = finite(ch) and ch < STEADY_TOLERANCE
            mine.append(value_verdict(ok, ch))
            text.append(f"{c} {'steady' if ok else 'not steady'} at {fmt(T, 'g')} s (S6 change over the last doubling "
                        f"{fmt(100 * ch if finite(ch) else ch, '.1f')} %)")
        steady += mine
        if mine:
            per_geom.append(f"{g} {bold(combine(mine))} ({sum(v[0] == YES for v in mine)} of {len(mine)})")
    out.append(f"- **Quasi-equilibrium reached (S6 changes by < {100 * STEADY_TOLERANCE:.0f} % over the last doubling of the "
               f"vibration time; runs stop there or at the cap):** {bold(combine(steady))}; per geometry "
               + ", ".join(per_geom) + " — " + "; ".join(text))
    return "\n".join(out) + "\n"


def claims(st):
    lines = []
    present = [g for g in GEOMS if st.cases[g]]
    if len(present) < len(GEOMS):
        lines.append(f"- **Vibration study:** {bold(NC)} — no rows for {', '.join(g for g in GEOMS if not st.cases[g])}.")
    # phi_V and S6 rise with vibration
    parts_p, parts_s, text, mono = [], [], [], {"phi": 0, "s6": 0}
    for g in present:
        for c in st.cases[g]:
            labs = st.snaps[c]
            for col, parts, key in (("mean_phi_V", parts_p, "phi"), ("mean_S6", parts_s, "s6")):
                vs = [st.get(c, l, 1e5, col) for l in labs]
                parts.append(value_verdict(vs[-1] > vs[0], vs[0], vs[-1]))
                mono[key] += finite(*vs) and all(b >= a for a, b in zip(vs, vs[1:]))
            phi = [st.get(c, l, 1e5, "mean_phi_V") for l in labs]
            s6 = [st.get(c, l, 1e5, "mean_S6") for l in labs]
            text.append(f"{c} φ_V {fmt(phi[0], '.4f')}→{fmt(phi[-1], '.4f')} ({fmt(pct_change(phi[0], phi[-1]), '+.2f')} %), "
                        f"S6 {fmt(s6[0])}→{fmt(s6[-1])} ({fmt(pct_change(s6[0], s6[-1]), '+.1f')} %)")
    n = sum(len(st.cases[g]) for g in present)
    lines.append(f"- **Mean φ_V rises with vibration (Fig. 5):** first → last {bold(combine(parts_p))}, monotonic in "
                 f"{mono['phi']} of {n} runs. **Mean S6 rises with vibration:** first → last {bold(combine(parts_s))}, "
                 f"monotonic in {mono['s6']} of {n} (the paper: monotonic in all) — " + "; ".join(text))
    # k_eff change with vibration: size per pressure, mean ± sd over seeds
    parts, text = [], []
    for g in present:
        cells = []
        for p in PRESSURES:
            ch = [pct_change(st.get(c, st.first(c), p, "k_eff_gradient"), st.get(c, st.last(c), p, "k_eff_gradient"))
                  for c in st.cases[g]]
            m, sd = mean_sd(ch)
            parts.append(value_verdict(all(x > 0 for x in ch), *ch))
            cells.append(f"{p:g} Pa {fmt(m, '+.1f')} %" + (f" ± {fmt(sd, '.1f')}" if len(ch) > 1 else ""))
        seeds = len(st.cases[g])
        text.append(f"{g} ({seeds} seed{'s' if seeds > 1 else ''}{', mean ± sd' if seeds > 1 else ', no spread'}): " + ", ".join(cells))
    lines.append(f"- **k_eff rises with vibration at every pressure (sec. 4.2):** {bold(combine(parts))} (every seed, "
                 f"every pressure) — k_eff (2-14), last vs first snapshot: " + "; ".join(text))
    # Pearson signs, D50 vs D30, phi_V highest
    for pp, fig in ((100.0, "9, α = 100"), (1e5, "10")):
        sk, stz, hi, text = [], [], [], []
        for g in present:
            for c in st.cases[g]:
                L = st.last(c)
                r1, c1 = st.get(c, L, pp, "pearson_S6_kzz"), st.ci(c, L, pp, "pearson_S6_kzz")
                r2, c2 = st.get(c, L, pp, "pearson_S6_theta_z"), st.ci(c, L, pp, "pearson_S6_theta_z")
                r3, c3 = st.get(c, L, pp, "pearson_phiV_kzz"), st.ci(c, L, pp, "pearson_phiV_kzz")
                sk.append(sign_verdict(*c1, +1))
                stz.append(sign_verdict(*c2, -1))
                # highest: above r(S6,k_zz) and above -r(S6,theta_z), intervals disjoint
                hi.append((combine([stronger_verdict(c3, c1), stronger_verdict(c3, (-c2[1], -c2[0]))]), ""))
                text.append(f"{c} r(S6,k_zz) = {fmt_ci(r1, c1)}, r(S6,θ_z) = {fmt_ci(r2, c2)}, r(φ_V,k_zz) = {fmt_ci(r3, c3)}")
        d30, d50 = st.cases.get("D30_H75", []), st.cases.get("D50_H25", [])
        if d30 and d50:
            strong = combine([stronger_verdict(coefficient_interval(st, d50, pp, col, sg),
                                               coefficient_interval(st, d30, pp, col, sg))
                              for col, sg in (("pearson_S6_kzz", 1), ("pearson_S6_theta_z", -1))])
        else:
            strong = NC
        alpha = st.get(st.cases["D40_H60"][0], st.last(st.cases["D40_H60"][0]), pp, "alpha_mean") if st.cases["D40_H60"] else math.nan
        lines.append(f"- **Pearson(S6, k_zz) > 0 and Pearson(S6, θ_z) < 0 at {pp:g} Pa (α ≈ {fmt(alpha, '.0f')}; Fig. {fig}):** "
                     f"{bold(combine(sk))} / {bold(combine(stz))}; **stronger for D50 than D30:** {bold(strong)}; "
                     f"**(φ_V, k_zz) the highest:** {bold(combine(hi))} — last snapshot, interior grains, r [95 % interval]: "
                     + "; ".join(text))
    # lower alpha strengthens (S6, k_zz)
    parts, text = [], []
    for g in present:
        for c in st.cases[g]:
            L = st.last(c)
            parts.append(stronger_verdict(st.ci(c, L, 1e5, "pearson_S6_kzz"), st.ci(c, L, 10, "pearson_S6_kzz")))
            text.append(f"{c} {fmt_ci(st.get(c, L, 10, 'pearson_S6_kzz'), st.ci(c, L, 10, 'pearson_S6_kzz'))} at 10 Pa → "
                        f"{fmt_ci(st.get(c, L, 1e5, 'pearson_S6_kzz'), st.ci(c, L, 1e5, 'pearson_S6_kzz'))} at 10⁵ Pa")
    lines.append(f"- **Lower α enhances the (S6, k_zz) correlation (Fig. 10):** {bold(combine(parts))} (intervals disjoint) — "
                 + "; ".join(text))
    # anisotropy theta_z falls
    parts, text = [], []
    for g in present:
        for c in st.cases[g]:
            a, b = st.get(c, st.first(c), 1e5, "mean_theta_z"), st.get(c, st.last(c), 1e5, "mean_theta_z")
            parts.append(value_verdict(b < a, a, b))
            text.append(f"{c} {fmt(a, '.4f')}→{fmt(b, '.4f')} rad ({fmt(pct_change(a, b), '+.1f')} %)")
    lines.append(f"- **Ordering decreases the anisotropy θ_z (sec. 4.3, conclusion):** {bold(combine(parts))} — mean θ_z over "
                 "interior grains at 10⁵ Pa, first → last snapshot (means without intervals): " + "; ".join(text))
    # Fig 7: prominence shifts from phi_V (large alpha) to S6 (small alpha), pooled over snapshots
    xs, ys, k10, k5 = [], [], [], []
    for g in present:
        for c in st.cases[g]:
            for l in st.snaps[c]:
                xs.append(st.get(c, l, 1e5, "mean_phi_V")); ys.append(st.get(c, l, 1e5, "mean_S6"))
                k10.append(st.get(c, l, 10, "k_eff_gradient")); k5.append(st.get(c, l, 1e5, "k_eff_gradient"))

    def shift(idx):
        X = [xs[i] for i in idx]; Y = [ys[i] for i in idx]; A = [k10[i] for i in idx]; B = [k5[i] for i in idx]
        return (pearson(X, A) - pearson(Y, A)) - (pearson(X, B) - pearson(Y, B))
    m = len(xs)
    d = shift(list(range(m))) if m >= 3 else math.nan
    ci = bootstrap(shift, m) if m >= 3 and finite(d) else (math.nan, math.nan)
    v = sign_verdict(ci[0], ci[1], +1)
    lines.append(f"- **Prominence shifts from packing fraction (large α) to order (small α) (Fig. 7b–e):** {bold(*v)} — pooled over "
                 f"{m} snapshots, r(k_eff, φ_V) = {fmt(pearson(xs, k10))} at 10 Pa and {fmt(pearson(xs, k5))} at 10⁵ Pa; "
                 f"r(k_eff, S6) = {fmt(pearson(ys, k10))} at 10 Pa and {fmt(pearson(ys, k5))} at 10⁵ Pa; the shift "
                 f"[r(φ_V) − r(S6)] at 10 Pa minus at 10⁵ Pa = {fmt_ci(d, ci)} (bootstrap over snapshots).")
    # consistency
    text = []
    for g in present:
        for c in st.cases[g]:
            L = st.last(c)
            text.append(f"{c} {fmt(st.get(c, L, 1e5, 'kzz_volume_mean') / st.get(c, L, 1e5, 'k_eff_gradient'))}")
    lines.append("- **⟨k_zz⟩_V is close to k_eff (eq. 4-1 consistency):** ratio ⟨k_zz⟩_V / k_eff(2-14) at 10⁵ Pa, last "
                 "snapshot: " + "; ".join(text))
    # H_flow has no clear relation with local structure
    parts, text = [], []
    for g in present:
        for c in st.cases[g]:
            L = st.last(c)
            h, k = st.ci(c, L, 1e5, "pearson_S6_Hflow"), st.ci(c, L, 1e5, "pearson_S6_kzz")
            if not finite(*h, *k):
                parts.append((NC, ""))
            else:
                small = -0.2 < h[0] and h[1] < 0.2
                weaker = max(abs(h[0]), abs(h[1])) < (k[0] if k[0] > 0 else -k[1] if k[1] < 0 else 0)
                parts.append((YES, "") if small and weaker else (NO, ""))
            text.append(f"{c} r(S6,H_flow) = {fmt_ci(st.get(c, L, 1e5, 'pearson_S6_Hflow'), h)} vs r(S6,k_zz) = "
                        f"{fmt_ci(st.get(c, L, 1e5, 'pearson_S6_kzz'), k)}")
    lines.append(f"- **H_flow has no clear relation with the local structure (Fig. 8, conclusion):** {bold(combine(parts))} — last "
                 "snapshot, interior grains, 10⁵ Pa (criterion: the interval of r(S6,H_flow) inside (−0.2, 0.2) and below "
                 "that of |r(S6,k_zz)|): " + "; ".join(text))
    return ordering_claims(st) + "\n".join(lines) + "\n"


T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228]


def seed_interval(vs):
    """95 % interval of the mean over seeds: mean ± t(0.975, n-1) sd / sqrt(n); NaN for n < 2 or n > 11."""
    m, sd = mean_sd(vs)
    if not finite(m, sd) or len(vs) - 1 > len(T975):
        return (math.nan, math.nan)
    h = T975[len(vs) - 2] * sd / math.sqrt(len(vs))
    return (m - h, m + h)


def main(argv):
    if len(argv) != 4:
        sys.stderr.write("usage: claims.py VIBRATION.tsv TABLE.md CLAIMS.md\n")
        return 2
    rows = read_tsv(argv[1])
    need = {"case", "label", "pressure_Pa", "k_eff_gradient", "mean_phi_V", "mean_S6"}
    if not rows or not need <= set(rows[0]):
        sys.stderr.write(f"{argv[1]}: header: missing columns {sorted(need - set(rows[0] if rows else []))} "
                         "(fix: regenerate with gkpipe table)\n")
        return 2
    st = Study(rows)
    for path, text in ((argv[2], table(st)), (argv[3], claims(st))):
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
