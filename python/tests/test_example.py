"""The docs' notebook-style example runs as written and makes its figures."""
import os
import subprocess
import sys

import pytest


def test_python_example_runs_and_writes_its_figures(source_dir, tmp_path):
    pytest.importorskip("matplotlib")
    script = os.path.join(source_dir, "docs", "examples", "python_example.py")
    r = subprocess.run([sys.executable, script, str(tmp_path)], cwd=source_dir, capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, r.stderr
    for name in ("time_history", "phase_plane", "frequencies_vs_wob", "peak_force_vs_wob"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    assert "mode 1:" in r.stdout  # the numbers themselves are checked in test_api.py and test_sweep.py
