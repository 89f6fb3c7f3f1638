"""`make install` (cmake --install): the module and its database land below the prefix and work there."""
import os
import subprocess
import sys

from conftest import BIN


def test_installed_module_imports_and_finds_its_database(tmp_path):
    subprocess.run(["cmake", "--install", str(BIN), "--prefix", str(tmp_path)], check=True, capture_output=True)
    site = tmp_path / f"lib/python3.{sys.version_info.minor}/dist-packages"
    assert list(site.glob("granular_keff*.so"))
    assert (tmp_path / "share/granular-keff/materials.toml").is_file()
    code = ("import granular_keff as gk, numpy as np; print(gk.__file__); print(gk.default_database()); "
            "d = gk.Domain.box(0, 3.998e-3, 0, 3.998e-3, 0, 1.998e-3); "
            "xy = np.array([[1e-3, 1e-3], [2.998e-3, 1e-3], [1e-3, 2.998e-3], [2.998e-3, 2.998e-3]]); "
            "s = gk.Snapshot(np.c_[xy, np.full(4, 0.999e-3)], np.full(4, 1e-3), d); "
            "print(gk.solve(s, {'model.contact_radius': 'overlap'})[0].k_eff_flux)")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                          env=dict(env, PYTHONPATH=str(site)), cwd=tmp_path)
    module, database, k = done.stdout.split()
    assert module.startswith(str(site)) and database == str(tmp_path / "share/granular-keff")
    assert float(k) > 0
