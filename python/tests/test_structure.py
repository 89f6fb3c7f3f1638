"""analyse_structure against `structure analyse` on the same packings, bit for bit."""
import h5py
import numpy as np
import pytest

import granular_keff as gk
from conftest import cli, last_json, ticks_while_running

FIELDS = ("volume", "phi_V", "S6", "q6", "faces", "contacts", "gap_neighbours", "cell_flags")
FLAGS = ("interior", "near_wall")


def structure_cli(tmp_path, packing, *args):
    out = tmp_path / "structure.h5"
    summary = last_json(cli("structure", "analyse", packing, "--out", out, *args))
    with h5py.File(out, "r") as f:
        grains = {k: f[f"grains/{k}"][()] for k in FIELDS + FLAGS}
    return summary, grains


def assert_same(result, summary, grains):
    for key, value in result.globals.items():
        expect = summary[key]
        assert value == expect or (expect is None and np.isnan(value)), key
        assert getattr(result, key) == value or np.isnan(value)
    for k in FIELDS:
        a = getattr(result, k)
        assert a.dtype == grains[k].dtype and a.tobytes() == grains[k].tobytes(), k
    for k in FLAGS:
        assert np.array_equal(getattr(result, k), grains[k].astype(bool)), k


def test_structure_matches_the_cli_on_the_d40_packing(tmp_path, d40):
    summary, grains = structure_cli(tmp_path, d40, "--max-overlap", "0.1")
    r = gk.analyse_structure(gk.read_packing(d40), max_overlap=0.1)
    assert_same(r, summary, grains)
    assert r.grains == 5000 and 0.55 < r.mean_phi_V < 0.7 and r.grains_interior > 1000
    assert not r.phi_V.flags.writeable and r.interior.dtype == bool


def test_structure_matches_the_cli_on_a_lattice_with_options(tmp_path, fcc):
    summary, grains = structure_cli(tmp_path, fcc, "--threshold", "0.6", "--gap-epsilon", "0.3",
                                    "--wall-exclusion", "0.5", "--ordered-s6", "8")
    r = gk.analyse_structure(gk.read_packing(fcc), threshold=0.6, gap_epsilon=0.3, wall_exclusion=0.5, ordered_s6=8)
    assert_same(r, summary, grains)
    assert r.mean_S6 > 11 and r.ordered_fraction > 0.9  # FCC: nearly every bond ordered (fewer next to a plate)


def test_arrays_outlive_the_result(fcc):
    r = gk.analyse_structure(gk.read_packing(fcc))
    phi = r.phi_V
    expect = phi.copy()
    del r
    assert phi.tobytes() == expect.tobytes()


@pytest.mark.parametrize("options, field", [
    ({"threshold": 1.5}, "threshold"),
    ({"gap_epsilon": float("nan")}, "gap_epsilon"),
    ({"wall_exclusion": -1}, "wall_exclusion"),
    ({"max_overlap": 1}, "max_overlap"),
    ({"ordered_s6": 0}, "ordered_s6"),
    ({"wall_exclusion": 50}, "wall_exclusion"),  # no interior grain left
])
def test_bad_options_are_named(fcc, options, field):
    with pytest.raises(gk.InputError) as e:
        gk.analyse_structure(gk.read_packing(fcc), **options)
    assert e.value.field == field, str(e.value)


def test_overlaps_beyond_the_limit_are_refused(d40):
    with pytest.raises(gk.InputError) as e:
        gk.analyse_structure(gk.read_packing(d40))  # the D40 bed overlaps by up to 10 %, the default limit is 5 %
    assert e.value.file.endswith("d40.h5")


def test_the_voronoi_step_releases_the_gil(d40):
    snap = gk.read_packing(d40)
    ticks, seconds = ticks_while_running(lambda: gk.analyse_structure(snap, max_overlap=0.1))
    assert seconds > 0.05 and ticks > 5, (ticks, seconds)


def test_structure_matches_the_cli_on_a_periodic_cell(tmp_path, fcc_periodic):
    """CGAL's periodic triangulation (a cube): the cells' order must not follow heap addresses."""
    summary, grains = structure_cli(tmp_path, fcc_periodic)
    r = gk.analyse_structure(gk.read_packing(fcc_periodic))
    assert_same(r, summary, grains)
    assert r.grains_interior == r.grains == 108 and r.mean_phi_V == pytest.approx(r.container_packing_fraction)
