#!/usr/bin/python3
"""scripts/model_compare.py on two synthetic vibration tables with known ratios and verdicts."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "model_compare.py")
PRESSURES = [10, 100, 1000, 10000, 100000]


def write_table(path, k_scale, rising=True):
    """One case, two snapshots; k_eff = k_scale * (1 + P / 1e5) * (1.2 on the vibrated snapshot if rising)."""
    cols = ["case", "label", "vibration_s", "pressure_Pa", "mean_S6", "ordered_fraction", "mean_phi_V", "k_eff_gradient",
            "alpha_mean"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f, delimiter="\t")
        w.writerow(cols)
        for label, t, s6, phi, up in (("compressed", 0, 1.0, 0.61, 1.0), ("vibrated_1.00s", 1, 2.0, 0.63, 1.2)):
            for p in PRESSURES:
                k = k_scale * (1 + p / 1e5) * (up if rising else 2 - up)
                w.writerow(["D40_H60_seed1", label, t, p, s6, 0.1, phi, repr(k), 1e5 / p])


class ModelCompare(unittest.TestCase):
    def run_compare(self, rising_b):
        d = tempfile.mkdtemp()
        a, b, out = os.path.join(d, "a.tsv"), os.path.join(d, "b.tsv"), os.path.join(d, "out.md")
        write_table(a, 1.0)
        write_table(b, 0.7, rising_b)
        r = subprocess.run([sys.executable, SCRIPT, a, b, out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            return f.read()

    def test_ratios_and_verdicts(self):
        text = self.run_compare(True)
        # every ratio is 0.7: both tables scale alike
        self.assertIn("10 Pa 0.700 … 0.700", text)
        self.assertIn("100000 Pa 0.700 … 0.700", text)
        self.assertIn("| k_eff rises with vibration at every pressure (sec. 4.2): | yes | yes |", text)

    def test_a_verdict_that_differs(self):
        text = self.run_compare(False)  # partitioned: k_eff falls with vibration
        self.assertIn("| k_eff rises with vibration at every pressure (sec. 4.2): | yes | no |", text)
        self.assertIn("10 Pa 0.467 … 0.700", text)  # vibrated: 0.7 * 0.8 / 1.2

    def test_missing_case_is_a_named_error(self):
        d = tempfile.mkdtemp()
        a, b = os.path.join(d, "a.tsv"), os.path.join(d, "b.tsv")
        write_table(a, 1.0)
        with open(b, "w") as f:
            f.write("case\tlabel\tvibration_s\tpressure_Pa\tmean_S6\tordered_fraction\tmean_phi_V\tk_eff_gradient\n")
            f.write("D50_H25_seed1\tcompressed\t0\t10\t1\t0.1\t0.6\t0.1\n")
        r = subprocess.run([sys.executable, SCRIPT, a, b, os.path.join(d, "o.md")], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no rows for D40_H60_seed1", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "o.md")))


if __name__ == "__main__":
    unittest.main()
