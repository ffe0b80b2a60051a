"""`cmake --install` puts the package where the system Python finds it."""
import os
import subprocess
import sys

import pytest


def test_installed_package_imports_in_a_fresh_system_python(tmp_path):
    build = os.environ.get("DRILLBOND_BINARY_DIR")
    site_dir = os.environ.get("DRILLBOND_PYTHON_INSTALL_DIR")
    if not build or not site_dir:
        pytest.skip("run through ctest (needs DRILLBOND_BINARY_DIR and DRILLBOND_PYTHON_INSTALL_DIR)")
    # With the default prefix /usr/local the folder is on the system Python's own sys.path.
    system_sites = subprocess.run(["/usr/bin/python3", "-c", "import site; print('\\n'.join(site.getsitepackages()))"],
                                  capture_output=True, text=True, check=True).stdout.split()
    assert os.path.join("/usr/local", site_dir) in system_sites
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", prefix], capture_output=True, text=True, check=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(prefix / site_dir)
    code = ("import drillbond; m = drillbond.load('<model name=\"c\"><element id=\"s\" type=\"Sf\" value=\"2\"/>"
            "<element id=\"c\" type=\"C\" compliance=\"1\" q0=\"0\"/><bond from=\"s\" to=\"c\"/>"
            "<probe name=\"q\" element=\"c\" quantity=\"state\"/></model>'); r = m.simulate(t_end=1.5, dt_out=0.5);"
            "print(drillbond.__file__); print(r['q'][-1])")
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    where, q_end = r.stdout.split()
    assert where.startswith(str(prefix))
    assert float(q_end) == pytest.approx(3.0, rel=1e-9)  # a constant flow of 2 into C for 1.5 s: q = 3
