#!/usr/bin/python3
"""Unit tests of scripts/claims.py: every verdict rule and statistic against hand values."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import claims as C  # noqa: E402

NAN = math.nan


class Verdicts(unittest.TestCase):
    def test_sign(self):
        self.assertEqual(C.sign_verdict(0.01, 0.2, +1), (C.YES, ""))
        self.assertEqual(C.sign_verdict(-0.01, 0.2, +1), (C.NO, "interval holds 0"))
        self.assertEqual(C.sign_verdict(-0.3, -0.1, +1), (C.NO, "opposite sign"))
        self.assertEqual(C.sign_verdict(-0.3, -0.1, -1), (C.YES, ""))
        self.assertEqual(C.sign_verdict(0.1, 0.3, -1), (C.NO, "opposite sign"))
        self.assertEqual(C.sign_verdict(NAN, 0.3, +1)[0], C.NC)
        self.assertEqual(C.sign_verdict(None, None, +1)[0], C.NC)

    def test_stronger(self):
        self.assertEqual(C.stronger_verdict((0.3, 0.4), (0.1, 0.29))[0], C.YES)
        self.assertEqual(C.stronger_verdict((0.3, 0.4), (0.1, 0.3))[0], C.NO)  # touching: not disjoint
        self.assertEqual(C.stronger_verdict((0.0, 0.1), (0.2, 0.3)), (C.NO, "reversed"))
        self.assertEqual(C.stronger_verdict((0.3, NAN), (0.1, 0.2))[0], C.NC)

    def test_combine(self):
        y, n, nc = (C.YES, ""), (C.NO, ""), (C.NC, "")
        self.assertEqual(C.combine([y, y]), C.YES)
        self.assertEqual(C.combine([y, nc]), C.NC)
        self.assertEqual(C.combine([nc, n, y]), C.NO)
        self.assertEqual(C.combine([]), C.NC)
        self.assertEqual(C.value_verdict(True, 1.0, NAN)[0], C.NC)


class Statistics(unittest.TestCase):
    def test_hand_values(self):
        self.assertAlmostEqual(C.pct_change(2.0, 2.5), 25.0)
        self.assertTrue(math.isnan(C.pct_change(0.0, 1.0)))
        m, sd = C.mean_sd([19.05, 30.95])
        self.assertAlmostEqual(m, 25.0)
        self.assertAlmostEqual(sd, 11.9 / math.sqrt(2))  # |a - b| / sqrt(2) for two values
        self.assertTrue(math.isnan(C.mean_sd([1.0])[1]))
        self.assertTrue(math.isnan(C.mean_sd([1.0, NAN])[0]))
        self.assertAlmostEqual(C.pearson([1, 2, 3, 4, 5], [2, 1, 4, 3, 5]), 0.8)
        self.assertTrue(math.isnan(C.pearson([1, 2, 3], [2, 2, 2])))
        lo, hi = C.seed_interval([1.0, 3.0])  # mean 2, sd sqrt(2), t(0.975, 1) = 12.706
        self.assertAlmostEqual(lo, 2 - 12.706 * 1.0)
        self.assertAlmostEqual(hi, 2 + 12.706 * 1.0)
        self.assertTrue(math.isnan(C.seed_interval([1.0])[0]))

    def test_bootstrap(self):
        x = list(range(50))
        y = [3 * v + 1 for v in x]
        lo, hi = C.bootstrap(lambda idx: C.pearson([x[i] for i in idx], [y[i] for i in idx]), len(x))
        self.assertAlmostEqual(lo, 1.0, places=12)
        self.assertAlmostEqual(hi, 1.0, places=12)
        self.assertTrue(math.isnan(C.bootstrap(lambda idx: NAN, 10)[0]))
        # y = x^2 over symmetric x: r = 0 exactly, the interval holds 0
        xs = list(range(-30, 31))
        ys = [v * v for v in xs]
        lo, hi = C.bootstrap(lambda idx: C.pearson([xs[i] for i in idx], [ys[i] for i in idx]), len(xs), resamples=500)
        self.assertLess(lo, 0.0)
        self.assertGreater(hi, 0.0)


class LibraryStatistics(unittest.TestCase):
    """Pearson and the bootstrap are numpy's and scipy's, not re-implemented (issue 21)."""

    def test_pearson_and_bootstrap_are_the_libraries(self):
        import numpy as np
        from scipy import stats
        x = [math.sin(1.3 * i) + 0.1 * i for i in range(40)]
        y = [math.cos(0.7 * i) + 0.05 * i * i for i in range(40)]
        self.assertAlmostEqual(C.pearson(x, y), stats.pearsonr(x, y)[0], places=13)

        def stat(idx):
            return C.pearson([x[i] for i in idx], [y[i] for i in idx])
        lo, hi = C.bootstrap(stat, len(x), resamples=300, seed=7)
        ref = stats.bootstrap((np.arange(len(x)),), lambda i: stat(i.tolist()), n_resamples=300, method="percentile",
                              vectorized=False, random_state=np.random.default_rng(7)).confidence_interval
        self.assertAlmostEqual(lo, ref.low, places=13)
        self.assertAlmostEqual(hi, ref.high, places=13)


def row(case, label, t, s6, frac, p=1e5, phi=0.62, k=0.1):
    return {"case": case, "label": label, "vibration_s": str(t), "pressure_Pa": str(p), "mean_S6": str(s6),
            "ordered_fraction": str(frac), "mean_phi_V": str(phi), "k_eff_gradient": str(k)}


class Ordering(unittest.TestCase):
    def test_last_doubling_change(self):
        st = C.Study([row("D40_H60_seed1", "compressed", 0, 1.0, 0.0), row("D40_H60_seed1", "v4", 4, 5.0, 0.3),
                      row("D40_H60_seed1", "v8", 8, 5.2, 0.4)])
        self.assertAlmostEqual(C.last_doubling_change(st, "D40_H60_seed1"), 0.04)
        st = C.Study([row("D40_H60_seed1", "compressed", 0, 1.0, 0.0), row("D40_H60_seed1", "v3", 3, 5.0, 0.3)])
        self.assertTrue(math.isnan(C.last_doubling_change(st, "D40_H60_seed1")))  # no snapshot at 1.5 s

    def test_targets(self):
        rows = []
        for n, (s6, fr) in enumerate([(6.5, 0.55), (6.1, 0.51)], 1):
            rows += [row(f"D40_H60_seed{n}", "v8", 8, 6.0, 0.5), row(f"D40_H60_seed{n}", "v16", 16, s6, fr)]
            rows += [row(f"D50_H25_seed{n}", "v8", 8, 6.0, 0.5), row(f"D50_H25_seed{n}", "v16", 16, s6 + 0.5, fr)]
            rows += [row(f"D30_H75_seed{n}", "v8", 8, 6.0, 0.5), row(f"D30_H75_seed{n}", "v16", 16, s6, fr)]
        text = C.ordering_claims(C.Study(rows))
        self.assertIn("with S6 ≥ 8; every seed):** **yes**", text)
        self.assertIn("D50 orders at least as well as D30 (sec. 4.2):** **yes**", text)
        self.assertIn("D40_H60 S6 6.30 ± 0.28", text)  # mean and sd of 6.5, 6.1
        # D40 S6 change 6.5 / 6.0 - 1 = 8.3 % over the last doubling: not steady
        self.assertIn("D40_H60_seed1 not steady at 16 s (S6 change over the last doubling 8.3 %)", text)
        # seed 2: 6.1 / 6.0 - 1 = 1.7 %, steady; D50 16.7 % and 10.0 %: neither
        self.assertIn("per geometry D30_H75 **no** (1 of 2), D40_H60 **no** (1 of 2), D50_H25 **no** (0 of 2) —", text)
        # one seed below half ordered: no
        rows[1] = row("D40_H60_seed1", "v16", 16, 6.5, 0.49)
        self.assertIn("every seed):** **no**", C.ordering_claims(C.Study(rows)))

    def test_d50_below_d30(self):
        rows = []
        for n, (a, b) in enumerate([(3.0, 6.0), (3.1, 6.1), (2.9, 5.9)], 1):
            rows += [row(f"D50_H25_seed{n}", "v16", 16, a, 0.1), row(f"D30_H75_seed{n}", "v16", 16, b, 0.5)]
        self.assertIn("as well as D30 (sec. 4.2):** **no** (D30 higher, intervals disjoint)", C.ordering_claims(C.Study(rows)))

    def test_nan_is_not_computed(self):
        rows = [row("D40_H60_seed1", "v16", 16, "nan", 0.6), row("D50_H25_seed1", "v16", 16, 7.0, 0.6)]
        self.assertIn("every seed):** **not computed**", C.ordering_claims(C.Study(rows)))


class SeedMeans(unittest.TestCase):
    def test_means_over_seeds(self):
        import seed_means as M
        rows = [row("D40_H60_seed1", "v8", 8, 5.0, 0.3, k=0.10), row("D40_H60_seed2", "v8", 8, 6.0, 0.5, k=0.12),
                row("D40_H60_seed2", "v16", 16, 7.0, 0.6, k=0.13)]
        for r in rows:
            for q in M.QUANTITIES:
                r.setdefault(q, "nan")
        out = M.seed_means(rows)
        self.assertEqual([(r["case"], r["label"], r["seeds"]) for r in out], [("D40_H60", "v8", "2"), ("D40_H60", "v16", "1")])
        self.assertAlmostEqual(out[0]["mean_S6"], 5.5)
        self.assertAlmostEqual(out[0]["mean_S6_sd"], math.sqrt(0.5))
        self.assertAlmostEqual(out[0]["k_eff_gradient"], 0.11)
        self.assertTrue(math.isnan(out[1]["mean_S6_sd"]))  # one seed: no spread
        self.assertTrue(math.isnan(out[0]["alpha_mean"]))


class ChiCompare(unittest.TestCase):
    def test_pairs_and_change(self):
        import chi_compare as X
        rows = []
        for n, (kp, kf) in enumerate([(0.10, 0.11), (0.20, 0.23)], 1):
            for p in C.PRESSURES:
                rows.append({"case": f"D40_H60_seed{n}", "label": "compressed", "pressure_Pa": str(p), "k_eff_gradient": str(kp)})
                rows.append({"case": f"D40_H60_seed{n}_chifem", "label": "compressed", "pressure_Pa": str(p),
                             "k_eff_gradient": str(kf)})
        data, labels = X.pairs(rows)
        self.assertEqual(labels, ["compressed"])
        self.assertEqual(len(data[("compressed", 1e5)]), 2)
        text = X.section(rows)
        # +10 % and +15 %: mean 12.5, sd 3.54; k means 0.15 -> 0.17
        self.assertIn("| compressed | 2 | 0.15 → 0.17 (+12.5 ± 3.5 %)", text)
        self.assertIn("100000 Pa +12.5 ± 3.5 %", text)


class MixedSeeds(unittest.TestCase):
    def test_one_d30_seed_against_three_d50(self):
        rows = [row("D30_H75_seed1", "v16", 16, 5.0, 0.3)]
        rows += [row(f"D50_H25_seed{n}", "v16", 16, v, 0.6) for n, v in enumerate([8.6, 8.7, 9.0], 1)]
        self.assertIn("as well as D30 (sec. 4.2):** **yes**", C.ordering_claims(C.Study(rows)))
        rows[0] = row("D30_H75_seed1", "v16", 16, 9.9, 0.7)  # above D50's seed interval [8.3, 9.2]
        self.assertIn("as well as D30 (sec. 4.2):** **no** (D30 higher", C.ordering_claims(C.Study(rows)))

    def test_coefficient_interval(self):
        r1 = dict(row("D30_H75_seed1", "v16", 16, 5.0, 0.3), pearson_S6_kzz="0.2", pearson_S6_kzz_lo="0.1",
                  pearson_S6_kzz_hi="0.3", pearson_S6_theta_z="-0.2", pearson_S6_theta_z_lo="-0.25",
                  pearson_S6_theta_z_hi="-0.15")
        st = C.Study([r1])
        self.assertEqual(C.coefficient_interval(st, ["D30_H75_seed1"], 1e5, "pearson_S6_kzz"), (0.1, 0.3))
        lo, hi = C.coefficient_interval(st, ["D30_H75_seed1"], 1e5, "pearson_S6_theta_z", -1)
        self.assertAlmostEqual(lo, 0.15)
        self.assertAlmostEqual(hi, 0.25)


if __name__ == "__main__":
    unittest.main()
