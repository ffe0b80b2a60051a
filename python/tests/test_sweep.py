"""drillbond.sweep() on local threads and on a real Dask LocalCluster (two worker processes over
loopback) against the CLI's sweep.csv and the mass-spring closed form f = sqrt(K/M) / 2 pi."""
import math
import os

import numpy as np
import pandas as pd
import pytest

import drillbond
from conftest import run_cli

K_VALUES = [100.0, 150.0, 200.0, 250.0, 300.0, 350.0, 400.0]
M_VALUES = [1.0, 2.0]


def cli_sweep(cli, model, out, *extra):
    run_cli(cli, "sweep", model, "--range", "K=100:400:7", "--range", "M=1:2:2", "-q", "--no-plots", "-j", "2",
            "-o", out, *extra)
    return out / "sweep.csv"


def check_closed_form(df):
    assert len(df) == 14
    for _, row in df.iterrows():
        p = int(row["point"])
        K, M = K_VALUES[p // 2], M_VALUES[p % 2]  # first range slowest
        assert (row["K"], row["M"]) == (K, M)
        assert row["f1_hz"] == pytest.approx(math.sqrt(K / M) / (2 * math.pi), rel=1e-9)
        assert row["kind1"] == "oscillatory"


def test_threads_sweep_equals_the_cli_sweep(cli, mass_spring, tmp_path):
    cli_csv = cli_sweep(cli, mass_spring, tmp_path / "cli")
    df = drillbond.sweep(mass_spring, ranges={"K": K_VALUES, "M": M_VALUES}, out=tmp_path / "py", threads=2)
    check_closed_form(df)
    pd.testing.assert_frame_equal(df, pd.read_csv(cli_csv, comment="#"))
    assert (tmp_path / "py" / "sweep.csv").read_text() == cli_csv.read_text()
    assert not (tmp_path / "py" / "sweep.partial.csv").exists()
    assert df.attrs["total_points"] == 14 and df.attrs["units"] == {"K": "N/m", "M": "kg"}


def test_a_partial_file_with_every_row_becomes_the_sweep_file(cli, mass_spring, tmp_path):
    # A run that wrote its last row but not sweep.csv (killed in between): rows in completion order.
    cli_csv = cli_sweep(cli, mass_spring, tmp_path / "cli")
    lines = cli_csv.read_text().splitlines()
    out = tmp_path / "out"
    out.mkdir()
    (out / "sweep.partial.csv").write_text("\n".join(lines[:2] + lines[2:][::-1]) + "\n")
    drillbond.sweep(mass_spring, ranges={"K": K_VALUES, "M": M_VALUES}, out=out)
    assert (out / "sweep.csv").read_text() == cli_csv.read_text()
    assert not (out / "sweep.partial.csv").exists()


def test_simulate_sweep_metrics_equal_the_cli(cli, mass_spring, tmp_path):
    run_cli(cli, "sweep", mass_spring, "--analysis", "simulate", "--range", "K=100:400:4", "--metric", "peak=max_abs(x)",
            "--metric", "last=final(x)", "-q", "-o", tmp_path / "cli")
    df = drillbond.sweep(mass_spring, ranges={"K": [100, 200, 300, 400]}, analysis="simulate",
                         metrics={"peak": "max_abs(x)", "last": "final(x)"})
    cli_df = pd.read_csv(tmp_path / "cli" / "sweep.csv", comment="#")
    assert list(df.columns) == list(cli_df.columns)
    cols = [c for c in df.columns if c != "wall_seconds"]  # timing differs from run to run
    pd.testing.assert_frame_equal(df[cols], cli_df[cols])
    # x(t) = (p0 / M) / w sin(w t), w = sqrt(K / M), p0 = 0.1, M = 2, at t = 1.
    w = np.sqrt(df["K"] / 2.0)
    np.testing.assert_allclose(df["last"], 0.05 / w * np.sin(w), rtol=0, atol=1e-7)


def test_bad_sweeps_fail_before_any_work(mass_spring):
    with pytest.raises(drillbond.ModelError, match="unknown parameter 'Q'"):
        drillbond.sweep(mass_spring, ranges={"Q": [1, 2]})
    with pytest.raises(ValueError, match="no column 'nope'"):
        drillbond.sweep(mass_spring, ranges={"K": [1, 2]}, analysis="simulate", metrics={"m": "max(nope)"})
    with pytest.raises(ValueError, match="unknown function"):
        drillbond.sweep(mass_spring, ranges={"K": [1, 2]}, analysis="simulate", metrics={"m": "maxx(x)"})


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, worker_dashboard_address=None)
    with cluster, distributed.Client(cluster) as c:
        yield c


def test_dask_sweep_equals_the_cli_sweep(cli, client, mass_spring, tmp_path):
    cli_csv = cli_sweep(cli, mass_spring, tmp_path / "cli")
    df = drillbond.sweep(mass_spring, ranges={"K": K_VALUES, "M": M_VALUES}, client=client, out=tmp_path / "dask",
                         chunk_size=3)
    check_closed_form(df)
    pd.testing.assert_frame_equal(df, pd.read_csv(cli_csv, comment="#"))
    assert (tmp_path / "dask" / "sweep.csv").read_text() == cli_csv.read_text()
    # 5 chunks of 3 points on two workers: a worker that took chunks parsed the model once for all.
    plans = client.run(lambda: len(__import__("drillbond._sweep").__dict__["_sweep"]._PLANS))
    assert len(plans) == 2 and all(n <= 1 for n in plans.values()) and sum(plans.values()) >= 1


def test_dask_failed_points_are_retried_and_reported(client, mass_spring, tmp_path):
    # M = -1 cannot be built (inertance must be > 0): tried 1 + retries times, then reported; the
    # other points are all there, in the partial file too.
    with pytest.raises(drillbond.SweepError) as e:
        drillbond.sweep(mass_spring, ranges={"M": [1, -1, 2]}, client=client, out=tmp_path, retries=2)
    err = e.value
    assert list(err.failures) == [1] and "inertance must be > 0" in err.failures[1]
    assert err.attempts == {1: 3}
    assert list(err.result["point"]) == [0, 2]
    np.testing.assert_allclose(err.result["f1_hz"], [math.sqrt(100 / 1) / (2 * math.pi), math.sqrt(100 / 2) / (2 * math.pi)],
                               rtol=1e-9)
    partial = (tmp_path / "sweep.partial.csv").read_text().splitlines()
    assert partial[0] == "# drillbond sweep: total_points=3"
    assert sorted(line.split(",")[0] for line in partial[2:]) == ["0", "2"]
    assert not (tmp_path / "sweep.csv").exists()


def test_dask_sweep_resumes_from_the_rows_already_written(cli, client, mass_spring, tmp_path):
    cli_csv = cli_sweep(cli, mass_spring, tmp_path / "cli")
    lines = cli_csv.read_text().splitlines()  # comment, header, 14 rows
    # An earlier run that wrote points 0..4, point 0 with a marker value it could not compute:
    # the resumed sweep must keep these rows and compute only points 5..13.
    marked = lines[2].split(",")
    marked[3] = "999"
    out = tmp_path / "resume"
    out.mkdir()
    (out / "sweep.partial.csv").write_text("\n".join([lines[0], lines[1], ",".join(marked)] + lines[3:7]) + "\n")
    df = drillbond.sweep(mass_spring, ranges={"K": K_VALUES, "M": M_VALUES}, client=client, out=out)
    assert df.loc[0, "f1_hz"] == 999
    expected = pd.read_csv(cli_csv, comment="#")
    pd.testing.assert_frame_equal(df.iloc[1:], expected.iloc[1:])
    assert (out / "sweep.csv").read_text().splitlines()[3:] == lines[3:]
    assert not (out / "sweep.partial.csv").exists()

    # A partial file of another sweep (another header) is refused, not mixed in.
    other = tmp_path / "other"
    other.mkdir()
    (other / "sweep.partial.csv").write_text(lines[0] + "\npoint,K,M,f1_hz\n0,1,1,1\n")
    with pytest.raises(ValueError, match="header differs"):
        drillbond.sweep(mass_spring, ranges={"K": K_VALUES, "M": M_VALUES}, client=client, out=other)


def test_ctrl_c_stops_a_local_sweep_and_a_rerun_resumes_it(mass_spring, tmp_path):
    # Points of about a second each (5000 s of an oscillator at accuracy 1e-12), one thread, one point
    # per chunk: SIGINT once the first row is in the partial file. The sweep must stop within a few
    # seconds with KeyboardInterrupt and keep the finished rows; the rerun computes only the others.
    import signal
    import subprocess
    import sys
    import textwrap
    import time

    model = tmp_path / "long.xml"
    model.write_text(mass_spring.read_text().replace('t_end="1" dt_out="0.01"', 't_end="5000" dt_out="1"')
                     .replace('accuracy="1e-10"', 'accuracy="1e-12"'))
    out = tmp_path / "out"
    script = textwrap.dedent(f"""
        import drillbond
        try:
            drillbond.sweep({str(model)!r}, ranges={{"K": [100, 120, 140, 160, 180, 200]}}, analysis="simulate",
                            threads=1, chunk_size=1, out={str(out)!r})
            print("finished")
        except KeyboardInterrupt:
            print("interrupted")
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    partial = out / "sweep.partial.csv"
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (partial.exists() and len(partial.read_text().splitlines()) >= 3):
            time.sleep(0.05)
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        stdout, _ = proc.communicate(timeout=30)
        assert time.monotonic() - sent < 5
        assert stdout.strip() == "interrupted"
    finally:
        proc.kill()
    done = [line.split(",")[0] for line in partial.read_text().splitlines()[2:]]
    assert 1 <= len(done) < 6
    assert not (out / "sweep.csv").exists()
    df = drillbond.sweep(model, ranges={"K": [100, 120, 140, 160, 180, 200]}, analysis="simulate", out=out)
    assert list(df["point"]) == list(range(6))
    # The amplitude is (p0 / M) / w = 0.05 / sqrt(K / 2) for every point, resumed or not; the largest
    # of 5001 samples one second apart comes within 1e-3 of it and never above it.
    amplitude = 0.05 / np.sqrt(df["K"] / 2)
    np.testing.assert_allclose(df["max_abs_x"], amplitude, rtol=1e-3)
    assert (df["max_abs_x"] <= amplitude * (1 + 1e-9)).all()
    assert (df["status"] == "complete").all()


def test_dask_sweep_survives_a_lost_worker(client, mass_spring, tmp_path):
    # Points of about half a second, one per task; once the first row is in, one worker process is
    # killed (SIGKILL, as an out-of-memory kill or a lost node would). Dask reschedules its task and
    # the nanny restarts it: every point arrives, with the right numbers.
    import signal
    import threading
    import time

    model = tmp_path / "long.xml"
    model.write_text(mass_spring.read_text().replace('t_end="1" dt_out="0.01"', 't_end="3000" dt_out="1"')
                     .replace('accuracy="1e-10"', 'accuracy="1e-12"'))
    victim = sorted(client.run(os.getpid).values())[0]
    partial = tmp_path / "out" / "sweep.partial.csv"
    killed_at = []

    def kill_when_started():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (partial.exists() and len(partial.read_text().splitlines()) >= 3):
            time.sleep(0.02)
        os.kill(victim, signal.SIGKILL)
        killed_at.append(time.monotonic())

    killer = threading.Thread(target=kill_when_started)
    killer.start()
    K = [100.0 + 20 * i for i in range(8)]
    df = drillbond.sweep(model, ranges={"K": K}, analysis="simulate", client=client, out=tmp_path / "out", chunk_size=1)
    finished_at = time.monotonic()
    killer.join()
    assert killed_at and killed_at[0] < finished_at  # the kill happened during the sweep
    assert list(df["point"]) == list(range(8)) and (df["status"] == "complete").all()
    amplitude = 0.05 / np.sqrt(df["K"] / 2)
    np.testing.assert_allclose(df["max_abs_x"], amplitude, rtol=1e-3)
