"""Shared fixtures: the CLI binary and the source tree, as ctest passes them (python/CMakeLists.txt)."""
import os
import shutil
import subprocess

import pytest

MASS_SPRING = """<model name="ms">
  <parameter name="K" value="100" unit="N/m"/>
  <parameter name="M" value="2" unit="kg"/>
  <element id="m" type="I" inertance="M" p0="0.1"/>
  <element id="k" type="C" compliance="1/K" q0="0"/>
  <element id="j" type="1"/>
  <bond from="j" to="m"/> <bond from="j" to="k"/>
  <probe name="x" element="k" quantity="state" unit="m"/>
  <simulation t_end="1" dt_out="0.01" integrator="dopri5" accuracy="1e-10"/>
</model>
"""


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("DRILLBOND_CLI") or shutil.which("drillbond")
    if not path:
        pytest.skip("no drillbond CLI (set DRILLBOND_CLI)")
    return path


@pytest.fixture(scope="session")
def source_dir():
    return os.environ.get("DRILLBOND_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture
def mass_spring(tmp_path):
    path = tmp_path / "ms.xml"
    path.write_text(MASS_SPRING)
    return path


def run_cli(cli, *args, check=True):
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=120)
    if check and r.returncode != 0:
        raise AssertionError(f"drillbond {' '.join(map(str, args))} exited {r.returncode}:\n{r.stderr}")
    return r
