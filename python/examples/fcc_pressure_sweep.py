#!/usr/bin/python3
"""k_eff(P) of an FCC block of SiO2 spheres in helium, built in numpy, solved with granular_keff.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/fcc_pressure_sweep.py [--out DIR]

Prints one row per gas pressure and plots k_eff(P) to DIR/fcc_keff_pressure.png (matplotlib; the
plot is skipped, with a message, when matplotlib is missing). Also writes DIR/fcc.h5, which the
CLIs read: `build/thermal/thermal solve DIR/fcc.h5 --set model.contact_radius=overlap ...`
gives the same numbers.
"""
import argparse
from pathlib import Path

import numpy as np

import granular_keff as gk


def fcc_block(cells, radius, overlap, periodic=False):
    """FCC lattice of `cells` = (nx, ny, nz) unit cells between plates: neighbours overlap by
    `overlap` (m) and the outer grains press `overlap` / 2 into the plates. Walled: the outer
    grains touch the lateral walls. periodic=True: periodic along x and y, the box is the period."""
    a = (2 * radius - overlap) * np.sqrt(2)  # cube edge: nearest neighbours at a / sqrt(2)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    corner = np.stack(np.meshgrid(*[np.arange(n) for n in cells], indexing="ij"), -1).reshape(-1, 1, 3)
    sites = ((corner + basis) * a).reshape(-1, 3)
    lateral = a / 4 if periodic else radius
    positions = sites + [lateral, lateral, radius - overlap / 2]
    top = positions[:, 2].max() + radius - overlap / 2
    if periodic:
        domain = gk.Domain.laterally_periodic(0, cells[0] * a, 0, cells[1] * a, 0, top)
    else:
        upper = positions[:, :2].max(axis=0) + radius
        domain = gk.Domain.box(0, upper[0], 0, upper[1], 0, top)
    return gk.Snapshot(positions, np.full(len(positions), radius), domain, label="fcc")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("."), help="directory for fcc.h5 and the figure")
    parser.add_argument("--cells", type=int, nargs=3, default=(4, 4, 6), help="FCC unit cells along x y z")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    snap = fcc_block(args.cells, radius=1e-3, overlap=2e-6)
    print(f"{len(snap)} grains, packing fraction {snap.packing_fraction:.4f}, {snap.domain}")
    gk.write_packing(args.out / "fcc.h5", snap)

    pressures = np.logspace(0, 5, 11)  # Pa
    config = {"material.name": "SiO2", "gas.name": "helium", "model.contact_radius": "overlap"}
    results = gk.solve(snap, config, pressures=pressures)
    print(f"{'P/Pa':>10} {'alpha':>8} {'k_eff(2-13)':>12} {'k_eff(2-14)':>12} {'H_in/W':>10} {'max H_flow/W':>12}")
    for r in results:  # k_eff in W/(m K); per-grain arrays (r.heat_flow, r.temperature) are numpy
        print(f"{r.pressure:>10.4g} {r.alpha_mean:>8.4g} {r.k_eff_flux:>12.6g} {r.k_eff_gradient:>12.6g} "
              f"{r.heat_in:>10.4g} {r.heat_flow.max():>12.4g}")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: apt-get install python3-matplotlib): no plot")
        return
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.semilogx(pressures, [r.k_eff_flux for r in results], "o-", label="eq. 2-13 (plate heat flow)")
    ax.semilogx(pressures, [r.k_eff_gradient for r in results], "s--", label="eq. 2-14 (interior gradient)")
    ax.set_xlabel("helium pressure / Pa")
    ax.set_ylabel(r"$k_\mathrm{eff}$ / (W/(m K))")
    ax.set_title(f"FCC block of {len(snap)} SiO$_2$ spheres, r = 1 mm")
    ax.legend()
    fig.tight_layout()
    figure = args.out / "fcc_keff_pressure.png"
    fig.savefig(figure, dpi=120)
    print(f"figure: {figure}")


if __name__ == "__main__":
    main()
