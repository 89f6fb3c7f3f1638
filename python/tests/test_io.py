"""Domain, Snapshot, read_packing / write_packing, InputError, the views, import time, help()."""
import gc
import os
import pydoc
import subprocess
import sys

import numpy as np
import pytest

import granular_keff as gk
from conftest import cli


def jittered_block(n=5, r=1e-3, seed=7):
    """n^3 grains on a loose cubic grid with random offsets: every bit of the floats matters."""
    rng = np.random.default_rng(seed)
    a = 2.2 * r
    grid = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), -1).reshape(-1, 3)
    pos = (grid + 0.5) * a + rng.uniform(-0.04, 0.04, grid.shape) * r
    radii = r * (1 + rng.uniform(-0.02, 0.02, len(pos)))
    return pos, radii, gk.Domain.box(0, n * a, 0, n * a, 0, n * a)


def test_domain_constructors():
    b = gk.Domain.box(0, 1e-2, 0, 2e-2, 0, 3e-2)
    assert b.kind == "box" and b.periodic_axes == (False, False, False) and b.has_plates
    assert b.volume == pytest.approx(6e-6) and b.radius is None
    c = gk.Domain.cylinder(0.02, 0, 0.04, center=(1e-3, 2e-3))
    assert c.kind == "cylinder" and c.radius == 0.02 and c.center == (1e-3, 2e-3)
    lp = gk.Domain.laterally_periodic(0, 1, 0, 1, 0, 1)
    assert lp.kind == "periodic-box" and lp.periodic_axes == (True, True, False) and lp.has_plates
    p = gk.Domain.periodic(0, 1, 0, 1, 0, 1)
    assert p.periodic_axes == (True, True, True) and not p.has_plates
    assert np.array_equal(p.wrap([[1.25, -0.25, 0.5]]), [[0.25, 0.75, 0.5]])
    assert "cylinder" in repr(c)


@pytest.mark.parametrize("make, field", [
    (lambda: gk.Domain.box(1, 0, 0, 1, 0, 1), "container"),
    (lambda: gk.Domain.box(0, 1, 0, 1, 1, 0), "container/z_top"),
    (lambda: gk.Domain.cylinder(-1, 0, 1), "container/radius"),
    (lambda: gk.Domain.cylinder(float("nan"), 0, 1), "container/radius"),
    (lambda: gk.Domain.periodic(0, 1, 0, 1, 0, float("inf")), "container"),
])
def test_bad_domain_is_named(make, field):
    with pytest.raises(gk.InputError) as e:
        make()
    assert e.value.field == field


def test_snapshot_views_are_read_only_and_outlive_their_owner():
    pos, radii, dom = jittered_block()
    snap = gk.Snapshot(pos, radii, dom)
    p, r, ids = snap.positions, snap.radii, snap.ids
    assert p.shape == (len(radii), 3) and p.dtype == np.float64 and r.shape == (len(radii),)
    assert np.array_equal(ids, np.arange(1, len(radii) + 1))  # default ids 1..N
    for a in (p, r, ids):
        assert not a.flags.writeable
        with pytest.raises(ValueError):
            a[0] = 0
    pos[0, 0] = -1.0  # the snapshot holds a copy of the caller's arrays
    assert p[0, 0] != -1.0
    del snap
    gc.collect()
    assert np.array_equal(r, radii) and p[1, 2] == pos[1, 2]  # still valid after the Snapshot is gone
    assert snap_is_gone_but_domain_copy_lives(dom)


def snap_is_gone_but_domain_copy_lives(dom):
    s = gk.Snapshot(*jittered_block()[:2], dom)
    d = s.domain
    del s
    gc.collect()
    return d.volume == dom.volume


def test_round_trip_through_a_packing_file_is_bitwise(tmp_path):
    pos, radii, dom = jittered_block()
    ids = np.arange(100, 100 + len(radii))[::-1].copy()
    material = (np.arange(len(radii)) % 2).astype(np.int32)
    snap = gk.Snapshot(pos, radii, dom, ids=ids, material=material, label="jitter", sim_time=1.5,
                       dem_material="glass", youngs_modulus=5e6, poisson_ratio=0.24)
    path = tmp_path / "block.h5"
    gk.write_packing(path, snap, config_text="test", seed=3)
    assert (tmp_path / "block.xdmf").is_file()
    assert sorted(os.listdir(tmp_path)) == ["block.h5", "block.xdmf"]  # no temporary left
    back = gk.read_packing(path)
    assert back.positions.tobytes() == snap.positions.tobytes() == np.ascontiguousarray(pos).tobytes()
    assert back.radii.tobytes() == radii.tobytes()
    assert back.ids.tobytes() == ids.tobytes()
    assert back.material.tobytes() == material.tobytes()
    assert (back.label, back.sim_time, back.dem_material, back.youngs_modulus, back.poisson_ratio) == \
        ("jitter", 1.5, "glass", 5e6, 0.24)
    assert (back.domain.lower, back.domain.upper, back.domain.kind) == (dom.lower, dom.upper, dom.kind)
    assert back.source == str(path)
    # The CLIs read it too.
    assert "1 snapshot(s)" in cli("packer", "info", path)
    # Several snapshots, picked by index and label; a second write round-trips the first.
    again = tmp_path / "two.h5"
    gk.write_packing(again, [back, gk.Snapshot(pos + 1e-5, radii, dom, label="shifted")])
    assert gk.read_packing(again, 0).positions.tobytes() == snap.positions.tobytes()
    assert gk.read_packing(again, "shifted").label == "shifted"
    assert gk.read_packing(again, -1).label == "shifted"


def test_a_packer_file_round_trips_bitwise(d40, tmp_path):
    snap = gk.read_packing(d40)
    copy = tmp_path / "copy.h5"
    gk.write_packing(copy, snap, max_overlap=0.1)
    back = gk.read_packing(copy)
    for name in ("positions", "radii", "ids"):
        assert getattr(back, name).tobytes() == getattr(snap, name).tobytes()
    assert back.domain.radius == snap.domain.radius == 0.020
    assert (back.dem_material, back.youngs_modulus, back.poisson_ratio) == ("glass", 5e6, 0.24)


@pytest.mark.parametrize("change, field", [
    (lambda p, r: (p, np.where(np.arange(len(r)) == 3, np.nan, r)), "radius"),
    (lambda p, r: (p, np.where(np.arange(len(r)) == 3, -r, r)), "radius"),
    (lambda p, r: (p, np.zeros_like(r)), "radius"),
    (lambda p, r: (p[:, :2], r), "position"),
    (lambda p, r: (p.ravel(), r), "position"),
    (lambda p, r: (p, r[:, None]), "radius"),
    (lambda p, r: (p[:-1], r), "position"),
    (lambda p, r: (p, r * 1e3), "radius"),  # mm given as m
    (lambda p, r: (p + 1.0, r), "position"),  # outside the box
    (lambda p, r: (np.full(p.shape, np.inf), r), "position"),
    (lambda p, r: ("abc", r), "position"),
    (lambda p, r: (p, r[:0]), "radius"),
])
def test_bad_arrays_are_named(change, field):
    pos, radii, dom = jittered_block(3)
    p, r = change(pos, radii)
    with pytest.raises(gk.InputError) as e:
        gk.Snapshot(p, r, dom)
    assert isinstance(e.value, ValueError)
    assert e.value.field == field, str(e.value)
    assert e.value.problem and field in str(e.value)


@pytest.mark.parametrize("kwargs, field", [
    ({"ids": np.ones(27, dtype=int)}, "id"),
    ({"ids": np.arange(27) + 0.5}, "id"),
    ({"ids": np.arange(26)}, "id"),
    ({"material": -np.ones(27, dtype=int)}, "material"),
    ({"material": np.zeros(5, dtype=int)}, "material"),
    ({"poisson_ratio": 0.7}, "dem/poisson_ratio"),
    ({"sim_time": float("nan")}, "sim_time"),
])
def test_bad_snapshot_facts_are_named(kwargs, field):
    pos, radii, dom = jittered_block(3)
    with pytest.raises(gk.InputError) as e:
        gk.Snapshot(pos, radii, dom, **kwargs)
    assert e.value.field == field, str(e.value)


def test_files_that_are_not_packings(tmp_path):
    text = tmp_path / "notes.h5"
    text.write_text("not HDF5\n")
    with pytest.raises(gk.InputError) as e:
        gk.read_packing(text)
    assert e.value.file == str(text) and e.value.field == "/" and e.value.fix
    with pytest.raises(gk.InputError) as e:
        gk.read_packing(tmp_path / "missing.h5")
    assert e.value.file == str(tmp_path / "missing.h5")
    h5py = pytest.importorskip("h5py")
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f.attrs["format"] = "something-else"
    with pytest.raises(gk.InputError) as e:
        gk.read_packing(other)
    assert e.value.field == "/format"
    with pytest.raises(gk.InputError) as e:
        gk.read_packing(text, snapshot=-2)
    assert e.value.field == "snapshot"


def test_refused_writes_write_nothing(tmp_path, d40):
    pos, radii, dom = jittered_block(3)
    snap = gk.Snapshot(pos, radii, dom)
    with pytest.raises(gk.InputError) as e:
        gk.write_packing(tmp_path / "no_such_dir" / "x.h5", snap)
    assert e.value.field == "path"
    with pytest.raises(gk.InputError) as e:
        gk.write_packing(tmp_path, snap)  # a directory
    with pytest.raises(gk.InputError) as e:
        gk.write_packing(tmp_path / "x.h5", [snap, "not a snapshot"])
    assert e.value.field == "snapshot"
    with pytest.raises(gk.InputError) as e:
        gk.write_packing(tmp_path / "x.h5", snap, max_overlap=1.5)
    assert e.value.field == "max_overlap"
    # Overlapping grains beyond the limit, as `packer import` refuses them.
    tight = gk.Snapshot(pos * 0.8 + 0.1 * dom.upper[0], radii, dom)  # neighbours overlap by ~12 %
    with pytest.raises(gk.InputError):
        gk.write_packing(tmp_path / "x.h5", tight)
    assert os.listdir(tmp_path) == []
    # Writing over the packing the snapshot came from.
    before = d40.read_bytes()
    with pytest.raises(gk.InputError) as e:
        gk.write_packing(d40, gk.read_packing(d40), max_overlap=0.1)
    assert d40.read_bytes() == before


def test_input_error_is_a_value_error_with_parts():
    assert issubclass(gk.InputError, ValueError)
    with pytest.raises(ValueError) as e:
        gk.Snapshot([[0, 0, 0]] * 2, [1e-3, float("nan")], gk.Domain.box(-1, 1, -1, 1, -1, 1))
    err = e.value
    assert (err.file, err.field) == ("", "radius")
    assert "NaN" in err.problem and "row 1" in str(err)


def test_help_is_readable():
    text = pydoc.render_doc(gk, renderer=pydoc.plaintext)
    for name in ("Domain", "Snapshot", "read_packing", "write_packing", "solve", "tensor", "analyse_structure",
                 "InputError", "W/(m K)"):
        assert name in text
    for name in ("read_packing", "write_packing", "solve", "tensor", "analyse_structure"):
        assert len(getattr(gk, name).__doc__) > 200, name
    for cls in (gk.Domain, gk.Snapshot, gk.SolveResult, gk.TensorResult, gk.BulkTensor, gk.StructureResult):
        assert cls.__doc__
        for attr, value in vars(cls).items():
            if not attr.startswith("_") and isinstance(value, property):
                assert value.__doc__, f"{cls.__name__}.{attr}"


def test_import_time(capsys):
    """The issue asks for an import under 0.2 s: measured (best of 5), reported, asserted with margin."""
    code = "import time; t = time.perf_counter(); import granular_keff; print(time.perf_counter() - t)"
    times = [float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                                  env=os.environ).stdout) for _ in range(5)]
    with capsys.disabled():  # in the ctest log
        print(f"\nimport granular_keff: best {min(times):.3f} s, median {sorted(times)[2]:.3f} s (target 0.2 s)")
    assert min(times) < 1.0  # 5x the target: a loaded 2-core machine must not fail it
