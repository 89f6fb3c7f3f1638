#!/usr/bin/env python3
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
        self.assertAlmostEqual(C.quantile([1, 2, 3, 4], 0.25), 1.75)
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


if __name__ == "__main__":
    unittest.main()
