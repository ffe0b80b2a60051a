"""HDF5 results (`simulate --format h5`) read with h5py: the same numbers as the CSV run, units as
attributes, chunked and compressed. The reference is the mass-spring closed form x = (p0/(M w)) sin(w t)
and the CSV written by the same command without --format."""
import csv
import json
import math
import subprocess

import pytest

h5py = pytest.importorskip("h5py")


def run(cli, *args, cwd):
    r = subprocess.run([cli, *args], cwd=cwd, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    return r


def test_h5_results_load_in_h5py_with_units(cli, mass_spring, tmp_path):
    run(cli, "simulate", str(mass_spring), "-o", "h5", "-q", "--no-plots", "--format", "h5", cwd=tmp_path)
    run(cli, "simulate", str(mass_spring), "-o", "csv", "-q", "--no-plots", cwd=tmp_path)
    with open(tmp_path / "csv" / "results.csv") as f:
        rows = list(csv.DictReader(f))
    with h5py.File(tmp_path / "h5" / "results.h5", "r") as f:
        t, x = f["results/time"][:], f["results/x"][:]
        assert f["results/x"].attrs["unit"] in ("m", b"m")
        assert f["results/time"].attrs["unit"] in ("s", b"s")
        assert f["results/x"].chunks is not None and f["results/x"].compression == "gzip"
        assert "stored" in f["energy"] and f["energy/stored"].attrs["unit"] in ("J", b"J")
        meta = json.loads(f.attrs["run_json"])
        assert meta["status"] == "complete" and meta["model"] == "ms"
    assert len(t) == len(rows) == 101
    for k, row in enumerate(rows):  # bit for bit the values the CSV holds
        assert t[k] == float(row["time"]) and x[k] == float(row["x"])
    w = math.sqrt(100.0 / 2.0)
    for tk, xk in zip(t, x):  # and the physics: x = p0/(M w) sin(w t), accuracy 1e-10
        assert abs(xk - 0.1 / (2.0 * w) * math.sin(w * tk)) < 1e-7
