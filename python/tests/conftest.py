"""Shared fixtures: the CLIs of the same build, and the packings the tests compare on.

The packings: the D40 LIGGGHTS dump shipped in data/external (5000 grains, imported into a glass
cylinder as the demo's packing would be, max overlap 0.1), an FCC lattice from `packer lattice`,
and a fully periodic FCC cell from `packer lattice --periodic`.
"""
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("GK_SOURCE", Path(__file__).resolve().parents[2]))
BIN = Path(os.environ.get("GK_BIN", SOURCE / "build"))
D40_DUMP = SOURCE / "data/external/D40_glass_E5MPa_10kPa.dump"
D40_IMPORT = ["--cylinder", "0.020", "--z-bottom", "0", "--z-top", "0.0410900972", "--material", "glass",
              "--youngs-modulus", "5e6", "--poisson", "0.24", "--max-overlap", "0.1"]
PRESSURES = [10, 1000, 100000]
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
sys.path.insert(0, str(EXAMPLES))


def cli(stage, *args):
    """Runs build/<stage>/<stage> ARGS; returns stdout (the JSON line is its last line)."""
    exe = BIN / stage / stage
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    done = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, env=env)
    assert done.returncode == 0, f"{exe} {args}: exit {done.returncode}\n{done.stderr}"
    return done.stdout


def last_json(stdout):
    return json.loads(stdout.strip().splitlines()[-1])


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("packings")


@pytest.fixture(scope="session")
def d40(work):
    out = work / "d40.h5"
    cli("packer", "import", D40_DUMP, *D40_IMPORT, "--out", out)
    return out


@pytest.fixture(scope="session")
def fcc(work):
    out = work / "fcc.h5"
    cli("packer", "lattice", "--kind", "fcc", "--n", "3,3,4", "--radius", "1e-3", "--gap", "-2e-6",
        "--plate-gap", "-2e-6", "--out", out)
    return out


@pytest.fixture(scope="session")
def fcc_periodic(work):
    out = work / "fcc_periodic.h5"
    cli("packer", "lattice", "--kind", "fcc", "--n", "3,3,3", "--radius", "1e-3", "--gap", "-2e-6", "--periodic",
        "--out", out)
    return out


def ticks_while_running(work):
    """Runs work() in a second thread and counts how often this thread ran meanwhile (1 ms sleeps):
    0 when work() holds the GIL throughout. Returns (ticks, seconds work() took)."""
    span, ticks = {}, []

    def timed():
        span["start"] = time.perf_counter()
        work()
        span["end"] = time.perf_counter()

    t = threading.Thread(target=timed)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    inside = [x for x in ticks if span["start"] + 0.01 < x < span["end"] - 0.01]
    return len(inside), span["end"] - span["start"]
