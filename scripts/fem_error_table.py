#!/usr/bin/env python3
"""How far is the network from the continuum? (issue 19)

For each periodic lattice (SC, BCC, FCC; necks a/r and gaps h/r) and each alpha = k_s / k_g
(and vacuum for necks): the continuum K from `thermal-fem cell` (mirror cell, refined until K
changes by less than the tolerance) against `thermal tensor` on the same lattice with the same
gas (k_g fixed, no Smoluchowski, lens contact radius) for each network model, with the
Hashin-Shtrikman bounds of the FEM's solid fraction beside every row.

Random cells (--no-random leaves them out): `packer cell` jams 20 grains in a fully periodic box at
five frictions and two seeds (packing fractions 0.56-0.66, five of them in 0.58-0.64; column seed), `--meshable` moves radii so every pair is a neck >= 0.05 r_ij or a gap >=
0.02 r_ij; the FEM takes the cell (periodic route, HXT mesher, straight-sided P2: gmsh's Delaunay
mesher stalls on these cells and its high-order optimiser does not finish their curved meshes;
the facets lose ~1 % of the solid, recorded as phi_fem beside phi_geometry; the three diagonal
entries, two meshes from scale 2) and
the network its 2 x 2 x 2 tiling (`packer tile`: the same medium, in a box long enough for the
neighbour search). Their rows compare the mean of K's diagonal.

usage: fem_error_table.py --bin BUILD --out DIR [--chi-table FILE] [--unit-table FILE] [--no-random] [--quick]
Writes DIR/error_table.tsv and keeps each case's files in DIR/cases/ (an existing FEM result
made by the same command is reused).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

RADIUS = 1e-3  # m; every length of the table is / r
CELLS = {"sc": 5, "bcc": 4, "fcc": 4}  # lattice cells per axis: the network needs > 2 search radii
NECKS = [0.02, 0.05, 0.1]
GAPS = [0.001, 0.01, 0.1]
ALPHAS = [4, 10, 100, 1000]
TOLERANCE = 5e-3
VACUUM_PLOT_ALPHA = 1e5  # where the figure draws the vacuum
MAX_LEVELS = 2
# Random periodic cells (lattice "random", contact "friction", ratio = the DEM friction).
# (DEM friction, seed): packing fractions (after --meshable) 0.661, 0.630, 0.609, 0.567, 0.564 for
# seed 1 and 0.637, 0.607, 0.592 for seed 3 (20-grain cells are noisy): five in the 0.58-0.64
RANDOM_CELLS = [(0.0, 1), (0.05, 1), (0.1, 1), (0.3, 1), (1.0, 1), (0.05, 3), (0.1, 3), (0.15, 3)]
RANDOM_GRAINS = 20
RANDOM_OVERLAP = 1e-3  # mean pair overlap / d at which the DEM compression stops
RANDOM_MESHABLE = "0.05,0.02"  # smallest neck a / r_ij, smallest gap h / r_ij
RANDOM_SCALE = 2.0  # first mesh of a random cell (surface elements at most 0.2 r at any scale)
SCALE = 1.5  # first mesh; the second is 0.75x finer


def surface_gap(spec):
    """Surface gap (m) of nearest neighbours: a neck of radius a (centre distance 2 sqrt(r^2 - a^2)) or a gap h."""
    kind, ratio = spec
    if kind == "neck":
        return 2 * RADIUS * math.sqrt(1 - ratio * ratio) - 2 * RADIUS
    return ratio * RADIUS


def run(cmd, log):
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"fem_error_table: command failed (exit {r.returncode}), see {log}: {' '.join(cmd)}")


def run_fem(cmd, log):
    """The FEM command; False (logged) when it fails, e.g. a cell gmsh cannot mesh at the table's settings."""
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        return subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT).returncode == 0


def reusable(fem_json, fem_cmd):
    """The FEM result of an earlier run of the same command (arguments after the executable), or None."""
    try:
        with open(fem_json) as f:
            fem = json.load(f)
    except (OSError, ValueError):
        return None
    return fem if fem["provenance"]["command"].split()[1:] == fem_cmd[1:] else None


def network_models(chi_table, unit_table):
    models = [("paper", ["model.chi=paper"])]
    if chi_table:
        models.append(("chi_fem", ["model.chi=fem", f"model.chi_table={chi_table}"]))
    if unit_table:
        models.append(("partitioned", ["model.name=partitioned-bob", f"model.unit_table={unit_table}"]))
    return models


def network_k(binary, cell, alpha, sets, out, log):
    cmd = [os.path.join(binary, "thermal", "thermal"), "tensor", cell, "--out", out, "--quiet"]
    common = ["material.k_s=1.0", "model.smoluchowski=false", "model.contact_radius=lens", "packing.max_overlap=0.1"]
    gas = ["gas.name=vacuum"] if alpha == "vacuum" else [f"gas.conductivity={1.0 / alpha!r}"]
    for s in common + gas + sets:
        cmd += ["--set", s]
    run(cmd, log)
    with open(os.path.splitext(out)[0] + ".json") as f:
        K = json.load(f)["tensors"][0]["K"]
    return (K[0][0] + K[1][1] + K[2][2]) / 3


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="build directory")
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--chi-table", default="", help="thermal chi-table file: adds the chi = fem network")
    ap.add_argument("--unit-table", default="", help="FEM unit table for partitioned-bob (default: none, model left out)")
    ap.add_argument("--lattices", default="sc,bcc,fcc")
    ap.add_argument("--quick", action="store_true", help="one neck and one gap per lattice, one random cell (a smoke run)")
    ap.add_argument("--no-random", dest="random", action="store_false",
                    help="lattices only (the eight random periodic cells of packer cell take ~1.3 h of the ~1.5 h)")
    ap.add_argument("--only-existing", action="store_true", help="tabulate only the cases whose FEM result exists")
    a = ap.parse_args()
    if a.chi_table and not os.path.exists(a.chi_table):
        sys.exit(f"fem_error_table: --chi-table {a.chi_table} does not exist (make chi makes it)")
    lattices = a.lattices.split(",")
    for k in lattices:
        if k not in CELLS:
            sys.exit(f"fem_error_table: --lattices: unknown lattice '{k}' (fix: sc, bcc or fcc)")
    specs = [("neck", r) for r in NECKS] + [("gap", h) for h in GAPS]
    if a.quick:
        specs = [("neck", 0.05), ("gap", 0.01)]
    os.makedirs(os.path.join(a.out, "cases"), exist_ok=True)
    log = os.path.join(a.out, "fem_error_table.log")
    if a.unit_table and not os.path.exists(a.unit_table):
        sys.exit(f"fem_error_table: --unit-table {a.unit_table} does not exist (configs/unit_table.h5 ships with the code)")
    models = network_models(a.chi_table, a.unit_table)
    rows = []
    failed = []
    cases = [(k, s, 0) for k in lattices for s in specs]  # (lattice, contact, DEM seed of a random cell)
    if a.random:
        cases += [("random", ("friction", mu), seed) for mu, seed in (RANDOM_CELLS[1:2] if a.quick else RANDOM_CELLS)]
    t0 = time.time()
    packer = os.path.join(a.bin, "packer", "packer")
    for n, (kind, spec, seed) in enumerate(cases):
        name = f"{kind}_{spec[0]}_{spec[1]:g}" + (f"_seed{seed}" if seed > 1 else "")
        base = os.path.join(a.out, "cases", name)
        cell = base + ".h5"
        fem_args = ["--tolerance", repr(TOLERANCE), "--max-levels", str(MAX_LEVELS), "--scale", repr(SCALE)]
        if kind == "random":
            # The FEM meshes the cell (last snapshot: meshable); the network takes its tiling.
            if not os.path.exists(cell):
                run([packer, "cell", "--count", str(RANDOM_GRAINS), "--friction", repr(spec[1]), "--seed", str(seed),
                     "--overlap", repr(RANDOM_OVERLAP), "--meshable", RANDOM_MESHABLE, "--radius", repr(RADIUS),
                     "--out", cell], log)
            network_cell = base + ".tiled.h5"
            if not os.path.exists(network_cell):
                run([packer, "tile", cell, "--n", "2,2,2", "--out", network_cell], log)
            alphas = ALPHAS + ["vacuum"]
            fem_args = ["--tolerance", repr(TOLERANCE), "--max-levels", str(MAX_LEVELS), "--scale", repr(RANDOM_SCALE),
                        "--method", "periodic", "--axes", "xyz", "--mesher", "hxt", "--geometry", "straight"]
        else:
            gap = surface_gap(spec)
            c = CELLS[kind]
            run([packer, "lattice", "--periodic", "--kind", kind, "--radius", repr(RADIUS),
                 "--n", f"{c},{c},{c}", "--gap", repr(gap), "--max-overlap", "0.1", "--out", cell], log)
            network_cell = cell
            alphas = ALPHAS + (["vacuum"] if spec[0] == "neck" else [])
            fem_args += ["--axes", "z"]
        fem_json = base + ".fem.json"
        fem_cmd = [os.path.join(a.bin, "thermal", "thermal-fem"), "cell", cell,
                   "--alphas", ",".join(str(x) for x in alphas)] + fem_args + ["--json", fem_json]
        # A lattice cell gmsh's Delaunay mesher cannot finish (its high-order optimiser fails on
        # the FCC cells with a/r = 0.1 and h/r = 0.01) gets HXT, gmsh's other 3-D mesher.
        # A random cell gets a second try of the same command: HXT aborted on one cell in ~10 runs
        # (heap corruption inside gmsh, not reproducible under gdb; the same cell then meshes).
        tries = [fem_cmd, fem_cmd] if "--mesher" in fem_cmd else [fem_cmd, fem_cmd[:-2] + ["--mesher", "hxt"] + fem_cmd[-2:]]
        fem = next((r for r in (reusable(fem_json, c) for c in tries) if r is not None), None)
        if fem is None and a.only_existing:
            print(f"[fem-table] {name}: no FEM result yet, left out (--only-existing)", file=sys.stderr)
            continue
        if fem is None:
            if not any(run_fem(c, log) for c in tries):
                print(f"[fem-table] {name}: the FEM failed (see {log}), left out of the table", file=sys.stderr)
                failed.append(name)
                continue
            with open(fem_json) as f:
                fem = json.load(f)
        mesher = "hxt" if "hxt" in fem["provenance"]["command"].split() else "delaunay"
        for res in fem["results"]:
            alpha = res["alpha"]
            K = res["K"]
            # Lattices: K_zz (cubic: isotropic); random cells: the mean of the diagonal.
            k_fem = (K[0][0] + K[1][1] + K[2][2]) / 3 if kind == "random" else K[2][2]
            row = {"lattice": kind, "contact": spec[0], "ratio": spec[1], "seed": seed, "alpha": alpha,
                   "alpha_plot": VACUUM_PLOT_ALPHA if alpha == "vacuum" else alpha,
                   "phi_fem": fem["solid_fraction"], "phi_geometry": fem.get("geometric_solid_fraction", math.nan),
                   "method": fem["method"], "mesher": mesher, "fem_K_over_ks": k_fem,
                   "fem_last_change": fem["last_change"], "fem_converged": int(fem["converged"]),
                   "hs_lower_over_ks": res["hashin_shtrikman_lower"], "hs_upper_over_ks": res["hashin_shtrikman_upper"]}
            for model, sets in models:
                k_net = network_k(a.bin, network_cell, alpha, sets, base + f".{model}.a{alpha}.h5", log)
                row[f"{model}_K_over_ks"] = k_net
                row[f"{model}_error_pct"] = 100 * (k_net / k_fem - 1)
                row[f"{model}_above_hs_upper"] = int(k_net > res["hashin_shtrikman_upper"])
            rows.append(row)
        done = n + 1
        eta = (time.time() - t0) / done * (len(cases) - done)
        print(f"[fem-table] {done}/{len(cases)} {name}: {time.time() - t0:.0f} s elapsed, ETA {eta:.0f} s", file=sys.stderr)
    cols = list(rows[0].keys())
    tmp = os.path.join(a.out, "error_table.tsv.tmp")
    with open(tmp, "w") as f:
        f.write("\t".join(cols) + "\n")
        for r in rows:
            f.write("\t".join(f"{r[c]:.6g}" if isinstance(r[c], float) else str(r[c]) for c in cols) + "\n")
    os.replace(tmp, os.path.join(a.out, "error_table.tsv"))
    worst = {m: max(abs(r[f"{m}_error_pct"]) for r in rows) for m, _ in models}
    above = {m: sum(r[f"{m}_above_hs_upper"] for r in rows) for m, _ in models}
    for m, _ in models:
        print(f"{m}: largest |error| {worst[m]:.1f} %, {above[m]} of {len(rows)} rows above the HS upper bound")
    with open(os.path.join(a.out, "fem_failed.txt"), "w") as f:
        f.write("".join(n + "\n" for n in failed))
    if failed:
        print(f"FEM failed, left out: {', '.join(failed)} (listed in fem_failed.txt)")


if __name__ == "__main__":
    main()
