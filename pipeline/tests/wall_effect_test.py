#!/usr/bin/python3
"""Unit tests of scripts/wall_effect.py: the wall-effect interval and the K facts against hand
values, and the whole script on a synthetic study (two cylinder and two periodic seeds)."""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import wall_effect as W  # noqa: E402


class Interval(unittest.TestCase):
    def test_hand_value(self):
        # means 1.1 and 1.0 over 3 seeds each, sd 0.011 and 0.01: relative se
        # sqrt(0.01^2/3 + 0.01^2/3) = 0.0081650; t(0.975, 2) = 4.303; half width 4.303 x 0.0081650 x 1.1
        e, lo, hi = W.ratio_interval(1.1, 0.011, 3, 1.0, 0.01, 3)
        self.assertAlmostEqual(e, 10.0, places=10)
        h = 100 * 4.303 * math.sqrt(2 * 0.01 ** 2 / 3) * 1.1
        self.assertAlmostEqual(lo, 10.0 - h, places=10)
        self.assertAlmostEqual(hi, 10.0 + h, places=10)
        # The smaller seed count sets the degrees of freedom: 3 against 2 seeds uses t(0.975, 1).
        e2, lo2, _ = W.ratio_interval(1.1, 0.011, 3, 1.0, 0.01, 2)
        h2 = 100 * 12.706 * math.sqrt(0.01 ** 2 / 3 + 0.01 ** 2 / 2) * 1.1
        self.assertAlmostEqual(lo2, 10.0 - h2, places=10)

    def test_one_seed_has_no_interval(self):
        e, lo, hi = W.ratio_interval(0.9, math.nan, 1, 1.0, 0.01, 3)
        self.assertAlmostEqual(e, -10.0, places=10)
        self.assertTrue(math.isnan(lo) and math.isnan(hi))

    def test_k_facts(self):
        f = W.k_facts({"K_bulk": [[1.0, 0.01, 0], [0.01, 1.2, 0], [0, 0, 1.65]], "bulk_eigenvalues": [0.99, 1.2, 1.65],
                       "bulk_asymmetry": 1e-3, "K": [[0.95, 0, 0], [0, 1.1, 0], [0, 0, 1.5]]})
        self.assertAlmostEqual(f["K_lat"], 1.1)
        self.assertAlmostEqual(f["K_zz_over_lat"], 1.5)
        self.assertAlmostEqual(f["eigen_ratio"], 1.65 / 0.99)
        self.assertAlmostEqual(f["K_xx_whole_vs_bulk_pct"], -5.0)
        self.assertAlmostEqual(f["K_zz_whole_vs_bulk_pct"], 100 * (1.5 / 1.65 - 1))
        self.assertAlmostEqual(f["asymmetry"], 1e-3)

    def test_no_bulk_tensor_is_nan_not_the_whole_bed(self):
        f = W.k_facts({"K": [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]})
        self.assertTrue(all(math.isnan(v) for v in f.values()))


class WholeScript(unittest.TestCase):
    def test_synthetic_study(self):
        with tempfile.TemporaryDirectory() as d:
            hdr = ["case", "label", "vibration_s", "pressure_Pa"] + W.BED_QUANTITIES
            lines = ["\t".join(hdr)]
            # cylinder k = 0.9, 0.92; periodic k = 1.0, 1.02 (both at 1e5 Pa, two snapshots)
            for case, ks in (("D40_H60_seed1", 0.90), ("D40_H60_seed2", 0.92), ("P40_H60_seed1", 1.00), ("P40_H60_seed2", 1.02)):
                for label, t, bump in (("compressed", 0, 0.0), ("vibrated_16.00s", 16, 0.1)):
                    lines.append("\t".join([case, label, str(t), "100000", "1", "0.6", "0.1", "0.8", str(ks + bump)]))
            beds = os.path.join(d, "beds.tsv")
            with open(beds, "w") as f:
                f.write("\n".join(lines) + "\n")
            dirs = []
            for case in ("P40_H60_seed1", "P40_H60_seed2"):
                for s, label, kzz in (("s1", "compressed", 1.0), ("s2", "vibrated_16.00s", 1.2)):
                    sd = os.path.join(d, case, s)
                    os.makedirs(sd)
                    with open(os.path.join(sd, "snapshot.json"), "w") as f:
                        json.dump({"label": label}, f)
                    with open(os.path.join(sd, "conductivity.json"), "w") as f:
                        json.dump({"tensors": [{"pressure": 1e5, "K_bulk": [[1.0, 0, 0], [0, 1.0, 0], [0, 0, kzz]],
                                                "K": [[0.9, 0, 0], [0, 0.9, 0], [0, 0, 0.9 * kzz]],
                                                "bulk_eigenvalues": [1.0, 1.0, kzz], "bulk_asymmetry": 1e-3}]}, f)
                    dirs.append(sd)
            out, md = os.path.join(d, "w.tsv"), os.path.join(d, "w.md")
            r = subprocess.run([sys.executable, os.path.join(SCRIPTS, "wall_effect.py"), beds, out, md] + dirs,
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(out) as f:
                hdr_out = f.readline().rstrip("\n").split("\t")
                rows = [dict(zip(hdr_out, l.rstrip("\n").split("\t"))) for l in f]
            self.assertEqual([x["label"] for x in rows], ["compressed", "vibrated_16.00s"])
            self.assertAlmostEqual(float(rows[0]["wall_effect_pct"]), 100 * (0.91 / 1.01 - 1), places=9)
            self.assertAlmostEqual(float(rows[1]["K_zz_over_lat"]), 1.2, places=12)
            with open(md) as f:
                text = f.read()
            self.assertIn("wall effect on k_eff (2-14) at 100000 Pa, compressed: -9.9 %", text)
            self.assertIn("1.000 ± 0.000 (compressed) → 1.200 ± 0.000 (vibrated_16.00s)", text)
            # A table without periodic rows is refused with exit 2, naming the column.
            with open(beds, "w") as f:
                f.write("\n".join(l for l in lines if not l.startswith("P40")) + "\n")
            r = subprocess.run([sys.executable, os.path.join(SCRIPTS, "wall_effect.py"), beds, out, md] + dirs,
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 2)
            self.assertIn("case: needs rows of both", r.stderr)


if __name__ == "__main__":
    unittest.main()
