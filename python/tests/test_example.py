"""The README's example runs: an FCC block built in numpy, a pressure sweep, a k_eff(P) figure."""
import os
import subprocess
import sys

from conftest import EXAMPLES


def test_example_runs_and_plots(tmp_path):
    done = subprocess.run([sys.executable, str(EXAMPLES / "fcc_pressure_sweep.py"), "--out", str(tmp_path),
                           "--cells", "3", "3", "4"],
                          capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("144 grains")
    rows = [line.split() for line in lines[2:13]]
    k = [float(row[2]) for row in rows]
    assert len(k) == 11 and k == sorted(k)  # k_eff grows with the gas pressure
    assert (tmp_path / "fcc_keff_pressure.png").stat().st_size > 10000
    assert (tmp_path / "fcc.h5").is_file() and (tmp_path / "fcc.xdmf").is_file()
